// Fuzz target: STL files, ASCII and binary (told apart by content), as a blade or a scene's
// mesh wall reads them (read_stl, then the cell grid a wall builds over the mesh).
#include <algorithm>
#include <cstdint>

#include "dem/geometry/mesh_grid.hpp"
#include "dem/geometry/stl.hpp"
#include "fuzz_common.hpp"

using namespace ft4dem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::write_input("input.stl", data, size);
  fuzz::only_input_errors("read_stl", [&] {
    const dem::TriangleMesh m = dem::read_stl(path);
    if (m.size() == 0) return;
    Vec3 lo, hi;
    m.bounds(lo, hi);
    const double ext = std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z});
    dem::MeshGrid(m, std::max(ext / 100.0, 1e-3));
  });
  return 0;
}
