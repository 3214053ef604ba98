#pragma once
/// Meshes built in code, shared by the geometry and physics tests.
#include "dem/geometry/triangle_mesh.hpp"

namespace ft4dem::test {

/// A flat square mesh in z = 0 of n x n cells of size h, each split along the same diagonal,
/// so that every interior vertex is shared by six triangles. Normals +z.
inline dem::TriangleMesh flat_grid(int n, double h) {
  dem::TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) m.vertices.push_back({i * h, j * h, 0.0});
  auto id = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return m;
}

}  // namespace ft4dem::test
