#include "dem/geometry/stl.hpp"

#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>

#include "core/error.hpp"

namespace ft4dem::dem {

namespace {

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open STL file (" + std::strerror(errno) + ")");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::uint32_t read_u32_le(const char* p) {
  const auto* b = reinterpret_cast<const unsigned char*>(p);
  return static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
         (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
}

float read_f32_le(const char* p) {
  const std::uint32_t u = read_u32_le(p);
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

void write_u32_le(std::ostream& os, std::uint32_t u) {
  const char b[4] = {static_cast<char>(u & 0xFF), static_cast<char>((u >> 8) & 0xFF),
                     static_cast<char>((u >> 16) & 0xFF), static_cast<char>((u >> 24) & 0xFF)};
  os.write(b, 4);
}

void write_f32_le(std::ostream& os, double v) {
  const float f = static_cast<float>(v);
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  write_u32_le(os, u);
}

constexpr std::size_t BINARY_HEADER = 84;
constexpr std::size_t BINARY_RECORD = 50;

/// A binary STL is recognised by its size: 84 + 50 n bytes with n from the header. Many binary
/// files begin with "solid" too, so the word alone decides nothing.
bool looks_binary(const std::string& data) {
  if (data.size() < BINARY_HEADER) return false;
  const std::uint64_t n = read_u32_le(data.data() + 80);
  return BINARY_HEADER + BINARY_RECORD * n == data.size();
}

bool starts_with_solid(const std::string& data) {
  std::size_t i = 0;
  while (i < data.size() && std::isspace(static_cast<unsigned char>(data[i]))) ++i;
  return data.compare(i, 5, "solid") == 0;
}

TriangleMesh parse_binary(const std::string& data, const std::string& path) {
  if (data.size() < BINARY_HEADER)
    throw InputError(path + ": byte " + std::to_string(data.size()) +
                     ": truncated binary STL (header needs 84 bytes)");
  const std::uint64_t n = read_u32_le(data.data() + 80);
  const std::uint64_t expected = BINARY_HEADER + BINARY_RECORD * n;
  if (data.size() < expected) {
    const std::uint64_t whole = (data.size() - BINARY_HEADER) / BINARY_RECORD;
    throw InputError(path + ": byte " + std::to_string(BINARY_HEADER + BINARY_RECORD * whole) +
                     ": truncated binary STL: header says " + std::to_string(n) +
                     " triangles (" + std::to_string(expected) + " bytes), file has " +
                     std::to_string(data.size()) + " bytes");
  }
  if (data.size() > expected)
    throw InputError(path + ": byte " + std::to_string(expected) + ": binary STL has " +
                     std::to_string(data.size() - expected) + " bytes after the " +
                     std::to_string(n) + " triangles its header announces");
  if (n == 0) throw InputError(path + ": byte 80: binary STL holds no triangles");
  TriangleMesh mesh;
  mesh.vertices.reserve(3 * n);
  mesh.triangles.reserve(n);
  for (std::uint64_t t = 0; t < n; ++t) {
    const std::size_t base = BINARY_HEADER + BINARY_RECORD * t;
    for (int k = 0; k < 3; ++k) {
      const std::size_t off = base + 12 + 12 * static_cast<std::size_t>(k);
      Vec3 v{read_f32_le(data.data() + off), read_f32_le(data.data() + off + 4),
             read_f32_le(data.data() + off + 8)};
      if (!is_finite(v))
        throw InputError(path + ": byte " + std::to_string(off) +
                         ": vertex is not a finite number (not an STL file?)");
      mesh.vertices.push_back(v);
    }
    const int i0 = static_cast<int>(3 * t);
    mesh.triangles.push_back({i0, i0 + 1, i0 + 2});
  }
  return mesh;
}

/// Line-by-line tokenizer for ASCII STL that knows the current line number.
class AsciiReader {
 public:
  AsciiReader(const std::string& data, const std::string& path) : data_(data), path_(path) {}

  /// Next whitespace-separated token, or an empty view at the end of the file.
  std::string_view next() {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
    const std::size_t start = pos_;
    while (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    token_line_ = line_;
    return std::string_view(data_).substr(start, pos_ - start);
  }
  void rest_of_line() {
    while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
  }
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(where(path_, token_line_, "") + ": " + message);
  }
  void expect(std::string_view word) {
    const std::string_view t = next();
    if (t.empty()) fail("file ends where '" + std::string(word) + "' was expected (truncated ASCII STL?)");
    if (t != word) fail("expected '" + std::string(word) + "', found '" + std::string(t) + "'");
  }
  double number(const char* what) {
    const std::string_view t = next();
    if (t.empty()) fail(std::string("file ends where a ") + what + " coordinate was expected (truncated ASCII STL?)");
    std::string s(t);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size() || !std::isfinite(v))
      fail(std::string("bad ") + what + " coordinate '" + s + "'");
    return v;
  }

 private:
  const std::string& data_;
  const std::string& path_;
  std::size_t pos_ = 0;
  long line_ = 1;
  long token_line_ = 1;
};

TriangleMesh parse_ascii(const std::string& data, const std::string& path) {
  AsciiReader r(data, path);
  TriangleMesh mesh;
  r.expect("solid");
  r.rest_of_line();  // the solid's name, possibly empty or with spaces
  for (;;) {
    const std::string_view t = r.next();
    if (t.empty()) r.fail("file ends without 'endsolid' (truncated ASCII STL?)");
    if (t == "endsolid") {
      r.rest_of_line();
      const std::string_view more = r.next();
      if (more.empty()) break;
      if (more != "solid") r.fail("expected 'solid' or the end of the file, found '" + std::string(more) + "'");
      r.rest_of_line();
      continue;
    }
    if (t != "facet") r.fail("expected 'facet' or 'endsolid', found '" + std::string(t) + "'");
    r.expect("normal");
    for (int k = 0; k < 3; ++k) r.number("normal");
    r.expect("outer");
    r.expect("loop");
    const int i0 = static_cast<int>(mesh.vertices.size());
    for (int k = 0; k < 3; ++k) {
      r.expect("vertex");
      const double x = r.number("vertex");
      const double y = r.number("vertex");
      const double z = r.number("vertex");
      mesh.vertices.push_back({x, y, z});
    }
    r.expect("endloop");
    r.expect("endfacet");
    mesh.triangles.push_back({i0, i0 + 1, i0 + 2});
  }
  if (mesh.triangles.empty()) throw InputError(path + ": ASCII STL holds no triangles");
  return mesh;
}

}  // namespace

TriangleMesh read_stl(const std::string& path, const MeshTransform& transform) {
  const std::string data = read_all(path);
  if (data.empty()) throw InputError(path + ": byte 0: empty STL file");
  TriangleMesh mesh;
  if (looks_binary(data))
    mesh = parse_binary(data, path);
  else if (starts_with_solid(data))
    mesh = parse_ascii(data, path);
  else
    mesh = parse_binary(data, path);  // reports the size mismatch with its byte offset
  apply_transform(mesh, transform);
  Vec3 lo, hi;
  mesh.bounds(lo, hi);
  // STL repeats each vertex bit for bit; a tolerance of 1e-9 of the size absorbs float rounding
  // of the transform without merging distinct vertices of any sensible mesh.
  const double diag = norm(hi - lo);
  mesh.weld(diag > 0.0 ? 1e-9 * diag : 0.0);
  if (mesh.triangles.empty()) throw InputError(path + ": every triangle of the STL is degenerate");
  return mesh;
}

void write_stl_binary(const TriangleMesh& mesh, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw InputError(path + ": cannot write STL file (" + std::strerror(errno) + ")");
  char header[80] = {};
  std::snprintf(header, sizeof header, "ft4dem binary STL, metres");
  out.write(header, sizeof header);
  write_u32_le(out, static_cast<std::uint32_t>(mesh.size()));
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    const int ti = static_cast<int>(t);
    const Vec3 n = mesh.normal(ti);
    write_f32_le(out, n.x);
    write_f32_le(out, n.y);
    write_f32_le(out, n.z);
    for (int k = 0; k < 3; ++k) {
      const Vec3& v = mesh.vertex(ti, k);
      write_f32_le(out, v.x);
      write_f32_le(out, v.y);
      write_f32_le(out, v.z);
    }
    out.write("\0\0", 2);
  }
  if (!out) throw InputError(path + ": error while writing STL file");
}

}  // namespace ft4dem::dem
