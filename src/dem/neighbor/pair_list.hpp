#pragma once
/// Neighbour search: a uniform cell grid binned by counting sort, and the half list of
/// particle pairs (i < j) closer than r_i + r_j + skin. Deterministic: the list is sorted by
/// (i, j) whatever the number of threads.
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace ft4dem::dem {

struct Pair {
  int i, j;
  bool operator<(const Pair& o) const { return i < o.i || (i == o.i && j < o.j); }
  bool operator==(const Pair& o) const = default;
};

/// A pair of a list the pair loop takes (Simulation's near list, its threads' lists): its
/// particles i < j and its index k in the pair list (the per-pair arrays' index), so that the
/// walk reads no second list.
struct PairRef {
  int i, j, k;
};

class CellGrid {
 public:
  /// Bins positions into cubic cells of at least `min_cell` (m) over [lo, hi]. Returns the index
  /// of the first particle outside the box, or -1.
  long build(const Vec3& lo, const Vec3& hi, double min_cell, const std::vector<Vec3>& x);
  /// Appends to `out` all pairs i < j with |x_i - x_j| < r_i + r_j + skin, sorted by (i, j).
  void pairs(const std::vector<Vec3>& x, const std::vector<double>& radius, double skin,
             std::vector<Pair>& out) const;
  int cell_of(const Vec3& p) const;
  std::size_t memory_bytes() const {
    return (cell_start_.capacity() + cell_items_.capacity() + particle_cell_.capacity()) * sizeof(int);
  }

 private:
  Vec3 lo_{};
  double cell_ = 1.0;
  int nx_ = 1, ny_ = 1, nz_ = 1;
  std::vector<int> cell_start_;  // CSR over cells
  std::vector<int> cell_items_;  // particle indices, ascending within each cell
  std::vector<int> particle_cell_;
};

/// The same list by testing every pair: the reference for tests.
std::vector<Pair> pairs_brute_force(const std::vector<Vec3>& x, const std::vector<double>& radius,
                                    double skin);

}  // namespace ft4dem::dem
