// The study measure plate_period: the first bending period of a clamped elastic plate (the oscillating plate of
// Gray, Monaghan & Swift 2001) against Euler-Bernoulli plate theory, omega^2 = E' H^2 k^4 / (12 rho),
// E' = E / (1 - nu^2) (plane strain), k L = 1.875.
#pragma once

#include <array>

#include "scene.hpp"
#include "usph/core/simulation.hpp"

namespace usph::host {

// Plate theory's period (s) for the scene's first elastic behavior (its youngs_modulus, poisson_ratio and
// rest_density); NaN when the scene has no elastic behavior.
double plate_theory_period(const SceneSpec& scene, double length, double thickness);

// Runs to `end` and returns the period (s) of the coordinate `axis` of the particle nearest `probe` from its
// upward crossings of its start value (sampled 2000 times); NaN with fewer than two crossings.
double oscillation_period(core::Simulation& sim, const std::array<double, 3>& probe, int axis, double end);

}  // namespace usph::host
