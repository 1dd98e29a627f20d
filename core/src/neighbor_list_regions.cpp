// Where NeighborGrid::build writes its lists: each fixed block of cells (a contiguous particle range) lists
// straight into its own region of neighbors_, reserved from what its particles held at the last build plus an
// eighth, and the regions are then closed up in block order. So the lists are held once, not once in per-block
// buffers and again in the CSR array. A block that outgrows its region goes on in a buffer of its own; only when
// such blocks outgrow the slack of the blocks before them too does that build copy every block through buffers.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "usph/core/neighbor_grid.hpp"

namespace usph::core {

std::pair<int32_t, int32_t> NeighborGrid::block_particles(size_t b, size_t block) const {
  const size_t cells = cell_keys_.size();
  return {cell_start_[b * block], cell_start_[std::min(cells, (b + 1) * block)]};
}

// A block's estimate: the entries its particle range held at the last build (particles keep their place in the
// sorted order, nearly), beyond the last build's count at its mean per particle; without a last build, what the
// sinks counted.
// Room for `entries` list entries; what the array held is not kept (every caller rewrites all of it). Growing
// frees the old array first and adds a sixteenth, where resize() would copy into one of twice the size while the
// old one is still held: three times the lists at the peak (NeighborGrid.GrowingListsGetRoomWithoutDoubling).
void NeighborGrid::make_room(size_t entries) {
  if (entries > neighbors_.capacity()) {
    std::vector<int32_t>().swap(neighbors_);
    neighbors_.reserve(entries + entries / 16);
  }
  neighbors_.resize(entries);
}

std::vector<int64_t> NeighborGrid::reserve_regions(std::vector<ListSink>& sinks, size_t block) {
  const size_t blocks = sinks.size();
  if (block_buffers_.size() < blocks) block_buffers_.resize(blocks);
  std::vector<int64_t> estimate(blocks, 0);
  const int32_t last_n = int32_t(offsets_.size()) - 1;
  if (last_n > 0) {
    const double mean = double(offsets_[size_t(last_n)]) / double(last_n);
    auto before = [&](int32_t p) {
      return p <= last_n ? double(offsets_[size_t(p)]) : offsets_[size_t(last_n)] + mean * (p - last_n);
    };
    for (size_t b = 0; b < blocks; ++b) {
      const auto [p0, p1] = block_particles(b, block);
      estimate[b] = int64_t(std::ceil(before(p1) - before(p0)));
    }
  } else {
    for (size_t b = 0; b < blocks; ++b) estimate[b] = sinks[b].size;
  }
  std::vector<int64_t> region(blocks + 1, 0);
  int64_t reserved = 0;
  for (size_t b = 0; b < blocks; ++b) {
    region[b] = reserved;
    reserved += estimate[b] + estimate[b] / 8 + 64;
  }
  region[blocks] = reserved;
  if (reserved > std::numeric_limits<int32_t>::max())
    throw std::runtime_error("more than 2^31 neighbor pairs: the scene is too large for int32 neighbor lists");
  make_room(size_t(reserved));
  for (size_t b = 0; b < blocks; ++b) {
    block_buffers_[b].clear();
    sinks[b] = ListSink{neighbors_.data() + region[b], region[b + 1] - region[b], &block_buffers_[b]};
  }
  return region;
}

void NeighborGrid::close_up(const std::vector<ListSink>& sinks, const std::vector<int64_t>& region, size_t block,
                            int32_t n) {
  const size_t blocks = sinks.size();
  offsets_.resize(size_t(n) + 1);
  // The sum is checked once: the regions it came from were reserved below 2^31 entries, and a list holds at
  // most its cell's candidates, so it cannot wrap past int64 before the check.
  int64_t sum = 0;
  offsets_[0] = 0;
  for (int32_t i = 0; i < n; ++i) {
    sum += counts_[size_t(i) + 1];
    offsets_[size_t(i) + 1] = int32_t(sum);
  }
  if (sum > std::numeric_limits<int32_t>::max())
    throw std::runtime_error("more than 2^31 neighbor pairs: the scene is too large for int32 neighbor lists");
  const size_t total = size_t(offsets_[size_t(n)]);
  // In place when every block's lists fit below where the next block's still lie: a block that kept to its region
  // moves down (onto space the blocks before it left), one that outgrew it is copied from its buffer, which holds
  // all of its lists. The regions' slack of an eighth usually absorbs the few blocks that outgrow theirs (DFSPH's
  // large steps: 9 of 662 blocks a step on the 3D dam break), so they no longer send every block through a buffer.
  last_build_ = ListBuildStats{};
  for (const ListSink& k : sinks) last_build_.outgrown_blocks += k.overflowed ? 1 : 0;
  bool in_place = true;
  for (size_t b = 0; b < blocks && in_place; ++b) {
    const int64_t to = offsets_[size_t(block_particles(b, block).first)];
    in_place = sinks[b].overflowed ? to + sinks[b].size <= region[b + 1] : to <= region[b];
  }
  if (in_place) {
    auto destination = [&](size_t b) {
      return b < blocks ? int64_t(offsets_[size_t(block_particles(b, block).first)]) : int64_t(total);
    };
    auto move_block = [&](size_t b) {
      int32_t* to = neighbors_.data() + destination(b);
      if (sinks[b].overflowed) {
        std::copy(block_buffers_[b].begin(), block_buffers_[b].end(), to);
        std::vector<int32_t>().swap(block_buffers_[b]);
        return;
      }
      const int32_t* from = neighbors_.data() + region[b];
      if (from != to && sinks[b].size > 0) std::memmove(to, from, size_t(sinks[b].size) * sizeof(int32_t));
    };
    // In rounds of blocks [b0, b1) whose destinations all end below region[b0], where the round's first source
    // starts: no block of a round writes where another of it still reads, so a round's blocks move in parallel
    // (the closing-up was one serial memmove, 7 % of a 2-thread step at 100k particles). The slack makes a round
    // about an eighth of the blocks before it, so there are a few dozen rounds; the short ones run inline.
    for (size_t b0 = 0; b0 < blocks;) {
      size_t b1 = b0 + 1;
      while (b1 < blocks && destination(b1 + 1) <= region[b0]) ++b1;
      if (b1 - b0 > 1 && destination(b1) - destination(b0) >= (int64_t(1) << 16)) {
        ++last_build_.parallel_rounds;
        tbb::parallel_for(tbb::blocked_range<size_t>(b0, b1, 1), [&](const tbb::blocked_range<size_t>& r) {
          for (size_t b = r.begin(); b < r.end(); ++b) move_block(b);
        });
      } else {
        for (size_t b = b0; b < b1; ++b) move_block(b);
      }
      b0 = b1;
    }
    neighbors_.resize(total);
    return;
  }
  // Rare: the blocks that outgrew their regions hold more than the slack of those before them. Every block's
  // lists go through its buffer, then into place.
  last_build_.buffered = true;
  for (size_t b = 0; b < blocks; ++b)
    if (!sinks[b].overflowed)
      block_buffers_[b].assign(neighbors_.data() + region[b], neighbors_.data() + region[b] + sinks[b].size);
  make_room(total);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, blocks, 1), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t b = r.begin(); b < r.end(); ++b) {
      const int32_t first = block_particles(b, block).first;
      std::copy(block_buffers_[b].begin(), block_buffers_[b].end(), neighbors_.begin() + offsets_[size_t(first)]);
      std::vector<int32_t>().swap(block_buffers_[b]);
    }
  });
}

}  // namespace usph::core
