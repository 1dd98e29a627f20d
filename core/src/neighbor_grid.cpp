#include "usph/core/neighbor_grid.hpp"

#include "cell_keys.hpp"
#include "neighbor_list_row.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <tbb/blocked_range.h>
#include <tbb/cache_aligned_allocator.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

namespace usph::core {

using detail::compact2;
using detail::compact3;
using detail::open_keys;
using detail::spread2;
using detail::spread3;

namespace {
constexpr int64_t max_cells_3d = int64_t(1) << 21;
constexpr int64_t max_cells_2d = int64_t(1) << 31;
constexpr int radix_bits = 11;

// Per-thread scratch that is written in hot loops starts on a cache line of its own.
template <class T>
using Aligned = std::vector<T, tbb::cache_aligned_allocator<T>>;

}  // namespace

uint64_t morton2(uint64_t x, uint64_t y) { return spread2(x) | (spread2(y) << 1); }
uint64_t morton3(uint64_t x, uint64_t y, uint64_t z) { return spread3(x) | (spread3(y) << 1) | (spread3(z) << 2); }
void morton_decode2(uint64_t key, uint64_t& x, uint64_t& y) {
  x = compact2(key);
  y = compact2(key >> 1);
}
void morton_decode3(uint64_t key, uint64_t& x, uint64_t& y, uint64_t& z) {
  x = compact3(key);
  y = compact3(key >> 1);
  z = compact3(key >> 2);
}

NeighborGrid::NeighborGrid(GridSettings settings) : settings_(settings) {
  if (!(settings_.support > 0.0)) throw std::invalid_argument("neighbor grid: support radius must be > 0");
  for (int a = 0; a < 3; ++a) {
    cell_[size_t(a)] = settings_.support;
    const double L = settings_.period_length[size_t(a)];
    if (L > 0.0 && a < settings_.dimensions) {
      const int64_t n = int64_t(std::floor(L / settings_.support));
      if (n < 3)
        throw std::invalid_argument("periodic axis " + std::string(1, char('x' + a)) + " of length " +
                                    std::to_string(L) + " m holds fewer than 3 cells of the support radius " +
                                    std::to_string(settings_.support) + " m; make the period at least 3 H long");
      periodic_cells_[size_t(a)] = n;
      periodic_ = true;
      cell_[size_t(a)] = L / double(n);
    }
  }
}

void NeighborGrid::compute_keys(const double* const x[3], int32_t n) {
  const int dims = settings_.dimensions;
  struct Box {
    double lo[3] = {std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
                    std::numeric_limits<double>::max()};
    double hi[3] = {-std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(),
                    -std::numeric_limits<double>::max()};
  };
  const Box box = tbb::parallel_reduce(
      tbb::blocked_range<int32_t>(0, n, 8192), Box{},
      [&](const tbb::blocked_range<int32_t>& r, Box b) {
        // Four independent lanes per bound: one min chain per axis waits on each compare's latency.
        for (int a = 0; a < dims; ++a) {
          const double* xa = x[a];
          double lo[4] = {b.lo[a], b.lo[a], b.lo[a], b.lo[a]}, hi[4] = {b.hi[a], b.hi[a], b.hi[a], b.hi[a]};
          int32_t i = r.begin();
          for (; i + 4 <= r.end(); i += 4)
            for (int l = 0; l < 4; ++l) {
              lo[l] = xa[i + l] < lo[l] ? xa[i + l] : lo[l];
              hi[l] = xa[i + l] > hi[l] ? xa[i + l] : hi[l];
            }
          for (; i < r.end(); ++i) lo[0] = std::min(lo[0], xa[i]), hi[0] = std::max(hi[0], xa[i]);
          b.lo[a] = std::min(std::min(lo[0], lo[1]), std::min(lo[2], lo[3]));
          b.hi[a] = std::max(std::max(hi[0], hi[1]), std::max(hi[2], hi[3]));
        }
        return b;
      },
      [dims](Box a, const Box& b) {
        for (int k = 0; k < dims; ++k) {
          a.lo[k] = std::min(a.lo[k], b.lo[k]);
          a.hi[k] = std::max(a.hi[k], b.hi[k]);
        }
        return a;
      });
  const int64_t limit = max_cells(dims);
  for (int a = 0; a < 3; ++a) {
    if (a >= dims) {
      origin_[size_t(a)] = 0.0;
      extent_[size_t(a)] = 1;
      continue;
    }
    if (periodic_cells_[size_t(a)] > 0) {
      origin_[size_t(a)] = settings_.period_min[size_t(a)];
      extent_[size_t(a)] = periodic_cells_[size_t(a)];
      continue;
    }
    // One empty cell of margin on each side keeps neighbor coordinates non-negative.
    origin_[size_t(a)] = box.lo[a] - cell_[size_t(a)];
    const double span = (box.hi[a] - origin_[size_t(a)]) / cell_[size_t(a)];
    if (!(span < double(limit - 2)))
      throw std::runtime_error("particles spread over " + std::to_string(box.hi[a] - box.lo[a]) + " m along " +
                               std::string(1, char('x' + a)) + ", more than the neighbor grid addresses (" +
                               std::to_string(limit - 2) + " cells of " + std::to_string(cell_[size_t(a)]) +
                               " m); a particle has probably escaped the scene");
    extent_[size_t(a)] = int64_t(span) + 2;
  }
  if (!periodic_) {
    const int64_t top[3] = {extent_[0] - 1, extent_[1] - 1, extent_[2] - 1};
    // Chunks of 32k: the vector form does one in about 10 us, less than waking a second thread costs.
    tbb::parallel_for(tbb::blocked_range<int32_t>(0, n, 32768), [&](const tbb::blocked_range<int32_t>& r) {
      open_keys(x, dims, origin_.data(), cell_.data(), top, r.begin(), r.end(), keys_);
    });
    return;
  }
  tbb::parallel_for(tbb::blocked_range<int32_t>(0, n, 4096), [&](const tbb::blocked_range<int32_t>& r) {
    for (int32_t i = r.begin(); i < r.end(); ++i) {
      uint64_t c[3] = {0, 0, 0};
      for (int a = 0; a < dims; ++a) {
        int64_t k = int64_t(std::floor((x[a][i] - origin_[size_t(a)]) / cell_[size_t(a)]));
        const int64_t np = periodic_cells_[size_t(a)];
        if (np > 0) k = ((k % np) + np) % np;
        c[a] = uint64_t(std::clamp<int64_t>(k, 0, extent_[size_t(a)] - 1));
      }
      keys_[i] = dims == 3 ? spread3(c[0]) | (spread3(c[1]) << 1) | (spread3(c[2]) << 2)
                     : spread2(c[0]) | (spread2(c[1]) << 1);
    }
  });
}

const char* NeighborGrid::list_form() { return detail::list_row_form(); }

int64_t NeighborGrid::max_cells(int dimensions) { return dimensions == 3 ? max_cells_3d : max_cells_2d; }

bool NeighborGrid::merge_movers(int32_t n, std::vector<int32_t>& new_to_old) {
  // The particles whose key is the one they had at the last sort (the store was permuted by it since) are still
  // in key order; only the others (movers) need sorting, then one merge by (key, index) gives exactly the stable
  // sort's order. Verified, not assumed: out-of-order stayers (a restored or regrown store) fall back.
  // A particle's key at the last sort is its cell's (the cells of that sort, in particle order).
  if (cell_start_.empty() || cell_start_.back() != n) return false;
  const size_t most_moved = size_t(n) / 8;
  // The stayers in the key scratch, the movers in the index scratch (sort()'s layout).
  int32_t* stay = reinterpret_cast<int32_t*>(key_scratch_);
  int32_t* moved = index_scratch_;
  size_t stayed = 0, movers = 0;
  uint64_t last = 0;
  for (size_t c = 0; c + 1 < cell_start_.size(); ++c) {
    const uint64_t was = cell_keys_[c];
    for (int32_t i = cell_start_[c]; i < cell_start_[c + 1]; ++i) {
      const uint64_t k = keys_[i];
      if (k != was) {
        // More than an eighth moved: the full radix sort is cheaper than sorting them.
        if (movers == most_moved) return false;
        moved[movers++] = i;
        continue;
      }
      if (k < last) return false;
      last = k;
      stay[stayed++] = i;
    }
  }
  auto before = [&](int32_t a, int32_t b) { return keys_[a] != keys_[b] ? keys_[a] < keys_[b] : a < b; };
  std::sort(moved, moved + movers, before);
  std::merge(stay, stay + stayed, moved, moved + movers, new_to_old.begin(), before);
  // The stayers' scratch is free again: the sorted keys go there, for the cells.
  for (int32_t i = 0; i < n; ++i) key_scratch_[i] = keys_[new_to_old[size_t(i)]];
  find_cells(key_scratch_, size_t(n));
  identity_ = movers == 0;
  return true;
}

void NeighborGrid::sort(const double* const x[3], int32_t n, std::vector<int32_t>& new_to_old) {
  // One lend for the whole sort: the keys, then the radix passes' key and index scratch (the merge's stayers and
  // movers fit in those two).
  const size_t key_bytes = ScratchArena::aligned(size_t(n) * 8);
  auto* lent = static_cast<std::byte*>(scratch().lend(2 * key_bytes + size_t(n) * 4));
  keys_ = reinterpret_cast<uint64_t*>(lent);
  key_scratch_ = reinterpret_cast<uint64_t*>(lent + key_bytes);
  index_scratch_ = reinterpret_cast<int32_t*>(lent + 2 * key_bytes);
  compute_keys(x, n);
  new_to_old.resize(size_t(n));
  if (merge_movers(n, new_to_old)) return;
  identity_ = false;
  for (int32_t i = 0; i < n; ++i) new_to_old[size_t(i)] = i;
  uint64_t max_key = 0;
  for (int32_t i = 0; i < n; ++i) max_key = std::max(max_key, keys_[i]);
  int bits = 0;
  while (bits < 64 && (max_key >> bits) != 0) ++bits;
  // Each pass reads one pair of arrays and writes the other: the keys (sorted in place of the store-order ones,
  // which are not needed after) and new_to_old, and the scratch.
  uint64_t* key_from = keys_;
  int32_t* index_from = new_to_old.data();
  uint64_t* key_to = key_scratch_;
  int32_t* index_to = index_scratch_;
  // LSD radix sort: each pass is a stable counting sort on radix_bits of the key.
  std::vector<int32_t> count(size_t(1) << radix_bits);
  for (int shift = 0; shift < bits; shift += radix_bits) {
    std::fill(count.begin(), count.end(), 0);
    const uint64_t mask = (uint64_t(1) << radix_bits) - 1;
    for (int32_t i = 0; i < n; ++i) ++count[size_t((key_from[i] >> shift) & mask)];
    int32_t sum = 0;
    for (int32_t& c : count) {
      const int32_t t = c;
      c = sum;
      sum += t;
    }
    for (int32_t i = 0; i < n; ++i) {
      const size_t d = size_t((key_from[i] >> shift) & mask);
      const int32_t dst = count[d]++;
      key_to[dst] = key_from[i];
      index_to[dst] = index_from[i];
    }
    std::swap(key_from, key_to);
    std::swap(index_from, index_to);
  }
  // An odd number of passes leaves the result in the scratch.
  if (index_from != new_to_old.data()) std::copy_n(index_from, n, new_to_old.data());
  find_cells(key_from, size_t(n));
}

void NeighborGrid::find_cells(const uint64_t* sorted_keys, size_t n) {
  // Counted first, then filled branch-free (every key is written; the cell index advances where the key changes,
  // which with a few particles a cell no branch predicts); one spare entry takes the writes past the last start.
  size_t cells = n > 0 ? 1 : 0;
  for (size_t i = 1; i < n; ++i) cells += sorted_keys[i] != sorted_keys[i - 1] ? 1 : 0;
  cell_keys_.resize(cells + 1);
  cell_start_.resize(cells + 1);
  size_t c = 0;
  for (size_t i = 0; i < n; ++i) {
    const uint64_t k = sorted_keys[i];
    cell_keys_[c] = k;
    cell_start_[c] = int32_t(i);
    c += (i == 0 || k != sorted_keys[i - 1]) ? 1 : 0;
  }
  cell_keys_.resize(cells);
  cell_start_[cells] = int32_t(n);
  // A dense table from linear cell coordinates to occupied cells, when the bounding box is not much larger than
  // the particle count; otherwise neighbor cells are found by binary search over the sorted keys.
  const int64_t total = extent_[0] * extent_[1] * extent_[2];
  const bool had_table = use_table_ && cell_table_.size() == size_t(total);
  use_table_ = total <= 8 * int64_t(n) + 65536;
  if (!use_table_) return;
  // Only the entries the last build set need clearing when the table keeps its size (a 3D tank's table is a few
  // MB, its occupied cells a tenth of it).
  if (had_table)
    for (const int64_t l : cell_linear_) cell_table_[size_t(l)] = -1;
  else
    cell_table_.assign(size_t(total), -1);
  const int dims = settings_.dimensions;
  cell_linear_.resize(cell_keys_.size());
  interior_ = !periodic_;
  for (size_t ci = 0; ci < cell_keys_.size(); ++ci) {
    uint64_t c[3] = {0, 0, 0};
    if (dims == 3)
      morton_decode3(cell_keys_[ci], c[0], c[1], c[2]);
    else
      morton_decode2(cell_keys_[ci], c[0], c[1]);
    // The margin cell is there by construction; rounding in x - origin could still put the lowest particle in it.
    for (int a = 0; a < dims; ++a)
      if (c[a] < 1 || int64_t(c[a]) > extent_[size_t(a)] - 2) interior_ = false;
    const int64_t l = int64_t(c[0]) + extent_[0] * (int64_t(c[1]) + extent_[1] * int64_t(c[2]));
    cell_linear_[ci] = l;
    cell_table_[size_t(l)] = int32_t(ci);
  }
  // The table offsets of the neighbor cells within reach 1, in gather_ranges' order (z, then y, then x).
  table_offsets_.clear();
  const int zr = dims == 3 ? 1 : 0;
  for (int dz = -zr; dz <= zr; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) table_offsets_.push_back(dx + extent_[0] * (dy + extent_[1] * dz));
}

int NeighborGrid::gather_ranges(size_t cell, CellRange* out, int reach) const {
  // When every occupied cell lies at least one cell inside the table (no periodic axis; find_cells checks), its
  // neighbors are fixed offsets from it: no decoding and no bounds checks.
  if (reach == 1 && use_table_ && interior_) {
    const int32_t* table = cell_table_.data() + cell_linear_[cell];
    int count = 0;
    for (const int64_t off : table_offsets_) {
      const int32_t f = table[off];
      if (f >= 0) out[count++] = CellRange{cell_start_[size_t(f)], cell_start_[size_t(f) + 1], {0.0, 0.0, 0.0}};
    }
    return count;
  }
  const int dims = settings_.dimensions;
  uint64_t c[3] = {0, 0, 0};
  if (dims == 3)
    morton_decode3(cell_keys_[cell], c[0], c[1], c[2]);
  else
    morton_decode2(cell_keys_[cell], c[0], c[1]);
  int count = 0;
  const int zlo = dims == 3 ? -reach : 0, zhi = dims == 3 ? reach : 0;
  for (int dz = zlo; dz <= zhi; ++dz)
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        const int d[3] = {dx, dy, dz};
        uint64_t t[3] = {0, 0, 0};
        double shift[3] = {0.0, 0.0, 0.0};
        bool inside = true;
        for (int a = 0; a < dims && inside; ++a) {
          int64_t k = int64_t(c[a]) + d[a];
          const int64_t np = periodic_cells_[size_t(a)];
          if (np > 0) {
            // The image of a wrapped cell sits one period away.
            if (k < 0) {
              k += np;
              shift[a] = -settings_.period_length[size_t(a)];
            } else if (k >= np) {
              k -= np;
              shift[a] = settings_.period_length[size_t(a)];
            }
          } else if (k < 0 || k >= extent_[size_t(a)]) {
            inside = false;
          }
          t[a] = uint64_t(k);
        }
        if (!inside) continue;
        size_t ci;
        if (use_table_) {
          const int32_t found =
              cell_table_[size_t(int64_t(t[0]) + extent_[0] * (int64_t(t[1]) + extent_[1] * int64_t(t[2])))];
          if (found < 0) continue;
          ci = size_t(found);
        } else {
          const uint64_t key = dims == 3 ? morton3(t[0], t[1], t[2]) : morton2(t[0], t[1]);
          const auto it = std::lower_bound(cell_keys_.begin(), cell_keys_.end(), key);
          if (it == cell_keys_.end() || *it != key) continue;
          ci = size_t(it - cell_keys_.begin());
        }
        out[count++] = CellRange{cell_start_[ci], cell_start_[ci + 1], {shift[0], shift[1], shift[2]}};
      }
  return count;
}

void NeighborGrid::build(const double* const x[3], const int32_t* set_index, const InteractionMask& mask, int32_t n) {
  if (cell_start_.empty() || cell_start_.back() != n)
    throw std::logic_error("NeighborGrid::build: the particles are not those of the last sort (sort first)");
  const double h2 = settings_.support * settings_.support;
  const int sets = mask.sets();
  std::vector<uint8_t> row_all(size_t(sets), 1);
  for (int a = 0; a < sets; ++a)
    for (int b = 0; b < sets; ++b)
      if (!mask.allowed(a, b)) row_all[size_t(a)] = 0;
  const uint8_t* allow = mask.data();
  // Each row's list length, for close_up: scratch, lent for the build (the sort and the permutation are done).
  counts_ = static_cast<int32_t*>(scratch().lend((size_t(n) + 1) * sizeof(int32_t)));
  tbb::parallel_for(tbb::blocked_range<size_t>(0, size_t(n) + 1, 65536), [&](const tbb::blocked_range<size_t>& r) {
    std::fill(counts_ + r.begin(), counts_ + r.end(), 0);
  });
  const bool three_d = settings_.dimensions == 3;
  const detail::ListRowFn list_row = three_d ? detail::list_row_3d : detail::list_row_2d;

  // Per-thread candidate buffers: the cell's candidates gathered once into contiguous arrays (periodic shifts
  // applied), so each particle's list is one vector pass. Cache-line aligned (Aligned): a thread's small arrays,
  // rewritten every particle, must not share a line with another thread's, or both stall on every write (a
  // one-word array did: 2D lists took 2.5 times as long on 2 threads as on 1).
  struct Candidates {
    Aligned<double> x, y, z;  // padded with far-away entries to whole groups of 8 candidates
    Aligned<int32_t> j, out;  // out: a list that does not fit its sink's region (8 entries of slack)
    Aligned<double> fx, fy, fz;  // the candidates of the sets a masked row allows (same padding)
    Aligned<int32_t> fj;
    void reserve(size_t n) {
      const size_t padded = (n + 7) / 8 * 8;
      if (x.size() >= padded) return;
      x.resize(padded), y.resize(padded), z.resize(padded), j.resize(padded), out.resize(padded + 8);
      fx.resize(padded), fy.resize(padded), fz.resize(padded), fj.resize(padded);
    }
  };
  tbb::enumerable_thread_specific<Candidates> candidates;
  // One row's list, straight into the sink's region when it has room for every candidate (and the vector store's
  // slack), else through the scratch list.
  auto list_into = [&](ListSink& buf, Candidates& cand, int32_t i, const double* cx, const double* cy,
                       const double* cz, const int32_t* cj, int32_t padded) {
    int32_t* to = buf.room(int64_t(padded) + 8);
    const int32_t k = list_row(x[0][i], x[1][i], x[2][i], h2, cx, cy, cz, cj, padded, i, to ? to : cand.out.data());
    counts_[size_t(i) + 1] = k;
    if (to)
      buf.size += k;
    else
      buf.append(cand.out.data(), k);
  };
  // Lists the neighbors of every particle of cell ci into buf.
  auto visit_cell = [&](size_t ci, ListSink& buf, Candidates& cand) {
    // Cells holding only particles without lists (boundaries) need no neighbor lookup at all; a cell whose lists
    // all belong to one masked set (a wall listed against the fluid: ABI 1.5 boundary_lists) gathers only the
    // candidates that set may pair with, and none at all far from them.
    bool any_row = false, mixed = false;
    int32_t only_masked = -1;
    for (int32_t i = cell_start_[ci]; i < cell_start_[ci + 1] && !mixed; ++i) {
      const int32_t si = set_index[i];
      if (!mask.row_active(si)) continue;
      any_row = true;
      if (row_all[size_t(si)] || (only_masked >= 0 && only_masked != si)) mixed = true;
      only_masked = si;
    }
    if (!any_row) return;
    CellRange ranges[27];
    const int nr = gather_ranges(ci, ranges, 1);
    int32_t total = 0;
    for (int r = 0; r < nr; ++r) total += ranges[r].end - ranges[r].begin;
    cand.reserve(size_t(total));
    int32_t filtered_for = -1, ftotal = 0;
    auto pad_filtered = [&] {
      for (int32_t e = ftotal; e < (ftotal + 7) / 8 * 8; ++e) cand.fx[size_t(e)] = cand.fy[size_t(e)] = cand.fz[size_t(e)] = 1e300;
    };
    if (!mixed) {
      const uint8_t* allow_row = allow + size_t(only_masked) * size_t(sets);
      for (int r = 0; r < nr; ++r) {
        const CellRange& cr = ranges[r];
        for (int32_t j = cr.begin; j < cr.end; ++j) {
          if (!allow_row[set_index[j]]) continue;
          cand.fx[size_t(ftotal)] = x[0][j] + cr.shift[0];
          cand.fy[size_t(ftotal)] = x[1][j] + cr.shift[1];
          cand.fz[size_t(ftotal)] = three_d ? x[2][j] + cr.shift[2] : 0.0;
          cand.fj[size_t(ftotal)] = j;
          ++ftotal;
        }
      }
      if (ftotal == 0) return;
      filtered_for = only_masked;
      pad_filtered();
      total = 0;  // the full candidate arrays are not built: every list here sweeps the filtered ones
    }
    int32_t t = 0;
    for (int r = 0; r < nr && mixed; ++r) {
      const CellRange& cr = ranges[r];
      for (int32_t j = cr.begin; j < cr.end; ++j, ++t) {
        cand.x[size_t(t)] = x[0][j] + cr.shift[0];
        cand.y[size_t(t)] = x[1][j] + cr.shift[1];
        if (three_d) cand.z[size_t(t)] = x[2][j] + cr.shift[2];
        cand.j[size_t(t)] = j;
      }
    }
    const double* cx = cand.x.data();
    const double* cy = cand.y.data();
    const double* cz = cand.z.data();
    const int32_t* cj = cand.j.data();
    const int32_t padded = (total + 7) / 8 * 8;
    for (int32_t e = total; e < padded; ++e) cand.x[size_t(e)] = cand.y[size_t(e)] = cand.z[size_t(e)] = 1e300;
    // A masked row (interacts_with, or a wall listed only against fluid sets) sweeps only the candidates its set may
    // pair with, filtered once per cell and set.
    auto filter_for = [&](int32_t si) {
      if (filtered_for == si) return;
      filtered_for = si;
      const uint8_t* allow_row = allow + size_t(si) * size_t(sets);
      int32_t f = 0;
      for (int32_t e = 0; e < total; ++e) {
        if (!allow_row[set_index[cj[e]]]) continue;
        cand.fx[size_t(f)] = cx[e], cand.fy[size_t(f)] = cy[e], cand.fz[size_t(f)] = cz[e], cand.fj[size_t(f)] = cj[e];
        ++f;
      }
      ftotal = f;
      pad_filtered();
    };
    for (int32_t i = cell_start_[ci]; i < cell_start_[ci + 1]; ++i) {
      const int32_t si = set_index[i];
      if (!mask.row_active(si)) continue;
      if (!row_all[size_t(si)]) {
        filter_for(si);
        list_into(buf, cand, i, cand.fx.data(), cand.fy.data(), cand.fz.data(), cand.fj.data(), (ftotal + 7) / 8 * 8);
        continue;
      }
      list_into(buf, cand, i, cx, cy, cz, cj, padded);
    }
  };
  // Each fixed block of cells (a contiguous particle range) lists straight into its own region of neighbors_
  // (neighbor_list_regions.cpp). Neighbor order does not depend on the blocking.
  const size_t cells = cell_keys_.size();
  const size_t block = 64;
  const size_t blocks = (cells + block - 1) / block;
  auto sweep_blocks = [&](std::vector<ListSink>& sinks) {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, blocks, 1), [&](const tbb::blocked_range<size_t>& r) {
      Candidates& tmp = candidates.local();
      for (size_t b = r.begin(); b < r.end(); ++b) {
        // A local sink: neighbouring blocks' sinks share cache lines, and each list's append updates its size.
        ListSink sink = sinks[b];
        const size_t c1 = std::min(cells, (b + 1) * block);
        for (size_t ci = b * block; ci < c1; ++ci) visit_cell(ci, sink, tmp);
        sinks[b] = sink;
      }
    });
  };
  std::vector<ListSink> sinks(blocks);
  // The first build (no sizes yet) counts first, with sinks that hold nothing.
  if (offsets_.size() < 2) sweep_blocks(sinks);
  const std::vector<int64_t> region = reserve_regions(sinks, block);
  sweep_blocks(sinks);
  close_up(sinks, region, block, n);
}

void NeighborGrid::build_wide(const double* const x[3], const int32_t* set_index, const InteractionMask& mask, int32_t n,
                              double radius, std::vector<int32_t>& offsets, std::vector<int32_t>& neighbors) {
  const int dims = settings_.dimensions;
  double cell = cell_[0];
  for (int a = 1; a < dims; ++a) cell = std::min(cell, cell_[size_t(a)]);
  const int reach = int(std::ceil(radius / cell - 1e-12));
  for (int a = 0; a < dims; ++a)
    if (periodic_cells_[size_t(a)] > 0 && periodic_cells_[size_t(a)] < 2 * reach + 1)
      throw std::runtime_error("a wide neighbor list of radius " + std::to_string(radius) + " m needs a periodic axis of at least " +
                               std::to_string(2 * reach + 1) + " cells, axis " + std::string(1, char('x' + a)) + " has " +
                               std::to_string(periodic_cells_[size_t(a)]));
  const double r2 = radius * radius;
  const size_t cells = cell_keys_.size();
  if (wide_buffers_.size() < cells) wide_buffers_.resize(cells);
  std::vector<int32_t> counts(size_t(n) + 1, 0);
  const size_t span = size_t(2 * reach + 1);
  const size_t max_ranges = span * span * (dims == 3 ? span : 1);
  // Only the particles a row's set may list are its candidates (boundaries never are): gathered once per cell and
  // row set, then each row particle's list in one vector pass.
  const int sets = mask.sets();
  const bool three_d = dims == 3;
  const detail::ListRowFn list_row = three_d ? detail::list_row_3d : detail::list_row_2d;
  // The candidates one row set of a cell may list (mask-filtered, in particle order, padded to 8), built once per
  // cell and set: a steered fluid row sweeps only the control particles, a control row only the fluid.
  struct Candidates {
    int32_t set = -1;
    int32_t padded = 0;
    Aligned<double> x, y, z;
    Aligned<int32_t> j;
  };
  struct Scratch {
    std::vector<CellRange> ranges;
    Candidates slot[4];  // up to four row sets of one cell at a time (more are rebuilt as they come)
    int next = 0;
    Aligned<int32_t> out;
  };
  tbb::enumerable_thread_specific<Scratch> scratch;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, cells, 16), [&](const tbb::blocked_range<size_t>& r) {
    Scratch& sc = scratch.local();
    sc.ranges.resize(max_ranges);
    int nr = 0;
    auto candidates_for = [&](int32_t si) -> const Candidates& {
      for (const Candidates& c : sc.slot)
        if (c.set == si) return c;
      Candidates& c = sc.slot[sc.next];
      sc.next = (sc.next + 1) % 4;
      c.set = si;
      c.x.clear(), c.y.clear(), c.z.clear(), c.j.clear();
      const uint8_t* allow_row = mask.data() + size_t(si) * size_t(sets);
      for (int k = 0; k < nr; ++k) {
        const CellRange& cr = sc.ranges[size_t(k)];
        for (int32_t j = cr.begin; j < cr.end; ++j)
          if (allow_row[set_index[j]]) {
            c.x.push_back(x[0][j] + cr.shift[0]), c.y.push_back(x[1][j] + cr.shift[1]);
            c.z.push_back(three_d ? x[2][j] + cr.shift[2] : 0.0), c.j.push_back(j);
          }
      }
      c.padded = (int32_t(c.j.size()) + 7) / 8 * 8;
      c.x.resize(size_t(c.padded), 1e300), c.y.resize(size_t(c.padded), 1e300), c.z.resize(size_t(c.padded), 1e300);
      c.j.resize(size_t(c.padded), -1);
      if (sc.out.size() < size_t(c.padded) + 8) sc.out.resize(size_t(c.padded) + 8);
      return c;
    };
    for (size_t ci = r.begin(); ci < r.end(); ++ci) {
      std::vector<int32_t>& buf = wide_buffers_[ci];
      buf.clear();
      bool any_row = false;
      for (int32_t i = cell_start_[ci]; i < cell_start_[ci + 1] && !any_row; ++i) any_row = mask.row_active(set_index[i]);
      if (!any_row) continue;
      nr = gather_ranges(ci, sc.ranges.data(), reach);
      // Cells in particle order (each appears once: a periodic axis holds at least 2 reach + 1 cells), so every
      // particle's hits come out in particle order without a sort.
      std::sort(sc.ranges.begin(), sc.ranges.begin() + nr, [](const CellRange& a, const CellRange& b) { return a.begin < b.begin; });
      for (Candidates& c : sc.slot) c.set = -1;
      for (int32_t i = cell_start_[ci]; i < cell_start_[ci + 1]; ++i) {
        const int32_t si = set_index[i];
        if (!mask.row_active(si)) continue;
        const Candidates& c = candidates_for(si);
        const int32_t k = list_row(x[0][i], x[1][i], x[2][i], r2, c.x.data(), c.y.data(), c.z.data(), c.j.data(),
                                   c.padded, i, sc.out.data());
        buf.insert(buf.end(), sc.out.begin(), sc.out.begin() + k);
        counts[size_t(i) + 1] = k;
      }
    }
  });
  offsets.assign(size_t(n) + 1, 0);
  for (int32_t i = 0; i < n; ++i) {
    const int64_t next = int64_t(offsets[size_t(i)]) + counts[size_t(i) + 1];
    if (next > std::numeric_limits<int32_t>::max()) throw std::runtime_error("more than 2^31 wide neighbor pairs");
    offsets[size_t(i) + 1] = int32_t(next);
  }
  neighbors.resize(size_t(offsets[size_t(n)]));
  tbb::parallel_for(tbb::blocked_range<size_t>(0, cells, 64), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t ci = r.begin(); ci < r.end(); ++ci)
      std::copy(wide_buffers_[ci].begin(), wide_buffers_[ci].end(), neighbors.begin() + offsets[size_t(cell_start_[ci])]);
  });
}

}  // namespace usph::core
