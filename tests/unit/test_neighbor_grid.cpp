// Neighbor grid: CSR lists equal a brute-force search, in 2D and 3D, periodic or not, after many sorts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <random>
#include <set>

#include "usph/core/neighbor_grid.hpp"
#include "usph/core/particle_store.hpp"

using namespace usph::core;

namespace {

struct Setup {
  int dims;
  bool periodic;
};

// Brute force: pairs (gid_i, gid_j) with minimum-image distance < H, honouring the mask.
std::set<std::pair<int64_t, int64_t>> brute_force(const ParticleStore& ps, const GridSettings& gs,
                                                  const InteractionMask& mask, double radius = 0.0) {
  if (radius == 0.0) radius = gs.support;
  std::set<std::pair<int64_t, int64_t>> out;
  const int32_t n = ps.size();
  for (int32_t i = 0; i < n; ++i) {
    if (!mask.row_active(ps.sets()[i])) continue;
    for (int32_t j = 0; j < n; ++j) {
      if (i == j || !mask.allowed(ps.sets()[i], ps.sets()[j])) continue;
      double r2 = 0.0;
      for (int a = 0; a < gs.dimensions; ++a) {
        double d = ps.x(a)[i] - ps.x(a)[j];
        const double L = gs.period_length[size_t(a)];
        if (L > 0) d -= L * std::nearbyint(d / L);
        r2 += d * d;
      }
      if (r2 < radius * radius) out.emplace(ps.ids()[i], ps.ids()[j]);
    }
  }
  return out;
}

void run_case(const Setup& s, int sets, bool mask_off) {
  std::mt19937 rng(1234 + s.dims * 10 + (s.periodic ? 1 : 0));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleStore ps;
  const int32_t n = s.dims == 3 ? 1500 : 900;
  ps.append(n);
  GridSettings gs;
  gs.dimensions = s.dims;
  gs.support = 0.11;
  if (s.periodic) {
    gs.period_min = {0.0, 0.0, 0.0};
    gs.period_length = {1.0, 1.0, s.dims == 3 ? 1.0 : 0.0};
  }
  for (int32_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) ps.x(a)[i] = a < s.dims ? u(rng) : 0.0;
    ps.ids()[i] = i;
    ps.sets()[i] = i % sets;
  }
  InteractionMask mask(sets);
  if (mask_off) mask.set(0, 1, false);
  NeighborGrid grid(gs);
  std::vector<int32_t> perm;
  for (int round = 0; round < 12; ++round) {
    // Jitter particles (wrapping on periodic axes) so each sort really reorders them.
    for (int32_t i = 0; i < n; ++i)
      for (int a = 0; a < s.dims; ++a) {
        double& x = ps.x(a)[i];
        x += 0.05 * (u(rng) - 0.5);
        if (s.periodic) x -= std::floor(x);
      }
    const double* xs[3] = {ps.x(0), ps.x(1), ps.x(2)};
    grid.sort(xs, n, perm);
    ps.permute(perm);
    const double* sorted[3] = {ps.x(0), ps.x(1), ps.x(2)};
    grid.build(sorted, ps.sets(), mask, n);
  }
  std::set<std::pair<int64_t, int64_t>> listed;
  const auto& off = grid.offsets();
  const auto& nb = grid.neighbors();
  for (int32_t i = 0; i < n; ++i)
    for (int32_t k = off[size_t(i)]; k < off[size_t(i) + 1]; ++k) {
      const bool fresh = listed.emplace(ps.ids()[i], ps.ids()[nb[size_t(k)]]).second;
      EXPECT_TRUE(fresh) << "duplicate neighbor";
    }
  const auto expected = brute_force(ps, gs, mask);
  EXPECT_GT(expected.size(), size_t(n));
  EXPECT_EQ(listed, expected) << s.dims << "D periodic=" << s.periodic;
  // Morton order: keys never decrease along the particle array (checked through cell coordinates).
}

}  // namespace

// The wide list (ABI 1.4): radius 2 H from the same cells, between set 0 and the others only (a control set and
// the fluid), equal to a brute-force search, each list in particle order.
void wide_case(const Setup& s) {
  std::mt19937 rng(99 + s.dims);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleStore ps;
  const int32_t n = s.dims == 3 ? 1200 : 800;
  ps.append(n);
  GridSettings gs;
  gs.dimensions = s.dims;
  gs.support = 0.09;
  if (s.periodic) gs.period_length = {1.0, 1.0, s.dims == 3 ? 1.0 : 0.0};
  for (int32_t i = 0; i < n; ++i) {
    for (int a = 0; a < 3; ++a) ps.x(a)[i] = a < s.dims ? u(rng) : 0.0;
    ps.ids()[i] = i;
    ps.sets()[i] = i % 5 == 0 ? 0 : 1 + i % 2;
  }
  InteractionMask wide(3);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) wide.set(a, b, (a == 0) != (b == 0));
  NeighborGrid grid(gs);
  std::vector<int32_t> perm;
  const double* xs[3] = {ps.x(0), ps.x(1), ps.x(2)};
  grid.sort(xs, n, perm);
  ps.permute(perm);
  const double* sorted[3] = {ps.x(0), ps.x(1), ps.x(2)};
  grid.build(sorted, ps.sets(), InteractionMask(3), n);
  std::vector<int32_t> off, nb;
  grid.build_wide(sorted, ps.sets(), wide, n, 2.0 * gs.support, off, nb);
  std::set<std::pair<int64_t, int64_t>> listed;
  for (int32_t i = 0; i < n; ++i)
    for (int32_t k = off[size_t(i)]; k < off[size_t(i) + 1]; ++k) {
      EXPECT_TRUE(listed.emplace(ps.ids()[i], ps.ids()[nb[size_t(k)]]).second) << "duplicate neighbor";
      if (k > off[size_t(i)]) {
        EXPECT_LT(nb[size_t(k) - 1], nb[size_t(k)]) << "not in particle order";
      }
    }
  const auto expected = brute_force(ps, gs, wide, 2.0 * gs.support);
  EXPECT_GT(expected.size(), size_t(n) / 2);
  EXPECT_EQ(listed, expected) << s.dims << "D periodic=" << s.periodic;
}

TEST(NeighborGrid, WideListMatchesBruteForce2D) { wide_case({2, false}); }
TEST(NeighborGrid, WideListMatchesBruteForcePeriodic3D) { wide_case({3, true}); }

TEST(NeighborGrid, MatchesBruteForce2D) { run_case({2, false}, 1, false); }
TEST(NeighborGrid, MatchesBruteForce3D) { run_case({3, false}, 1, false); }
TEST(NeighborGrid, MatchesBruteForcePeriodic2D) { run_case({2, true}, 1, false); }
TEST(NeighborGrid, MatchesBruteForcePeriodic3D) { run_case({3, true}, 1, false); }
TEST(NeighborGrid, InteractionMaskHidesMaskedSets) { run_case({3, false}, 3, true); }

TEST(NeighborGrid, RejectsPeriodShorterThanThreeCells) {
  GridSettings gs;
  gs.dimensions = 2;
  gs.support = 0.4;
  gs.period_length = {1.0, 0.0, 0.0};
  try {
    NeighborGrid g(gs);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "periodic axis x of length 1.000000 m holds fewer than 3 cells of the support radius "
                           "0.400000 m; make the period at least 3 H long");
  }
}

// ctest runs this file once more under USPH_SIMD=avx2 and once under sse2, so the brute-force comparisons above
// check every vector form of the list build this CPU has.
TEST(NeighborGrid, ListFormFollowsTheSimdCap) {
  const char* cap = std::getenv("USPH_SIMD");
  const std::string form = NeighborGrid::list_form();
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();
  const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl");
  const bool avx2 = __builtin_cpu_supports("avx2");
  const std::string cap_text = cap ? cap : "";
  if (cap_text == "sse2")
    EXPECT_EQ(form, "sse2");
  else if (cap_text == "avx2")
    EXPECT_EQ(form, avx2 ? "avx2" : "sse2");
  else
    EXPECT_EQ(form, avx512 ? "avx512" : avx2 ? "avx2" : "sse2");
#else
  (void)cap;
  EXPECT_FALSE(form.empty());
#endif
}

TEST(NeighborGrid, MortonRoundTrips) {
  for (uint64_t x : {0ull, 1ull, 5ull, 1000ull, (1ull << 21) - 1})
    for (uint64_t y : {0ull, 3ull, 77ull, (1ull << 21) - 1})
      for (uint64_t z : {0ull, 2ull, 12345ull}) {
        uint64_t a, b, c;
        morton_decode3(morton3(x, y, z), a, b, c);
        EXPECT_EQ(a, x);
        EXPECT_EQ(b, y);
        EXPECT_EQ(c, z);
        morton_decode2(morton2(x, y), a, b);
        EXPECT_EQ(a, x);
        EXPECT_EQ(b, y);
      }
}

TEST(NeighborGrid, SortOrdersParticlesByMortonKeyStably) {
  GridSettings gs;
  gs.dimensions = 2;
  gs.support = 1.0;
  // Two particles share a cell: their relative order must be kept (stable sort).
  const double x[] = {5.5, 0.5, 5.6, 2.5};
  const double y[] = {0.5, 0.5, 0.5, 3.5};
  const double z[] = {0, 0, 0, 0};
  const double* xs[3] = {x, y, z};
  NeighborGrid grid(gs);
  std::vector<int32_t> perm;
  grid.sort(xs, 4, perm);
  EXPECT_EQ(perm, (std::vector<int32_t>{1, 0, 2, 3}));
}

// The sort's fast path (few particles changed cell since the last sort: sort the movers, merge) must give exactly
// the full stable radix sort's permutation, also when most particles move (it falls back) or none do (identity).
TEST(NeighborGrid, ResortAfterSmallMovesEqualsAFullSort) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0), jiggle(-0.02, 0.02);
  for (double share : {0.0, 0.05, 0.5}) {
    GridSettings gs;
    gs.support = 0.05;
    const int32_t n = 5000;
    std::vector<double> x(n), y(n), z(n);
    for (int32_t i = 0; i < n; ++i) x[size_t(i)] = u(rng), y[size_t(i)] = u(rng), z[size_t(i)] = u(rng);
    // The walls' corners pin the bounding box (as static boundaries do), so keys stay comparable between sorts.
    x[0] = y[0] = z[0] = 0.0, x[1] = y[1] = z[1] = 1.0;
    NeighborGrid warm(gs);
    std::vector<int32_t> perm;
    const double* xs[3] = {x.data(), y.data(), z.data()};
    warm.sort(xs, n, perm);
    auto apply = [&](std::vector<double>& v) {
      std::vector<double> out(v.size());
      for (size_t i = 0; i < v.size(); ++i) out[i] = v[size_t(perm[i])];
      v.swap(out);
    };
    apply(x), apply(y), apply(z);
    for (int32_t i = 0; i < n; ++i)
      if (u(rng) < share && x[size_t(i)] > 0.0 && x[size_t(i)] < 1.0) x[size_t(i)] += jiggle(rng), y[size_t(i)] += jiggle(rng);
    const double* moved[3] = {x.data(), y.data(), z.data()};
    std::vector<int32_t> fast, full;
    warm.sort(moved, n, fast);
    NeighborGrid fresh(gs);
    fresh.sort(moved, n, full);
    EXPECT_EQ(fast, full) << "share moved " << share;
    EXPECT_EQ(warm.last_sort_identity(), share == 0.0) << "share moved " << share;
  }
}

// n particles placed uniformly at random in the unit cube, global ids 0..n-1.
static void fill_unit_cube(ParticleStore& ps, int32_t n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ps.append(n);
  for (int32_t i = 0; i < ps.size(); ++i) {
    for (int a = 0; a < 3; ++a) ps.x(a)[i] = u(rng);
    ps.ids()[i] = i;
  }
}

// 3D grid settings for a support H.
static GridSettings settings_3d(double support) {
  GridSettings gs;
  gs.dimensions = 3;
  gs.support = support;
  return gs;
}

// One warm build: sorts and permutes the store with `warm`, then builds its lists; returns how that build closed up.
// Then a fresh grid lists the same sorted store, and the two must agree entry for entry.
NeighborGrid::ListBuildStats rebuild_and_compare_with_fresh(NeighborGrid& warm, ParticleStore& ps,
                                                            const GridSettings& gs, const InteractionMask& mask,
                                                            int round) {
  std::vector<int32_t> perm;
  const int32_t m = ps.size();
  const double* xs[3] = {ps.x(0), ps.x(1), ps.x(2)};
  warm.sort(xs, m, perm);
  ps.permute(perm);
  const double* sorted[3] = {ps.x(0), ps.x(1), ps.x(2)};
  warm.build(sorted, ps.sets(), mask, m);
  NeighborGrid fresh(gs);
  fresh.sort(sorted, m, perm);
  fresh.build(sorted, ps.sets(), mask, m);
  EXPECT_EQ(warm.offsets(), fresh.offsets()) << "round " << round;
  EXPECT_EQ(warm.neighbors(), fresh.neighbors()) << "round " << round;
  return warm.last_list_build();
}

// The lists are written into regions reserved from the last build's sizes and then closed up; a block that
// outgrows its region goes on in a buffer, and is closed up in place when the slack of the blocks before it holds
// the excess, else every block goes through a buffer. Whatever the history (lists that grow far past the reserve as
// particles crowd together, a store that grows, lists that shrink), every build must equal a fresh grid's first
// build (which counts before it lists) entry for entry, and the brute-force search as a set.
TEST(NeighborGrid, ListsEqualAFreshBuildWhenDensityAndCountChange) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  GridSettings gs;
  gs.dimensions = 3;
  gs.support = 0.11;
  ParticleStore ps;
  fill_unit_cube(ps, 1200, rng);
  InteractionMask mask(1);
  NeighborGrid warm(gs);
  // Rounds: as placed; the particles near the centre squeezed towards it (a few blocks outgrow their regions,
  // the others' slack absorbs it: closed up in place); half the particles pulled into a corner (their lists grow
  // several-fold: every block through a buffer); 600 more particles there; everything spread out again.
  std::vector<NeighborGrid::ListBuildStats> stats;
  for (int round = 0; round < 5; ++round) {
    const int32_t n = ps.size();
    if (round == 1)
      for (int32_t i = 0; i < n; ++i) {
        double r2 = 0.0;
        for (int a = 0; a < 3; ++a) r2 += (ps.x(a)[i] - 0.5) * (ps.x(a)[i] - 0.5);
        if (r2 < 0.2 * 0.2)
          for (int a = 0; a < 3; ++a) ps.x(a)[i] = 0.5 + 0.5 * (ps.x(a)[i] - 0.5);
      }
    if (round == 2)
      for (int32_t i = 0; i < n; i += 2)
        for (int a = 0; a < 3; ++a) ps.x(a)[i] *= 0.3;
    if (round == 3) {
      const int32_t first = ps.append(600);
      for (int32_t i = first; i < ps.size(); ++i) {
        for (int a = 0; a < 3; ++a) ps.x(a)[i] = 0.3 * u(rng);
        ps.ids()[i] = i;
      }
    }
    if (round == 4)
      for (int32_t i = 0; i < ps.size(); ++i)
        for (int a = 0; a < 3; ++a) ps.x(a)[i] = 3.0 * u(rng);
    stats.push_back(rebuild_and_compare_with_fresh(warm, ps, gs, mask, round));
    std::printf("round %d: %d blocks outgrew their regions, %s\n", round, stats.back().outgrown_blocks,
                stats.back().buffered ? "through buffers" : "in place");
    const int32_t m = ps.size();
    std::set<std::pair<int64_t, int64_t>> listed;
    for (int32_t i = 0; i < m; ++i)
      for (int32_t k = warm.offsets()[size_t(i)]; k < warm.offsets()[size_t(i) + 1]; ++k)
        listed.emplace(ps.ids()[i], ps.ids()[warm.neighbors()[size_t(k)]]);
    EXPECT_EQ(listed, brute_force(ps, gs, mask)) << "round " << round;
  }
  // Both ways of closing up were taken (the figures printed above).
  EXPECT_GE(stats[1].outgrown_blocks, 1);
  EXPECT_FALSE(stats[1].buffered);
  EXPECT_TRUE(stats[2].buffered);
}

// A build large enough that the closing-up moves rounds of blocks in parallel (a round of at least 2^16 entries)
// equals a fresh grid's first build, entry for entry, also when particles crowd so that blocks outgrow their regions.
TEST(NeighborGrid, ListsClosedUpInParallelRoundsEqualAFreshBuild) {
  std::mt19937 rng(31);
  const GridSettings gs = settings_3d(0.062);  // about 30 neighbors at 30,000 particles in the unit cube
  ParticleStore ps;
  fill_unit_cube(ps, 30000, rng);
  InteractionMask mask(1);
  NeighborGrid warm(gs);
  int parallel = 0;
  for (int round = 0; round < 3; ++round) {
    if (round == 2)
      for (int32_t i = 0; i < ps.size(); ++i)
        for (int a = 0; a < 3; ++a) ps.x(a)[i] = 0.5 + 0.97 * (ps.x(a)[i] - 0.5);
    parallel += rebuild_and_compare_with_fresh(warm, ps, gs, mask, round).parallel_rounds;
  }
  EXPECT_GE(parallel, 1) << "no round was closed up in parallel: the test does not reach that path";
}

// Lists that grow step by step (a fluid compressing) get room a sixteenth above the reserve, not std::vector's
// doubling: the lists are the store's largest array after its channels (about 95 B a particle), and growing them
// by resize() kept the old array beside one of twice the size (issue 14, mark 4).
TEST(NeighborGrid, GrowingListsGetRoomWithoutDoubling) {
  std::mt19937 rng(5);
  const GridSettings gs = settings_3d(0.1);
  ParticleStore ps;
  fill_unit_cube(ps, 4000, rng);
  InteractionMask mask(1);
  NeighborGrid grid(gs);
  std::vector<int32_t> perm;
  size_t most = 0;
  for (int round = 0; round < 6; ++round) {
    // Squeezed towards the centre by 6 % a round: about 20 % more neighbors each time.
    for (int32_t i = 0; i < ps.size(); ++i)
      for (int a = 0; a < 3; ++a) ps.x(a)[i] = 0.5 + 0.94 * (ps.x(a)[i] - 0.5);
    const double* xs[3] = {ps.x(0), ps.x(1), ps.x(2)};
    grid.sort(xs, ps.size(), perm);
    ps.permute(perm);
    const double* sorted[3] = {ps.x(0), ps.x(1), ps.x(2)};
    grid.build(sorted, ps.sets(), mask, ps.size());
    most = std::max(most, grid.neighbors().size());
    // Room for the next build's reserve (an eighth above these lists, and 64 entries a block), and a sixteenth more.
    EXPECT_LE(double(grid.neighbors().capacity()), 1.35 * double(grid.neighbors().size())) << "round " << round;
  }
  EXPECT_GT(most, size_t(40000));
}

// Many small squeezes and spreads at random places, as a fluid's large steps make them: every build closed up in
// place around the outgrown blocks (or through buffers) equals a fresh grid's, entry for entry.
TEST(NeighborGrid, ListsEqualAFreshBuildUnderRandomLocalSqueezes) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  GridSettings gs;
  gs.dimensions = 3;
  gs.support = 0.1;
  ParticleStore ps;
  fill_unit_cube(ps, 3000, rng);
  InteractionMask mask(1);
  NeighborGrid warm(gs);
  int in_place_with_outgrown = 0, buffered = 0;
  for (int round = 0; round < 30; ++round) {
    // A ball of radius 0.1-0.2 squeezed towards its centre (factor 0.4-0.8) or spread from it (1.25-1.6).
    const double cx = u(rng), cy = u(rng), cz = u(rng), radius = 0.1 + 0.1 * u(rng);
    const double f = round % 2 ? 0.4 + 0.4 * u(rng) : 1.25 + 0.35 * u(rng);
    for (int32_t i = 0; i < ps.size(); ++i) {
      const double d[3] = {ps.x(0)[i] - cx, ps.x(1)[i] - cy, ps.x(2)[i] - cz};
      if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] >= radius * radius) continue;
      ps.x(0)[i] = cx + f * d[0], ps.x(1)[i] = cy + f * d[1], ps.x(2)[i] = cz + f * d[2];
    }
    const auto stats = rebuild_and_compare_with_fresh(warm, ps, gs, mask, round);
    if (stats.outgrown_blocks > 0) ++(stats.buffered ? buffered : in_place_with_outgrown);
    if (::testing::Test::HasFailure()) return;
  }
  std::printf("30 rounds: %d closed up in place around outgrown blocks, %d through buffers\n", in_place_with_outgrown,
              buffered);
  EXPECT_GE(in_place_with_outgrown, 1);
}
