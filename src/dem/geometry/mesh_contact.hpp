#pragma once
/// Sphere-triangle contact detection with one contact per touching patch: a sphere on a shared
/// edge or vertex of a flat mesh gets one contact, exactly as on an analytic plane.
#include <cstddef>
#include <vector>

#include "dem/geometry/triangle_mesh.hpp"

namespace ft4dem::dem {

class MeshGrid;

/// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

struct MeshContact {
  int triangle = -1;  ///< the triangle that owns the contact (history key)
  Vec3 point{};       ///< closest point on the mesh (mesh frame), m
  Vec3 normal{};      ///< unit vector from the contact point towards the sphere centre
  double overlap = 0.0;  ///< radius - distance, m (> 0 in contact)
};

/// Contacts of a sphere (centre, radius; mesh frame) with the listed candidate triangles.
/// Candidates are sorted by distance (deepest first, ties by triangle id); a contact whose closest
/// point lies on (within 1e-9 of the radius) a triangle that comes before it in that order is
/// dropped (it is not a local minimum of the distance over the mesh), so shared edges and
/// vertices count once and a flat mesh of many triangles acts as one plane, while two faces
/// meeting at a concave corner both push. Appends to `out`; returns the number added.
int mesh_contacts(const TriangleMesh& mesh, const std::vector<int>& candidates, const Vec3& center,
                  double radius, std::vector<MeshContact>& out);
/// The same for `count` candidates at `candidates` (a span of a longer list: no copy). With
/// `grid` (the mesh's own), a candidate it says the sphere cannot touch (MeshGrid::may_touch)
/// is skipped before the exact test: the same contacts, bit for bit, for less work.
int mesh_contacts(const TriangleMesh& mesh, const int* candidates, std::size_t count,
                  const Vec3& center, double radius, std::vector<MeshContact>& out,
                  const MeshGrid* grid = nullptr);

}  // namespace ft4dem::dem
