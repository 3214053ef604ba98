#include "dem/geometry/mesh_grid.hpp"

#include <algorithm>
#include <cmath>

#include "dem/geometry/cell_index.hpp"
#include "dem/geometry/mesh_contact.hpp"

namespace ft4dem::dem {

namespace {
/// Grids larger than this many cells get a coarser cell instead (a misconfigured cell size
/// must not exhaust memory); 4M cells is 16 MB of offsets.
constexpr double MAX_CELLS = 4.0e6;
}  // namespace

MeshGrid::MeshGrid(const TriangleMesh& mesh, double cell_size) {
  const int nt = static_cast<int>(mesh.size());
  tri_lo_.resize(nt);
  tri_hi_.resize(nt);
  tri_bounds_.resize(nt);
  Vec3 lo{}, hi{};
  for (int t = 0; t < nt; ++t) {
    Vec3 a = mesh.vertex(t, 0), b = a;
    for (int k = 1; k < 3; ++k) {
      const Vec3& v = mesh.vertex(t, k);
      for (int d = 0; d < 3; ++d) {
        a[d] = std::min(a[d], v[d]);
        b[d] = std::max(b[d], v[d]);
      }
    }
    tri_lo_[t] = a;
    tri_hi_[t] = b;
    Bounds& bt = tri_bounds_[t];
    const Vec3 &v0 = mesh.vertex(t, 0), &v1 = mesh.vertex(t, 1), &v2 = mesh.vertex(t, 2);
    const Vec3 e1 = v1 - v0, e2 = v2 - v0;
    const Vec3 c = cross(e1, e2);
    const double c2 = norm2(c);
    if (c2 > 1e-6 * norm2(e1) * norm2(e2) && std::isfinite(c2)) {
      bt.normal = c / std::sqrt(c2);
      bt.offset = dot(bt.normal, v0);
    }
    double scale = std::sqrt(std::max({norm2(e1), norm2(e2), norm2(v2 - v1)}));
    for (int d = 0; d < 3; ++d) scale += std::max(std::fabs(a[d]), std::fabs(b[d]));
    bt.slack = 1e-10 * scale;
    bt.lo = a - Vec3{bt.slack, bt.slack, bt.slack};
    bt.hi = b + Vec3{bt.slack, bt.slack, bt.slack};
    if (t == 0) {
      lo = a;
      hi = b;
    }
    for (int d = 0; d < 3; ++d) {
      lo[d] = std::min(lo[d], a[d]);
      hi[d] = std::max(hi[d], b[d]);
    }
  }
  const Vec3 ext = hi - lo;
  double cell = cell_size > 0.0 ? cell_size : std::max({ext.x, ext.y, ext.z, 1e-12});
  auto count = [&](double c) {
    return (std::floor(ext.x / c) + 1) * (std::floor(ext.y / c) + 1) * (std::floor(ext.z / c) + 1);
  };
  while (count(cell) > MAX_CELLS) cell *= 1.25;
  cell_ = cell;
  lo_ = lo;
  nx_ = static_cast<int>(std::floor(ext.x / cell)) + 1;
  ny_ = static_cast<int>(std::floor(ext.y / cell)) + 1;
  nz_ = static_cast<int>(std::floor(ext.z / cell)) + 1;
  if (nt == 0) nx_ = ny_ = nz_ = 0;

  tri_cell_lo_.resize(nt);
  tri_cell_hi_.resize(nt);
  const std::size_t ncell = static_cast<std::size_t>(nx_) * ny_ * nz_;
  std::vector<int> counts(ncell + 1, 0);
  for (int t = 0; t < nt; ++t) {
    tri_cell_lo_[t] = cell_of(tri_lo_[t]);
    tri_cell_hi_[t] = cell_of(tri_hi_[t]);
    const auto& a = tri_cell_lo_[t];
    const auto& b = tri_cell_hi_[t];
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int i = a[0]; i <= b[0]; ++i) ++counts[index(i, j, k) + 1];
  }
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] = cell_start_[c] + counts[c + 1];
  tri_of_cell_.resize(cell_start_[ncell]);
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (int t = 0; t < nt; ++t) {
    const auto& a = tri_cell_lo_[t];
    const auto& b = tri_cell_hi_[t];
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int i = a[0]; i <= b[0]; ++i) tri_of_cell_[fill[index(i, j, k)]++] = t;
  }
}

std::array<int, 3> MeshGrid::cell_of(const Vec3& p) const {
  return {clamped_cell((p.x - lo_.x) / cell_, nx_), clamped_cell((p.y - lo_.y) / cell_, ny_),
          clamped_cell((p.z - lo_.z) / cell_, nz_)};
}

void MeshGrid::candidates(const Vec3& center, double radius, std::vector<int>& out) const {
  if (nx_ == 0) return;
  const Vec3 qlo = center - Vec3{radius, radius, radius};
  const Vec3 qhi = center + Vec3{radius, radius, radius};
  const Vec3 glo = lo_;
  const Vec3 ghi = lo_ + Vec3{nx_ * cell_, ny_ * cell_, nz_ * cell_};
  for (int d = 0; d < 3; ++d)
    if (qhi[d] < glo[d] || qlo[d] > ghi[d]) return;  // every triangle lies inside the grid
  const std::array<int, 3> a = cell_of(qlo);
  const std::array<int, 3> b = cell_of(qhi);
  const std::size_t first = out.size();
  const double r2 = radius * radius;
  std::size_t listed = 0;
  for (int k = a[2]; k <= b[2]; ++k)
    for (int j = a[1]; j <= b[1]; ++j)
      for (int i = a[0]; i <= b[0]; ++i) {
        const std::size_t c = index(i, j, k);
        listed += static_cast<std::size_t>(cell_start_[c + 1] - cell_start_[c]);
      }
  // Every listed triangle is written and counted only where it is reported: no branch on the
  // tests, whose outcome is as good as random (BENCHMARKS.md, "The neighbour search without
  // branches").
  out.resize(first + listed);
  int* found = out.data() + first;
  std::size_t count = 0;
  for (int k = a[2]; k <= b[2]; ++k)
    for (int j = a[1]; j <= b[1]; ++j)
      for (int i = a[0]; i <= b[0]; ++i) {
        const std::size_t c = index(i, j, k);
        for (int n = cell_start_[c]; n < cell_start_[c + 1]; ++n) {
          const int t = tri_of_cell_[n];
          const auto& tl = tri_cell_lo_[t];
          // A triangle listed in several visited cells is reported only from the first of
          // them (the low corner of the overlap of its cell box and the query's): no duplicates,
          // no per-query scratch memory.
          const bool here = (i == std::max(a[0], tl[0])) & (j == std::max(a[1], tl[1])) &
                            (k == std::max(a[2], tl[2]));
          // The squared distance from the centre to the triangle's box: per axis the distance
          // below its low or above its high side, +0 inside (the terms of a sum from +0: the
          // same value as adding only the nonzero ones).
          double d2 = 0.0;
          for (int d = 0; d < 3; ++d) {
            const double v = center[d];
            const double e = std::max({tri_lo_[t][d] - v, v - tri_hi_[t][d], 0.0});
            d2 += e * e;
          }
          found[count] = t;
          count += here & (d2 <= r2);
        }
      }
  out.resize(first + count);
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
}

void MeshGrid::candidates_within(const TriangleMesh& mesh, const Vec3& center, double radius,
                                 std::vector<int>& out) const {
  const std::size_t first = out.size();
  candidates(center, radius, out);
  const double r2 = radius * radius;
  std::size_t kept = first;
  for (std::size_t n = first; n < out.size(); ++n) {
    const int t = out[n];
    const Vec3 q = closest_point_on_triangle(center, mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2));
    out[kept] = t;
    kept += norm2(center - q) <= r2;
  }
  out.resize(kept);
}

}  // namespace ft4dem::dem
