#include "dem/geometry/mesh_contact.hpp"

#include <algorithm>
#include <cmath>

#include "dem/geometry/mesh_grid.hpp"

namespace ft4dem::dem {

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;  // vertex region a
  const Vec3 bp = p - b;
  const double d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0.0 && d4 <= d3) return b;  // vertex region b
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + ab * (d1 / (d1 - d3));  // edge ab
  const Vec3 cp = p - c;
  const double d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0.0 && d5 <= d6) return c;  // vertex region c
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + ac * (d2 / (d2 - d6));  // edge ac
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));  // edge bc
  const double denom = va + vb + vc;
  if (!(std::abs(denom) > 0.0)) return a;  // degenerate (zero-area) triangle
  const double v = vb / denom, w = vc / denom;
  return a + ab * v + ac * w;  // inside the face
}

int mesh_contacts(const TriangleMesh& mesh, const std::vector<int>& candidates, const Vec3& center,
                  double radius, std::vector<MeshContact>& out) {
  return mesh_contacts(mesh, candidates.data(), candidates.size(), center, radius, out);
}

int mesh_contacts(const TriangleMesh& mesh, const int* candidates, std::size_t count,
                  const Vec3& center, double radius, std::vector<MeshContact>& out,
                  const MeshGrid* grid) {
  const std::size_t first = out.size();
  const double r2 = radius * radius;
  const MeshGrid::Probe probe = MeshGrid::probe(center, radius);
  for (std::size_t n = 0; n < count; ++n) {
    const int t = candidates[n];
    if (grid && !grid->may_touch(t, probe)) continue;
    const Vec3 q = closest_point_on_triangle(center, mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2));
    const Vec3 d = center - q;
    const double dist2 = norm2(d);
    if (dist2 >= r2) continue;
    const double dist = std::sqrt(dist2);
    MeshContact c;
    c.triangle = t;
    c.point = q;
    // A centre exactly on the surface has no direction of its own: use the face normal.
    c.normal = dist > 0.0 ? d / dist : mesh.normal(t);
    c.overlap = radius - dist;
    out.push_back(c);
  }
  if (out.size() - first <= 1) return static_cast<int>(out.size() - first);
  // Deepest first; ties broken by triangle id so that the owner is deterministic.
  std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(),
            [](const MeshContact& x, const MeshContact& y) {
              if (x.overlap != y.overlap) return x.overlap > y.overlap;
              return x.triangle < y.triangle;
            });
  // Keep a contact only if its closest point lies on no triangle that comes before it (as
  // close or closer, kept or not). Such a point is not a local minimum of the distance over the
  // mesh: triangles sharing the touched edge or vertex give the same point and count once, a
  // triangle whose nearest edge lies inside the contact patch of a flat mesh is dropped, while
  // faces meeting at a concave corner touch at separate minima and all push.
  const double tol = 1e-9 * radius;
  const double tol2 = tol * tol;
  // A dropped contact is marked by complementing its triangle id (~t < 0) in place: it still
  // counts as coming before the later ones, and no scratch memory is needed.
  for (std::size_t n = first + 1; n < out.size(); ++n) {
    for (std::size_t m = first; m < n; ++m) {
      const int s = out[m].triangle >= 0 ? out[m].triangle : ~out[m].triangle;
      const Vec3& p = out[n].point;
      const Vec3 &a = mesh.vertex(s, 0), &b = mesh.vertex(s, 1), &c = mesh.vertex(s, 2);
      // Cheap rejection: a point outside the triangle's (grown) box is not on it.
      bool outside = false;
      for (int d = 0; d < 3 && !outside; ++d)
        outside = p[d] < std::min({a[d], b[d], c[d]}) - tol || p[d] > std::max({a[d], b[d], c[d]}) + tol;
      if (outside) continue;
      const Vec3 q = closest_point_on_triangle(p, a, b, c);
      if (norm2(q - p) <= tol2) {
        out[n].triangle = ~out[n].triangle;
        break;
      }
    }
  }
  std::size_t kept = first;
  for (std::size_t n = first; n < out.size(); ++n)
    if (out[n].triangle >= 0) out[kept++] = out[n];
  out.resize(kept);
  return static_cast<int>(kept - first);
}

}  // namespace ft4dem::dem
