// Uniform neighbor grid: Morton-keyed counting (radix) sort of particles by cell and CSR neighbor lists.
//
// Each step: sort() computes every particle's cell key and a stable permutation that orders particles by key
// (the caller applies it to the particle store); build() then lists, for every particle whose set has any
// interaction, the particles of interacting sets closer than the support radius H (self excluded), as one flat
// int32 CSR array. 2D and 3D; an axis may be periodic (minimum image). The cell size is at least H.
//
// Thread-safety: one grid per simulation; sort() and build() run TBB-parallel internally.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "usph/core/scratch_arena.hpp"

namespace usph::core {

struct GridSettings {
  int dimensions = 3;
  double support = 0.0;                  // H
  std::array<double, 3> period_min{};    // start of each periodic axis
  std::array<double, 3> period_length{}; // > 0: periodic with that length
};

// Which sets' particles appear in which sets' lists: row set a lists neighbors from set b when allowed(a, b).
class InteractionMask {
 public:
  explicit InteractionMask(int sets = 0) : sets_(sets), allow_(size_t(sets) * size_t(sets), 1), row_(size_t(sets), 1) {}
  int sets() const { return sets_; }
  void set(int a, int b, bool allow) {
    allow_[size_t(a) * size_t(sets_) + size_t(b)] = allow ? 1 : 0;
    update_row(a);
  }
  bool allowed(int a, int b) const { return allow_[size_t(a) * size_t(sets_) + size_t(b)] != 0; }
  // A row with no allowed column: its particles get empty neighbor lists for free.
  bool row_active(int a) const { return row_[size_t(a)] != 0; }
  const uint8_t* data() const { return allow_.data(); }

 private:
  void update_row(int a) {
    uint8_t any = 0;
    for (int b = 0; b < sets_; ++b) any |= allow_[size_t(a) * size_t(sets_) + size_t(b)];
    row_[size_t(a)] = any;
  }
  int sets_;
  std::vector<uint8_t> allow_;
  std::vector<uint8_t> row_;
};

class NeighborGrid {
 public:
  explicit NeighborGrid(GridSettings settings);

  // Computes cell keys and the stable permutation new_to_old that sorts particles by key. Throws
  // std::runtime_error when the particles spread over more cells than a 64-bit Morton key can address.
  void sort(const double* const x[3], int32_t n, std::vector<int32_t>& new_to_old);
  // The sort's scratch comes from `arena` (which must outlive the grid) instead of the grid's own.
  void share_scratch(ScratchArena* arena) { shared_scratch_ = arena; }
  // Whether the last sort left every particle where it was (new_to_old is the identity).
  bool last_sort_identity() const { return identity_; }
  // Builds the CSR lists for positions already in sorted order (after the permutation was applied); the particles
  // must be those of the last sort (std::logic_error otherwise).
  void build(const double* const x[3], const int32_t* set_index, const InteractionMask& mask, int32_t n);

  // A second list from the same cells (after build(), same order), of radius `radius` >= H: for every particle of a
  // row set of `mask`, the particles of its allowed column sets closer than radius, self excluded, each list in
  // particle order. Throws std::runtime_error when a periodic axis is too short for the radius.
  void build_wide(const double* const x[3], const int32_t* set_index, const InteractionMask& mask, int32_t n,
                  double radius, std::vector<int32_t>& offsets, std::vector<int32_t>& neighbors);

  const std::vector<int32_t>& offsets() const { return offsets_; }
  const std::vector<int32_t>& neighbors() const { return neighbors_; }
  int64_t pair_count() const { return int64_t(neighbors_.size()); }
  int64_t cell_count() const { return int64_t(cell_keys_.size()); }
  const GridSettings& settings() const { return settings_; }
  // The last build: the blocks of cells whose lists outgrew the region reserved for them, and whether that sent
  // every block through a buffer (they outgrew the slack of the blocks before them too) instead of closing up in place.
  struct ListBuildStats {
    int32_t outgrown_blocks = 0;
    bool buffered = false;
    int32_t parallel_rounds = 0;  // rounds of blocks closed up in parallel (neighbor_list_regions.cpp)
  };
  const ListBuildStats& last_list_build() const { return last_build_; }
  // The vector form the list build runs ("avx512", "avx2" or "sse2"): the widest the CPU has, picked at load
  // time, capped by the environment variable USPH_SIMD (avx2 or sse2). Every form lists the same neighbors.
  static const char* list_form();
  // Cells a Morton key addresses along one non-periodic axis (2^21 in 3D, 2^31 in 2D), margins included.
  static int64_t max_cells(int dimensions);
  // Cell edge per axis (>= H; periodic axes divide their period evenly).
  double cell_size(int axis) const { return cell_[size_t(axis)]; }

 private:
  struct CellRange {
    int32_t begin, end;
    double shift[3];
  };
  void compute_keys(const double* const x[3], int32_t n);
  // The occupied cells, their particle ranges and the cell table from the keys in sorted order (within sort()).
  void find_cells(const uint64_t* sorted_keys, size_t n);
  // The particle ranges of the cells within `reach` cells of `cell` (out holds (2 reach + 1)^D entries).
  int gather_ranges(size_t cell, CellRange* out, int reach) const;

  GridSettings settings_;
  std::array<double, 3> cell_{};
  std::array<int64_t, 3> periodic_cells_{};  // cells per periodic axis, 0 if not periodic
  std::array<double, 3> origin_{};
  std::array<int64_t, 3> extent_{};  // cells per axis over the current bounding box
  // Lent for one sort (sort()): the keys in store order, and the radix passes' key and index scratch. The next sort
  // tells movers by the cells (cell_keys_, cell_start_), which hold every particle's key of this one.
  uint64_t* keys_ = nullptr;
  uint64_t* key_scratch_ = nullptr;
  int32_t* index_scratch_ = nullptr;
  // The sort's scratch (radix passes, the merge's stayers and movers): lent from the simulation's arena when it
  // shares one, else from the grid's own.
  ScratchArena own_scratch_;
  ScratchArena* shared_scratch_ = nullptr;
  ScratchArena& scratch() { return shared_scratch_ ? *shared_scratch_ : own_scratch_; }
  bool identity_ = false;
  // sort()'s fast path when few particles changed cell since the last sort (false: do the full radix sort).
  bool merge_movers(int32_t n, std::vector<int32_t>& new_to_old);
  std::vector<uint64_t> cell_keys_;   // unique sorted keys
  std::vector<int32_t> cell_start_;   // cell_keys_.size() + 1 particle offsets
  std::vector<int32_t> cell_table_;   // linear cell coordinate -> occupied cell index, or -1
  bool use_table_ = false;
  bool periodic_ = false;              // any periodic axis
  bool interior_ = false;              // no periodic axis, and every occupied cell has all its neighbors in the table
  std::vector<int64_t> cell_linear_;   // occupied cell -> its linear table coordinate (when use_table_)
  std::vector<int64_t> table_offsets_; // linear offsets of the reach-1 neighbor cells, in gather_ranges' order
  std::vector<int32_t> offsets_, neighbors_;
  int32_t* counts_ = nullptr;  // each row's list length, lent for one build
  ListBuildStats last_build_;
  // Where a block of cells lists its neighbors: a reserved region of neighbors_, then (past its capacity) a buffer
  // of its own. A sink with no region and no buffer only counts.
  struct ListSink {
    int32_t* region = nullptr;
    int64_t capacity = 0;
    std::vector<int32_t>* spill = nullptr;
    int64_t size = 0;
    bool overflowed = false;
    // Where a list of at most `most` entries may be written in place (size then grows by what was written), or
    // nullptr when the region cannot hold it.
    int32_t* room(int64_t most) const { return !overflowed && size + most <= capacity ? region + size : nullptr; }
    void append(const int32_t* p, int32_t k) {
      if (!overflowed && size + k <= capacity) {
        std::copy(p, p + k, region + size);
      } else if (spill) {
        if (!overflowed) spill->assign(region, region + size), overflowed = true;
        spill->insert(spill->end(), p, p + k);
      }
      size += k;
    }
  };
  std::vector<std::vector<int32_t>> block_buffers_;  // per block of cells, used only past its region
  // neighbor_list_regions.cpp: block b's particle range; its region of neighbors_ reserved and the sinks pointed
  // at them (returns the region starts, blocks + 1); the lists closed up into CSR form with offsets_.
  std::pair<int32_t, int32_t> block_particles(size_t b, size_t block) const;
  void make_room(size_t entries);
  std::vector<int64_t> reserve_regions(std::vector<ListSink>& sinks, size_t block);
  void close_up(const std::vector<ListSink>& sinks, const std::vector<int64_t>& region, size_t block, int32_t n);
  std::vector<std::vector<int32_t>> wide_buffers_;   // per cell, for build_wide
};

// Morton code helpers (exposed for tests).
uint64_t morton2(uint64_t x, uint64_t y);
uint64_t morton3(uint64_t x, uint64_t y, uint64_t z);
void morton_decode2(uint64_t key, uint64_t& x, uint64_t& y);
void morton_decode3(uint64_t key, uint64_t& x, uint64_t& y, uint64_t& z);

}  // namespace usph::core
