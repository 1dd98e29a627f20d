// The ducky (examples/scenes/ducky.yaml, the paper's Fig. 7 in 2D): the resin hardens in the mould, the duck drops
// into the tank and floats; then it melts back into liquid resin. Fine only (about 3.5 minutes to 6 s).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "rigid_measures.hpp"
#include "scene_runner.hpp"

// At 4 s (hardened, dropped, resurfaced) the duck is elastic everywhere and floats: its lowest particle below the
// undisturbed water level (0.3 m) and its highest above it; at 6 s (melted) it is liquid everywhere and lies on the
// water: its particles within 10 cm of the level.
TEST(DuckyFine, TheCastDuckFloatsAndMeltsBackOntoTheWaterFine) {
  if (!std::getenv("USPH_FINE")) GTEST_SKIP() << "set USPH_FINE=1 (ctest -L validation_fine)";
  auto run = validation::load(std::string(USPH_SOURCE_DIR) + "/examples/scenes/ducky.yaml", 0.01);
  auto& sim = *run->sim;
  sim.setup();
  const int body = validation::set_index(sim, "duck_body"), head = validation::set_index(sim, "duck_head");
  const auto& ps = sim.particles();
  auto span = [&](double& lo, double& hi) {
    lo = INFINITY, hi = -INFINITY;
    for (int32_t i = 0; i < ps.size(); ++i)
      if (ps.sets()[i] == body || ps.sets()[i] == head) lo = std::min(lo, ps.x(1)[i]), hi = std::max(hi, ps.x(1)[i]);
  };
  double lo = 0, hi = 0;
  sim.advance_to(4.0);
  span(lo, hi);
  std::printf("ducky at 4 s: duck from %.3f to %.3f m (water level 0.3 m)\n", lo, hi);
  EXPECT_LT(lo, 0.3);
  EXPECT_GT(hi, 0.3);
  sim.advance_to(6.0);
  span(lo, hi);
  std::printf("ducky at 6 s: resin from %.3f to %.3f m\n", lo, hi);
  EXPECT_GT(lo, 0.2);
  EXPECT_LT(hi, 0.4);
}
