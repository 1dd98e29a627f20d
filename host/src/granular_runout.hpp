// The study measure granular_runout: the normalised runout (L_inf - L0)/L0 of a planar granular column collapse
// (the sand of examples/scenes/granular_collapse.yaml), L_inf the 99th percentile of the set's x plus d/2.
#pragma once

#include <string>

#include "usph/core/simulation.hpp"

namespace usph::host {

// Runs to `end` and returns (L_inf - L0)/L0 of set `set` for its column width L0 (m); NaN if the set is unknown.
double granular_runout(core::Simulation& sim, const std::string& set, double column_width, double end);

}  // namespace usph::host
