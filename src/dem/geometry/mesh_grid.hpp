#pragma once
/// A uniform cell grid over a mesh's triangles in the mesh's own frame, so that the triangles
/// near a sphere are found without testing every triangle. Built once for a rigid mesh.
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include "dem/geometry/triangle_mesh.hpp"

namespace ft4dem::dem {

class MeshGrid {
 public:
  MeshGrid() = default;
  /// `cell_size` in m (about a particle diameter is good); each triangle is listed in every cell
  /// its bounding box touches. A cell size that would give more than 4M cells is enlarged.
  MeshGrid(const TriangleMesh& mesh, double cell_size);
  /// Appends to `out` (without duplicates, sorted ascending) the triangles whose bounding box
  /// comes within `radius` of `center` (mesh frame). Does not clear `out`.
  void candidates(const Vec3& center, double radius, std::vector<int>& out) const;

  /// Like candidates(), then keeps only the triangles truly within `radius` of `center` (exact
  /// point-triangle distance). For a Verlet list built with radius + skin: on a finely
  /// triangulated blade it keeps tens of triangles per particle instead of the hundreds whose
  /// bounding boxes pass, so the per-step contact cost hardly grows with the triangle count.
  void candidates_within(const TriangleMesh& mesh, const Vec3& center, double radius,
                         std::vector<int>& out) const;

  /// A sphere as may_touch() tests it: its centre (mesh frame), its radius grown by 1e-6 and by
  /// 1e-10 of its coordinates' scale, and the box of that reach. Made once per sphere.
  struct Probe {
    Vec3 center, lo, hi;
    double reach;
  };
  static Probe probe(const Vec3& center, double radius) {
    const double reach =
        radius * (1.0 + 1e-6) +
        1e-10 * (std::fabs(center.x) + std::fabs(center.y) + std::fabs(center.z));
    return {center, center - Vec3{reach, reach, reach}, center + Vec3{reach, reach, reach}, reach};
  }
  /// False only when the sphere certainly does not touch triangle t: its centre is farther than
  /// the probe's reach plus the triangle's own slack (1e-10 of its coordinates' scale) from the
  /// triangle's bounding box or, for a well-shaped triangle, from its plane. The margin is far
  /// above the rounding of the exact test (closest_point_on_triangle): a cheap rejection before
  /// it that never drops a triangle the exact test would keep.
  bool may_touch(int t, const Probe& s) const {
    const Bounds& b = tri_bounds_[t];
    // The six comparisons and the plane's in one test (| not ||: one branch, not seven, and
    // whether a candidate passes is as good as random).
    const bool apart = (s.lo.x > b.hi.x) | (s.lo.y > b.hi.y) | (s.lo.z > b.hi.z) |
                       (s.hi.x < b.lo.x) | (s.hi.y < b.lo.y) | (s.hi.z < b.lo.z) |
                       (std::fabs(dot(s.center, b.normal) - b.offset) > s.reach + b.slack);
    return !apart;
  }

  double cell_size() const { return cell_; }
  std::array<int, 3> dims() const { return {nx_, ny_, nz_}; }

 private:
  Vec3 lo_{};
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<int> cell_start_;   // CSR: cell c holds tri_of_cell_[cell_start_[c] .. cell_start_[c+1])
  std::vector<int> tri_of_cell_;
  std::vector<Vec3> tri_lo_, tri_hi_;
  // Each triangle for may_touch(): its bounding box grown by its slack, its plane (unit normal
  // and offset, dot(normal, vertex 0); zero for a triangle whose normal is ill-conditioned --
  // the sine of the angle at vertex 0 below 1e-3, or not finite -- so that the plane never
  // rejects) and its slack, 1e-10 x (the sum over axes of its largest |coordinate| + its
  // longest edge), m.
  struct Bounds {
    Vec3 lo, hi, normal;
    double offset = 0.0, slack = 0.0;
  };
  std::vector<Bounds> tri_bounds_;
  std::vector<std::array<int, 3>> tri_cell_lo_, tri_cell_hi_;  // each triangle's cell box

  std::array<int, 3> cell_of(const Vec3& p) const;  // clamped into the grid
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * ny_ + j) * nx_ + i;
  }
};

}  // namespace ft4dem::dem
