// Sets whose shapes overlap: a later set keeps only its lattice points at least a spacing from every
// earlier set's particle, so that overlapping shapes (a duck from a body sphere and a head sphere) make
// one clean union instead of coincident particles.
#pragma once

#include <array>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace usph::host {

class OccupiedSpace {
 public:
  explicit OccupiedSpace(double spacing) : cell_(spacing) {}
  // The points not closer than a spacing to an earlier kept point; they are kept from now on.
  std::vector<std::array<double, 3>> keep_free(const std::vector<std::array<double, 3>>& points);

 private:
  int64_t key(int64_t i, int64_t j, int64_t k) const { return (i * 73856093) ^ (j * 19349663) ^ (k * 83492791); }
  bool occupied(const std::array<double, 3>& p) const;
  double cell_;
  std::unordered_map<int64_t, std::vector<std::array<double, 3>>> cells_;
};

}  // namespace usph::host
