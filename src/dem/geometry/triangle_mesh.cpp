#include "dem/geometry/triangle_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>

namespace ft4dem::dem {

Vec3 TriangleMesh::normal(int t) const {
  const Vec3& a = vertex(t, 0);
  return normalized(cross(vertex(t, 1) - a, vertex(t, 2) - a));
}

void TriangleMesh::bounds(Vec3& lo, Vec3& hi) const {
  if (vertices.empty()) {
    lo = hi = Vec3{};
    return;
  }
  lo = hi = vertices.front();
  for (const Vec3& v : vertices) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], v[k]);
      hi[k] = std::max(hi[k], v[k]);
    }
  }
}

void TriangleMesh::append(const TriangleMesh& other) {
  const int offset = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  triangles.reserve(triangles.size() + other.triangles.size());
  for (const auto& t : other.triangles) triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
}

namespace {
struct CellKey {
  std::int64_t i, j, k;
  bool operator==(const CellKey&) const = default;
};
struct CellHash {
  std::size_t operator()(const CellKey& c) const {
    std::uint64_t h = static_cast<std::uint64_t>(c.i) * 0x9E3779B97F4A7C15ull;
    h ^= static_cast<std::uint64_t>(c.j) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
    h ^= static_cast<std::uint64_t>(c.k) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};
}  // namespace

void TriangleMesh::weld(double tolerance) {
  if (vertices.empty()) return;
  const double cell = tolerance > 0.0 ? 2.0 * tolerance : 1.0;
  const double tol2 = tolerance * tolerance;
  std::unordered_map<CellKey, std::vector<int>, CellHash> cells;
  cells.reserve(vertices.size());
  std::vector<Vec3> kept;
  kept.reserve(vertices.size());
  std::vector<int> remap(vertices.size());
  auto key_of = [cell](const Vec3& v) {
    return CellKey{static_cast<std::int64_t>(std::floor(v.x / cell)),
                   static_cast<std::int64_t>(std::floor(v.y / cell)),
                   static_cast<std::int64_t>(std::floor(v.z / cell))};
  };
  for (std::size_t n = 0; n < vertices.size(); ++n) {
    const Vec3& v = vertices[n];
    const CellKey c = key_of(v);
    int found = -1;
    for (std::int64_t di = -1; di <= 1 && found < 0; ++di)
      for (std::int64_t dj = -1; dj <= 1 && found < 0; ++dj)
        for (std::int64_t dk = -1; dk <= 1 && found < 0; ++dk) {
          auto it = cells.find(CellKey{c.i + di, c.j + dj, c.k + dk});
          if (it == cells.end()) continue;
          for (int m : it->second)
            if (norm2(kept[m] - v) <= tol2) {
              found = m;
              break;
            }
        }
    if (found < 0) {
      found = static_cast<int>(kept.size());
      kept.push_back(v);
      cells[c].push_back(found);
    }
    remap[n] = found;
  }
  vertices = std::move(kept);
  // Triangles collapsed by welding (two equal corners) have no area and are dropped.
  std::vector<std::array<int, 3>> tris;
  tris.reserve(triangles.size());
  for (const auto& t : triangles) {
    const std::array<int, 3> r{remap[t[0]], remap[t[1]], remap[t[2]]};
    if (r[0] != r[1] && r[1] != r[2] && r[0] != r[2]) tris.push_back(r);
  }
  triangles = std::move(tris);
}

bool TriangleMesh::is_closed() const {
  if (triangles.empty()) return false;
  std::unordered_map<std::uint64_t, int> count;
  count.reserve(3 * triangles.size());
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint64_t>(std::min(t[k], t[(k + 1) % 3]));
      const auto b = static_cast<std::uint64_t>(std::max(t[k], t[(k + 1) % 3]));
      ++count[(a << 32) | b];
    }
  return std::all_of(count.begin(), count.end(), [](const auto& kv) { return kv.second == 2; });
}

double TriangleMesh::volume() const {
  double v6 = 0.0;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const int ti = static_cast<int>(t);
    v6 += dot(vertex(ti, 0), cross(vertex(ti, 1), vertex(ti, 2)));
  }
  return v6 / 6.0;
}

void apply_transform(TriangleMesh& mesh, const MeshTransform& transform) {
  const Vec3 axis = normalized(transform.rotation_axis);
  const bool rotate_it = transform.rotation_angle != 0.0 && norm2(axis) > 0.0;
  for (Vec3& v : mesh.vertices) {
    Vec3 p = v * transform.scale;
    if (rotate_it) p = rotate(p, axis, transform.rotation_angle);
    v = p + transform.translation;
  }
  // A negative scale mirrors the mesh: keep the normals outward.
  if (transform.scale < 0.0)
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
}

}  // namespace ft4dem::dem
