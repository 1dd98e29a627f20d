// Rest-shape transitions (DESIGN.md, "transitions"): which particles' weight for a behavior crossed 0 since the
// behavior last captured or dropped their rest neighborhood. Shared by the behaviors that keep one (elastic, cloth).
// Call it from the begin-stage (and setup) hook, serially.
#pragma once

#include <cstdint>
#include <vector>

#include "usph/sdk.hpp"

namespace usph::sdk {

// Per particle: 0 keeps its state, 1 captures a rest neighborhood (its weight rose above 0), -1 drops it (its weight
// fell to 0).
inline constexpr int8_t rest_keep = 0, rest_capturing = 1, rest_dropping = -1;

struct RestTransitions {
  std::vector<int8_t> change;  // one per particle; empty when no particle changes state this step
  bool waiting = false;        // captures wait for a step with neighbor lists (the caller warns once)
};

// held[i] != 0 where particle i holds a rest neighborhood now. Without neighbor lists this step (no behavior with a
// pair pass is active on the set) captures cannot find their neighbors: they wait, and drops proceed.
inline RestTransitions rest_transitions(const usph_pass_context& ctx, const int32_t* held) {
  RestTransitions t;
  for (int32_t i = 0; i < ctx.particle_count; ++i) {
    const bool want = weight(ctx, i) > 0.0;
    if ((held[i] != 0) == want) continue;
    if (t.change.empty()) t.change.assign(size_t(ctx.particle_count), rest_keep);
    t.change[size_t(i)] = want ? rest_capturing : rest_dropping;
  }
  if (!t.change.empty() && !ctx.neighbor_offsets)
    for (int8_t& c : t.change)
      if (c == rest_capturing) c = rest_keep, t.waiting = true;
  return t;
}

}  // namespace usph::sdk
