// Particle store: every channel (flat, multi-component, ragged, particle-index) follows a permutation.
#include <gtest/gtest.h>

#include <numeric>
#include <random>

#include "usph/core/particle_store.hpp"

using namespace usph::core;

namespace {

// Tags every channel of a store of n particles by global id, applies 20 permutations from make(rng, n), and checks
// that every value followed its particle.
template <class MakePermutation>
void check_every_channel_follows(int32_t n, MakePermutation make) {
  ParticleStore ps;
  ps.append(n);
  ChannelSpec vec{"vec", "", "", ChannelType::real, 3};
  ChannelSpec idx{"partner", "", "", ChannelType::particle_index, 1};
  ChannelSpec rag{"ring", "", "", ChannelType::particle_index, 2, true, true};
  ChannelSpec ragr{"ring_w", "", "", ChannelType::real, 1, true, true};
  const ChannelId cv = ps.add_channel(vec), ci = ps.add_channel(idx), cr = ps.add_channel(rag), cw = ps.add_channel(ragr);
  std::vector<int32_t> counts(n);
  for (int32_t i = 0; i < n; ++i) counts[size_t(i)] = i % 4;
  ps.channel(cr).resize_ragged(counts);
  ps.channel(cw).resize_ragged(counts);
  // Tag everything by global id so consistency can be checked after shuffles.
  for (int32_t i = 0; i < n; ++i) {
    ps.ids()[i] = 1000 + i;
    for (int c = 0; c < 3; ++c) ps.channel(cv).reals(uint32_t(c))[i] = 10.0 * i + c;
    ps.channel(ci).ints()[i] = (i * 7 + 3) % n;
    const int32_t o = ps.channel(cr).offsets()[size_t(i)];
    for (int32_t e = 0; e < counts[size_t(i)]; ++e) {
      ps.channel(cr).ints(0)[o + e] = (i + e + 1) % n;
      ps.channel(cr).ints(1)[o + e] = (i + 2 * e) % n;
      ps.channel(cw).reals()[o + e] = i + 0.25 * e;
    }
  }
  std::mt19937 rng(42);
  for (int round = 0; round < 20; ++round) ps.permute(make(rng, n));
  std::vector<int32_t> index_of(n);
  for (int32_t i = 0; i < n; ++i) index_of[size_t(ps.ids()[i] - 1000)] = i;
  for (int32_t i = 0; i < n; ++i) {
    const int32_t g = int32_t(ps.ids()[i] - 1000);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(ps.channel(cv).reals(uint32_t(c))[i], 10.0 * g + c);
    EXPECT_EQ(ps.channel(ci).ints()[i], index_of[size_t((g * 7 + 3) % n)]);
    const int32_t o = ps.channel(cr).offsets()[size_t(i)];
    ASSERT_EQ(ps.channel(cr).offsets()[size_t(i) + 1] - o, g % 4);
    for (int32_t e = 0; e < g % 4; ++e) {
      EXPECT_EQ(ps.channel(cr).ints(0)[o + e], index_of[size_t((g + e + 1) % n)]);
      EXPECT_EQ(ps.channel(cr).ints(1)[o + e], index_of[size_t((g + 2 * e) % n)]);
      EXPECT_EQ(ps.channel(cw).reals()[ps.channel(cw).offsets()[size_t(i)] + e], g + 0.25 * e);
    }
  }
}

// A shuffle of every place.
std::vector<int32_t> shuffled(std::mt19937& rng, int32_t n) {
  std::vector<int32_t> perm(static_cast<size_t>(n));
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  return perm;
}

// What a sort that merges a few movers gives: short runs rotated by one place, the rest in place (well under half
// the places change, so the flat channels move only those).
std::vector<int32_t> few_places(std::mt19937& rng, int32_t n) {
  std::vector<int32_t> perm(static_cast<size_t>(n));
  std::iota(perm.begin(), perm.end(), 0);
  std::uniform_int_distribution<int32_t> at(0, n - 9);
  for (int r = 0; r < 3 + n / 500; ++r) {
    const int32_t a = at(rng);
    std::rotate(perm.begin() + a, perm.begin() + a + 1, perm.begin() + a + 8);
  }
  return perm;
}

}  // namespace

TEST(ParticleStore, EveryChannelFollowsAPermutation) { check_every_channel_follows(257, shuffled); }

// The path that moves only the changed places, for a store whose channels go side by side and for one large enough
// that each component is split across threads.
TEST(ParticleStore, EveryChannelFollowsAPermutationOfAFewPlaces) {
  check_every_channel_follows(257, few_places);
  check_every_channel_follows(40000, few_places);
}

TEST(ParticleStore, ConflictingRedeclarationNamesBothShapes) {
  ParticleStore ps;
  ps.add_channel(ChannelSpec{"temperature", "", "K", ChannelType::real, 1});
  try {
    ps.add_channel(ChannelSpec{"temperature", "", "K", ChannelType::real, 3});
    FAIL() << "expected a conflict";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "channel 'temperature' is declared twice with different shapes: real x1 and real x3");
  }
  // Same shape: shared, same id.
  EXPECT_EQ(*ps.find("temperature"), ps.add_channel(ChannelSpec{"temperature", "", "K", ChannelType::real, 1}));
}

TEST(ParticleStore, AppendKeepsRaggedDataAndGivesNewParticlesNone) {
  ParticleStore ps;
  ps.append(3);
  const ChannelId r = ps.add_channel(ChannelSpec{"r", "", "", ChannelType::int32, 1, true, true});
  const int32_t counts[] = {1, 2, 0};
  ps.channel(r).resize_ragged(counts);
  ps.channel(r).ints()[2] = 77;
  ps.append(2);
  ASSERT_EQ(ps.channel(r).offsets().size(), 6u);
  EXPECT_EQ(ps.channel(r).offsets()[5], 3);
  EXPECT_EQ(ps.channel(r).ints()[2], 77);
}
