// The ducky (examples/scenes/ducky.yaml, the paper's Fig. 7 in 2D): resin poured through a funnel fills the mould,
// hardens, drops into the tank when the mould opens and floats; then it melts back into liquid resin. Fine only
// (16 minutes here to 6.5 s).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "elastic_measures.hpp"
#include "scene_runner.hpp"

// At 1.4 s (poured, before it hardens) every resin particle has left the funnel: all lie below its throat
// (y = 1.15 m) and at least 95 % inside the duck's two discs (a particle's centre within half a spacing of them).
// At 4 s (hardened, dropped, resurfaced) the duck is elastic everywhere and floats: its lowest particle below the
// undisturbed water level (0.3 m) and its highest above it. At 6.5 s (melted) it is liquid everywhere and lies on the
// water: its particles within 10 cm of the level.
TEST(DuckyFine, ThePouredDuckFloatsAndMeltsBackOntoTheWaterFine) {
  if (!std::getenv("USPH_FINE")) GTEST_SKIP() << "set USPH_FINE=1 (ctest -L validation_fine)";
  auto run = validation::load(std::string(USPH_SOURCE_DIR) + "/examples/scenes/ducky.yaml", 0.01);
  auto& sim = *run->sim;
  sim.setup();
  const int resin = validation::set_index(sim, "resin");
  const auto& ps = sim.particles();
  auto span = [&](double& lo, double& hi, double& w_lo, double& w_hi) {
    const double* elastic = validation::real_channel(sim, "weight.elastic");
    lo = INFINITY, hi = -INFINITY, w_lo = INFINITY, w_hi = -INFINITY;
    for (int32_t i = 0; i < ps.size(); ++i)
      if (ps.sets()[i] == resin) {
        lo = std::min(lo, ps.x(1)[i]), hi = std::max(hi, ps.x(1)[i]);
        w_lo = std::min(w_lo, elastic[i]), w_hi = std::max(w_hi, elastic[i]);
      }
  };
  sim.advance_to(1.4);
  int count = 0, in_duck = 0;
  double top = -INFINITY;
  for (int32_t i = 0; i < ps.size(); ++i) {
    if (ps.sets()[i] != resin) continue;
    const double x = ps.x(0)[i], y = ps.x(1)[i];
    ++count, top = std::max(top, y);
    in_duck += std::hypot(x, y - 0.96) < 0.085 || std::hypot(x - 0.05, y - 1.06) < 0.05;
  }
  std::printf("ducky at 1.4 s: %d of %d resin particles inside the duck's discs, the highest at %.3f m (funnel "
              "throat 1.15 m)\n", in_duck, count, top);
  EXPECT_LT(top, 1.15);
  EXPECT_GE(in_duck, 0.95 * count);
  double lo = 0, hi = 0, w_lo = 0, w_hi = 0;
  sim.advance_to(4.0);
  span(lo, hi, w_lo, w_hi);
  std::printf("ducky at 4 s: duck from %.3f to %.3f m (water level 0.3 m), elastic weight %.3f to %.3f\n", lo, hi,
              w_lo, w_hi);
  EXPECT_LT(lo, 0.3);
  EXPECT_GT(hi, 0.3);
  EXPECT_EQ(w_lo, 1.0);
  sim.advance_to(6.5);
  span(lo, hi, w_lo, w_hi);
  std::printf("ducky at 6.5 s: resin from %.3f to %.3f m, elastic weight %.3f to %.3f\n", lo, hi, w_lo, w_hi);
  EXPECT_GT(lo, 0.2);
  EXPECT_LT(hi, 0.4);
  EXPECT_EQ(w_hi, 0.0);
}
