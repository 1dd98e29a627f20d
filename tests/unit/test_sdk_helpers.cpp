// The SDK's pair-pass helpers (neighbors.hpp, handles.hpp) on a hand-built pass context: minimum-image offsets
// and no z lane in 2D, the blocked form summing to the same as the plain loop, the pair weight's properties, and
// typed handles reading the entries their names say, and ABI 1.2's pinned flag and period origin.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include <usph/sdk.hpp>

namespace {

constexpr usph_property_desc props[] = {
    usph::sdk::real_property("alpha", "first", "1", 1.0, 0.0, 10.0),
    usph::sdk::vec3_property("wind", "second", "m/s", 0.0, 0.0, 0.0, -10.0, 10.0),
    usph::sdk::int_property("count", "third", 3.0, 0.0, 10.0),
};
constexpr usph_channel_desc chans[] = {
    usph::sdk::channel("toy_flat", "a real channel", "1", USPH_CHANNEL_REAL, 2, 0),
    usph::sdk::channel("toy_ring", "a ragged index channel", "1", USPH_CHANNEL_PARTICLE_INDEX, 1,
                       USPH_CHANNEL_RAGGED),
};
constexpr auto alpha = usph::sdk::scalar_handle(props, "alpha");
constexpr auto wind = usph::sdk::vec3_handle(props, "wind");
constexpr auto count = usph::sdk::scalar_handle(props, "count");
constexpr auto flat = usph::sdk::channel_handle<usph_real>(chans, "toy_flat");
constexpr auto ring = usph::sdk::ragged_handle<int32_t>(chans, "toy_ring");
static_assert(alpha.index == 0 && wind.index == 1 && count.index == 2);
static_assert(flat.index == 0 && flat.components == 2 && ring.index == 1);

// Five particles on the x axis of a periodic box of length 1 (and y = z = 0 unless set).
struct Context {
  std::vector<double> x, y, z;
  std::vector<int32_t> offsets, neighbors;
  usph_pass_context c{};
  Context(int dims, double period) {
    x = {0.05, 0.15, 0.95, 0.5, 0.55};
    y = {0.0, 0.1, 0.2, 0.3, 0.0};
    z = {0.0, 0.0, 0.0, 0.0, 0.0};
    if (dims == 3) z = {0.0, 0.02, 0.03, 0.0, 0.01};
    // Particle 0 lists 1, 2 (across the periodic seam), 3 and 4.
    offsets = {0, 4, 4, 4, 4, 4};
    neighbors = {1, 2, 3, 4};
    c.struct_size = sizeof(c);
    c.dimensions = uint32_t(dims);
    c.period[0] = period;
    c.position[0] = x.data();
    c.position[1] = y.data();
    c.position[2] = z.data();
    c.neighbor_offsets = offsets.data();
    c.neighbors = neighbors.data();
  }
};

TEST(SdkNeighbors, MinimumImageOffsetsAndNoZLaneIn2D) {
  Context t(2, 1.0);
  std::vector<std::pair<int32_t, std::array<double, 2>>> seen;
  usph::sdk::for_each_neighbor(t.c, 0, [&](int32_t j, const auto& d, double r) {
    static_assert(std::tuple_size_v<std::decay_t<decltype(d)>> == 2 || std::tuple_size_v<std::decay_t<decltype(d)>> == 3);
    ASSERT_EQ(d.size(), 2u) << "a 2D scene hands 2-component offsets";
    EXPECT_NEAR(r, std::hypot(d[0], d[1]), 1e-15);
    seen.push_back({j, {d[0], d[1]}});
  });
  ASSERT_EQ(seen.size(), 4u);
  EXPECT_EQ(seen[0].first, 1);
  EXPECT_NEAR(seen[0].second[0], -0.10, 1e-15);
  // 0.05 - 0.95 = -0.9 wraps to +0.1 on the periodic x axis; y is not periodic.
  EXPECT_NEAR(seen[1].second[0], 0.10, 1e-15);
  EXPECT_NEAR(seen[1].second[1], -0.2, 1e-15);
  // 0.05 - 0.55 = -0.5 is at the half period: nearbyint rounds to even, so it stays -0.5.
  EXPECT_NEAR(seen[3].second[0], -0.5, 1e-15);
}

TEST(SdkNeighbors, ThreeDimensionalOffsetsWithoutPeriodicAxes) {
  Context t(3, 0.0);
  std::vector<double> dz;
  usph::sdk::for_each_neighbor(t.c, 0, [&](int32_t, const auto& d, double r) {
    ASSERT_EQ(d.size(), 3u);
    EXPECT_NEAR(r, std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), 1e-15);
    dz.push_back(d[2]);
  });
  ASSERT_EQ(dz.size(), 4u);
  EXPECT_NEAR(dz[0], -0.02, 1e-15);
  EXPECT_NEAR(dz[1], -0.03, 1e-15);
  // Without a period the seam does not wrap: 0.05 - 0.95 stays -0.9.
  usph::sdk::for_each_neighbor(t.c, 0, [&](int32_t j, const auto& d, double) {
    if (j == 2) {
      EXPECT_NEAR(d[0], -0.9, 1e-15);
    }
  });
}

// The blocked form with a block of 3 over 4 neighbors (two blocks) sums what the plain loop sums.
TEST(SdkNeighbors, BlockedFormMatchesThePlainLoop) {
  for (int dims : {2, 3}) {
    Context t(dims, 1.0);
    const std::vector<double> value = {0.0, 1.0, 2.0, 3.0, 4.0};
    double plain = 0.0;
    usph::sdk::for_each_neighbor(t.c, 0, [&](int32_t j, const auto& d, double r) { plain += value[j] * (d[0] + r); });
    double blocked = 0.0;
    int blocks = 0;
    usph::sdk::with_geometry(t.c, [&](const auto& g) {
      usph::sdk::NeighborBlock<3> b;
      double v[3];
      usph::sdk::for_each_neighbor_block(
          g, t.c, 0, usph::sdk::ContextPositions(t.c), b, [&](int q, int32_t j) { v[q] = value[j]; },
          [&](const usph::sdk::NeighborBlock<3>& nb, int n) {
            ++blocks;
            for (int q = 0; q < n; ++q) blocked += v[q] * (nb.dx[q] + std::sqrt(nb.r2[q]));
          });
    });
    EXPECT_EQ(blocks, 2);
    EXPECT_NEAR(blocked, plain, 1e-14) << dims << "D";
  }
}

TEST(SdkPairWeight, SymmetricLinearInUniformRegionsAndZeroWithoutTheBehavior) {
  for (double a : {0.0, 0.25, 0.5, 1.0})
    for (double b : {0.0, 0.3, 0.5, 1.0}) {
      EXPECT_EQ(usph::sdk::pair_weight(a, b), usph::sdk::pair_weight(b, a));
      EXPECT_GE(a - usph::sdk::pair_weight(a, b), 0.0) << "the rest of i's weight is never negative";
    }
  EXPECT_EQ(usph::sdk::pair_weight(0.5, 0.5), 0.5);
  EXPECT_EQ(usph::sdk::pair_weight(1.0, 0.0), 0.0);
  EXPECT_EQ(usph::sdk::pair_weight(1.0, 1.0), 1.0);
}

TEST(SdkHandles, ReadTheEntriesTheirNamesSay) {
  // Views as the host lays them out: alpha uniform (stride 0), wind per particle (component-major), count uniform.
  const double alpha_v[1] = {2.5};
  const double wind_v[6] = {1, 2, 10, 20, 100, 200};  // 2 particles: x then y then z
  const double count_v[1] = {7};
  const usph_real_view views[3] = {{alpha_v, 0, 1}, {wind_v, 1, 2}, {count_v, 0, 1}};
  double flat_v[4] = {1, 2, 3, 4};  // 2 particles, 2 components
  int32_t ring_v[3] = {1, 0, 1};
  const int32_t ring_off[3] = {0, 1, 3};
  const usph_channel_view channels[2] = {{flat_v, nullptr, 2, USPH_CHANNEL_REAL, 2},
                                         {ring_v, ring_off, 3, USPH_CHANNEL_PARTICLE_INDEX, 1}};
  usph_pass_context c{};
  c.properties = views;
  c.channels = channels;
  EXPECT_EQ(usph::sdk::get(c, alpha, 1), 2.5);
  EXPECT_TRUE(usph::sdk::uniform(c, alpha));
  EXPECT_FALSE(usph::sdk::uniform(c, wind));
  EXPECT_EQ(usph::sdk::get(c, wind, 1), (std::array<double, 3>{2, 20, 200}));
  EXPECT_EQ(usph::sdk::get(c, count, 0), 7.0);
  EXPECT_EQ(usph::sdk::data(c, flat, 1)[0], 3.0);
  const auto r = usph::sdk::data(c, ring);
  EXPECT_EQ(r.count(0), 1);
  EXPECT_EQ(r.count(1), 2);
  EXPECT_EQ(r.at()[r.begin(1) + 1], 1);
}

// ABI 1.2's pinned array, read through usph::sdk::pinned: the flag where the context is large enough to hold it, and
// false from an older host's smaller context (whatever lies past its end) or a NULL array.
TEST(SdkPinned, ReadsTheFlagOnlyFromAContextThatHasIt) {
  const int32_t pins[2] = {0, 1};
  usph_pass_context c{};
  c.struct_size = sizeof(usph_pass_context);
  c.pinned = pins;
  EXPECT_FALSE(usph::sdk::pinned(c, 0));
  EXPECT_TRUE(usph::sdk::pinned(c, 1));
  c.struct_size = uint32_t(offsetof(usph_pass_context, pinned));
  EXPECT_FALSE(usph::sdk::pinned(c, 1));
  c.struct_size = sizeof(usph_pass_context);
  c.pinned = nullptr;
  EXPECT_FALSE(usph::sdk::pinned(c, 1));
}

// ABI 1.7's channels on request: allocated() is false for a NULL view (a ragged one by its offsets, since an
// allocated ragged channel may hold no elements yet), and request_bit() is the handle's table index.
TEST(SdkChannelRequests, AllocatedReadsTheViewAndRequestBitTheIndex) {
  double flat_v[4] = {1, 2, 3, 4};
  const int32_t ring_off[3] = {0, 0, 0};
  usph_channel_view channels[2] = {{flat_v, nullptr, 2, USPH_CHANNEL_REAL, 2},
                                   {nullptr, ring_off, 0, USPH_CHANNEL_PARTICLE_INDEX, 1}};
  usph_pass_context c{};
  c.channels = channels;
  EXPECT_TRUE(usph::sdk::allocated(c, flat));
  EXPECT_TRUE(usph::sdk::allocated(c, ring));
  channels[0] = usph_channel_view{nullptr, nullptr, 0, USPH_CHANNEL_REAL, 2};
  channels[1] = usph_channel_view{nullptr, nullptr, 0, USPH_CHANNEL_PARTICLE_INDEX, 1};
  EXPECT_FALSE(usph::sdk::allocated(c, flat));
  EXPECT_FALSE(usph::sdk::allocated(c, ring));
  EXPECT_EQ(usph::sdk::request_bit(flat), uint64_t(1));
  EXPECT_EQ(usph::sdk::request_bit(ring), uint64_t(2));
}

// ABI 1.7's property_varies, through usph::sdk::varies: the flag from an info that holds it; true (so a request
// errs towards allocating) from an older host's smaller info or a NULL array.
TEST(SdkChannelRequests, VariesReadsTheFlagOnlyFromAnInfoThatHasIt) {
  const uint8_t flags[3] = {0, 1, 0};
  usph_instance_info info{};
  info.struct_size = sizeof(usph_instance_info);
  info.property_varies = flags;
  EXPECT_FALSE(usph::sdk::varies(info, alpha));
  EXPECT_TRUE(usph::sdk::varies(info, wind));
  EXPECT_FALSE(usph::sdk::varies(info, count));
  info.property_varies = nullptr;
  EXPECT_TRUE(usph::sdk::varies(info, alpha));
  info.property_varies = flags;
  info.struct_size = uint32_t(offsetof(usph_instance_info, property_varies));
  EXPECT_TRUE(usph::sdk::varies(info, alpha));
}

// ABI 1.2's period_origin, through usph::sdk::wrap: into [origin, origin + period) on a periodic axis, as the host
// wraps; unchanged on a bounded axis or from an older host's smaller context.
TEST(SdkWrap, WrapsIntoThePeriodicIntervalAsTheHostDoes) {
  usph_pass_context c{};
  c.struct_size = sizeof(usph_pass_context);
  c.period[0] = 2.0;
  c.period_origin[0] = -1.0;
  EXPECT_DOUBLE_EQ(usph::sdk::wrap(c, 0, 1.5), -0.5);
  EXPECT_DOUBLE_EQ(usph::sdk::wrap(c, 0, -1.25), 0.75);
  EXPECT_DOUBLE_EQ(usph::sdk::wrap(c, 0, -1.0), -1.0);
  EXPECT_DOUBLE_EQ(usph::sdk::wrap(c, 1, 7.0), 7.0);
  c.struct_size = uint32_t(offsetof(usph_pass_context, period_origin));
  EXPECT_DOUBLE_EQ(usph::sdk::wrap(c, 0, 1.5), 1.5);
}

// ABI 1.6's set_instances, through usph::sdk::share_instance: true where the two particles' sets list a common
// instance, false where they list only different ones; true from an older host's smaller context or a NULL array
// (which cannot tell instances apart, so every instance counts as one).
TEST(SdkShareInstance, ComparesTheSetsInstanceBitsOnlyFromAContextThatHasThem) {
  const uint64_t masks[3] = {0x1, 0x2, 0x3};  // set 0: instance 0; set 1: instance 1; set 2: both
  const int32_t set_of[3] = {0, 1, 2};
  usph_pass_context c{};
  c.struct_size = sizeof(usph_pass_context);
  c.set_index = set_of;
  c.set_instances = masks;
  c.instance_count = 2;
  EXPECT_TRUE(usph::sdk::share_instance(c, 0, 0));
  EXPECT_FALSE(usph::sdk::share_instance(c, 0, 1));
  EXPECT_TRUE(usph::sdk::share_instance(c, 0, 2));
  EXPECT_TRUE(usph::sdk::share_instance(c, 1, 2));
  c.struct_size = uint32_t(offsetof(usph_pass_context, set_instances));
  EXPECT_TRUE(usph::sdk::share_instance(c, 0, 1));
  c.struct_size = sizeof(usph_pass_context);
  c.set_instances = nullptr;
  EXPECT_TRUE(usph::sdk::share_instance(c, 0, 1));
}

}  // namespace
