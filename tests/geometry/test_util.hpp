#pragma once
/// Helpers shared by the geometry tests.
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "core/error.hpp"
#include "dem/geometry/triangle_mesh.hpp"
#include "../common/meshes.hpp"
#include "../common/tmp_dir.hpp"

namespace ft4dem::test {

inline std::string tmp_path(const std::string& name) { return ft4test::tmp_dir() + "/" + name; }

inline std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = tmp_path(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// The message of the InputError thrown by f, or "" if none.
inline std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// The reference blade STL, or "" when ../shared/reference is absent.
inline std::string reference_file(const std::string& name) {
  const std::string path = std::string(FT4DEM_REFERENCE_DIR) + "/" + name;
  return std::filesystem::exists(path) ? path : std::string();
}

/// An axis-aligned box [lo, hi] as 12 outward triangles.
inline dem::TriangleMesh box(const Vec3& lo, const Vec3& hi) {
  dem::TriangleMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.push_back({(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z});
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  return m;
}

}  // namespace ft4dem::test
