#pragma once
/// A uniform cell grid over a mesh's triangles in the mesh's own frame, so that the triangles
/// near a sphere are found without testing every triangle. Built once for a rigid mesh.
#include <array>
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

  double cell_size() const { return cell_; }
  std::array<int, 3> dims() const { return {nx_, ny_, nz_}; }

 private:
  Vec3 lo_{};
  double cell_ = 1.0;
  int nx_ = 0, ny_ = 0, nz_ = 0;
  std::vector<int> cell_start_;   // CSR: cell c holds tri_of_cell_[cell_start_[c] .. cell_start_[c+1])
  std::vector<int> tri_of_cell_;
  std::vector<Vec3> tri_lo_, tri_hi_;
  std::vector<std::array<int, 3>> tri_cell_lo_, tri_cell_hi_;  // each triangle's cell box

  std::array<int, 3> cell_of(const Vec3& p) const;  // clamped into the grid
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * ny_ + j) * nx_ + i;
  }
};

}  // namespace ft4dem::dem
