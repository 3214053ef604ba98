#pragma once
/// STL reading (ASCII and binary, told apart by content, not by the word "solid") and writing.
#include <string>

#include "dem/geometry/triangle_mesh.hpp"

namespace ft4dem::dem {

/// Reads an STL file, applies `transform`, welds duplicate vertices. Bad or truncated files
/// throw InputError naming the file and the line (ASCII) or byte offset (binary).
TriangleMesh read_stl(const std::string& path, const MeshTransform& transform = {});

/// Writes a binary STL (for inspecting generated meshes).
void write_stl_binary(const TriangleMesh& mesh, const std::string& path);

}  // namespace ft4dem::dem
