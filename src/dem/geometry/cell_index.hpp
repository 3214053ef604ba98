#pragma once
/// The index 0..n-1 of a uniform grid's cell along one axis, for a coordinate `u` measured in
/// cell widths from the grid's low corner: clamped before it is converted, so that a position
/// far outside the grid, or NaN (cell 0), never reaches an undefined float-to-int conversion.
/// Shared by the particles' CellGrid and the meshes' MeshGrid.

namespace ft4dem::dem {

inline int clamped_cell(double u, int n) {
  if (!(u > 0.0)) return 0;
  return u < n - 1 ? static_cast<int>(u) : n - 1;
}

}  // namespace ft4dem::dem
