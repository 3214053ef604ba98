#pragma once
/// A triangle mesh in its own (body) frame, SI units (m). Vertices are shared (indexed).
#include <array>
#include <string>
#include <vector>

#include "core/vec3.hpp"

namespace ft4dem::dem {

struct TriangleMesh {
  std::vector<Vec3> vertices;                 ///< m
  std::vector<std::array<int, 3>> triangles;  ///< indices into vertices, counter-clockwise = outward

  std::size_t size() const { return triangles.size(); }
  const Vec3& vertex(int t, int k) const { return vertices[triangles[t][k]]; }
  /// Unit normal of triangle t (right-hand rule on its vertex order).
  Vec3 normal(int t) const;
  /// Axis-aligned bounds.
  void bounds(Vec3& lo, Vec3& hi) const;
  /// Appends another mesh (for building meshes from parts).
  void append(const TriangleMesh& other);
  /// Merges vertices closer than `tolerance` (m); STL gives three copies of each vertex.
  void weld(double tolerance);
  /// True when every edge is shared by exactly two triangles (a closed surface).
  bool is_closed() const;
  /// Enclosed volume (m^3) by the divergence theorem; positive for outward normals.
  double volume() const;
};

/// A rigid transform applied to a mesh when it is loaded: scale, then rotate, then translate.
struct MeshTransform {
  double scale = 1.0;                 ///< e.g. 1e-3 for an STL in millimetres
  Vec3 rotation_axis{0.0, 0.0, 1.0};  ///< unit axis
  double rotation_angle = 0.0;        ///< rad
  Vec3 translation{};                 ///< m, applied after scale and rotation
};

void apply_transform(TriangleMesh& mesh, const MeshTransform& transform);

}  // namespace ft4dem::dem
