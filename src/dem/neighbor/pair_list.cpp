#include "dem/neighbor/pair_list.hpp"

#include <algorithm>
#include <cmath>

#include "dem/geometry/cell_index.hpp"

namespace ft4dem::dem {

// Clamped before converting (geometry/cell_index.hpp): a position far outside the grid reached
// an undefined conversion here (found by fuzz_state_file); the same index wherever it was defined.
int CellGrid::cell_of(const Vec3& p) const {
  const int cx = clamped_cell((p.x - lo_.x) / cell_, nx_);
  const int cy = clamped_cell((p.y - lo_.y) / cell_, ny_);
  const int cz = clamped_cell((p.z - lo_.z) / cell_, nz_);
  return (cz * ny_ + cy) * nx_ + cx;
}

long CellGrid::build(const Vec3& lo, const Vec3& hi, double min_cell, const std::vector<Vec3>& x) {
  lo_ = lo;
  const Vec3 ext = hi - lo;
  cell_ = min_cell;
  // Keep the grid within a sane memory bound by growing the cells if the box is huge.
  auto count = [&](double c) {
    return std::max(1.0, std::floor(ext.x / c)) * std::max(1.0, std::floor(ext.y / c)) *
           std::max(1.0, std::floor(ext.z / c));
  };
  while (count(cell_) > 2.0e7) cell_ *= 1.26;
  nx_ = std::max(1, static_cast<int>(ext.x / cell_));
  ny_ = std::max(1, static_cast<int>(ext.y / cell_));
  nz_ = std::max(1, static_cast<int>(ext.z / cell_));
  // Cells are at least `cell_` wide: stretch them to cover the box exactly.
  cell_ = std::max({ext.x / nx_, ext.y / ny_, ext.z / nz_, cell_});
  const std::size_t n = x.size();
  const std::size_t ncell = static_cast<std::size_t>(nx_) * ny_ * nz_;
  particle_cell_.resize(n);
  cell_start_.assign(ncell + 1, 0);
  long outside = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = x[i];
    if (outside < 0 && !(p.x >= lo.x && p.y >= lo.y && p.z >= lo.z && p.x <= hi.x &&
                         p.y <= hi.y && p.z <= hi.z))
      outside = static_cast<long>(i);
    const int c = cell_of(p);
    particle_cell_[i] = c;
    ++cell_start_[c + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_items_.resize(n);
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) cell_items_[fill[particle_cell_[i]]++] = static_cast<int>(i);
  return outside;
}

void CellGrid::pairs(const std::vector<Vec3>& x, const std::vector<double>& radius, double skin,
                     std::vector<Pair>& out) const {
  const int n = static_cast<int>(x.size());
  constexpr int CHUNK = 128;  // small enough that two threads share a 1,500-sphere bed evenly
  const int nchunk = (n + CHUNK - 1) / CHUNK;
  std::vector<std::vector<Pair>> chunk_pairs(nchunk);
#pragma omp parallel for schedule(dynamic, 1) if (nchunk > 1)
  for (int ch = 0; ch < nchunk; ++ch) {
    // Filled here and moved into place at the end: the vectors of chunk_pairs share cache
    // lines, and a thread growing one would stall the other's.
    std::vector<Pair> local;
    local.reserve(static_cast<std::size_t>(CHUNK) * 16);
    for (int i = ch * CHUNK; i < std::min(n, (ch + 1) * CHUNK); ++i) {
      const int c = particle_cell_[i];
      const int cx = c % nx_, cy = (c / nx_) % ny_, cz = c / (nx_ * ny_);
      // The three cells of a row along x are consecutive, and so are their particles in
      // cell_items_: one run of them per row, nine rows.
      const int x_lo = std::max(cx - 1, 0), x_hi = std::min(cx + 1, nx_ - 1);
      int run_begin[9], run_end[9], runs = 0;
      std::size_t candidates = 0;
      for (int dz = -1; dz <= 1; ++dz) {
        const int z = cz + dz;
        if (z < 0 || z >= nz_) continue;
        for (int dy = -1; dy <= 1; ++dy) {
          const int y = cy + dy;
          if (y < 0 || y >= ny_) continue;
          const int row0 = (z * ny_ + y) * nx_;
          run_begin[runs] = cell_start_[row0 + x_lo];
          run_end[runs] = cell_start_[row0 + x_hi + 1];
          candidates += static_cast<std::size_t>(run_end[runs] - run_begin[runs]);
          ++runs;
        }
      }
      // Every candidate is written and counted only where it pairs: no branch on the tests
      // (whether j > i and within reach follows no pattern a branch predictor learns;
      // BENCHMARKS.md, "The neighbour search without branches").
      const std::size_t first = local.size();
      local.resize(first + candidates);
      Pair* row = local.data() + first;
      std::size_t found = 0;
      const Vec3 xi = x[i];
      const double ri = radius[i];
      for (int r = 0; r < runs; ++r)
        for (int k = run_begin[r]; k < run_end[r]; ++k) {
          const int j = cell_items_[k];
          const double cut = ri + radius[j] + skin;
          row[found] = {i, j};
          found += (j > i) & (norm2(xi - x[j]) < cut * cut);
        }
      std::sort(row, row + found);
      local.resize(first + found);
    }
    chunk_pairs[ch] = std::move(local);
  }
  out.clear();
  std::size_t total = 0;
  for (const auto& v : chunk_pairs) total += v.size();
  out.reserve(total);
  for (const auto& v : chunk_pairs) out.insert(out.end(), v.begin(), v.end());
}

std::vector<Pair> pairs_brute_force(const std::vector<Vec3>& x, const std::vector<double>& radius,
                                    double skin) {
  std::vector<Pair> out;
  const int n = static_cast<int>(x.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const double cut = radius[i] + radius[j] + skin;
      if (norm2(x[i] - x[j]) < cut * cut) out.push_back({i, j});
    }
  return out;
}

}  // namespace ft4dem::dem
