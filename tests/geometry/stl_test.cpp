#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>

#include <gtest/gtest.h>

#include "dem/geometry/stl.hpp"
#include "test_util.hpp"

using namespace ft4dem;
using namespace ft4dem::dem;
using ft4dem::test::box;
using ft4dem::test::input_error_of;
using ft4dem::test::tmp_path;
using ft4dem::test::write_text;

namespace {
const char* ASCII_TETRA = R"(solid tetra
  facet normal 0 0 -1
    outer loop
      vertex 0 0 0
      vertex 0 1 0
      vertex 1 0 0
    endloop
  endfacet
  facet normal 0 -1 0
    outer loop
      vertex 0 0 0
      vertex 1 0 0
      vertex 0 0 1
    endloop
  endfacet
  facet normal -1 0 0
    outer loop
      vertex 0 0 0
      vertex 0 0 1
      vertex 0 1 0
    endloop
  endfacet
  facet normal 1 1 1
    outer loop
      vertex 1 0 0
      vertex 0 1 0
      vertex 0 0 1
    endloop
  endfacet
endsolid tetra
)";

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
}  // namespace

TEST(Stl, AsciiIsReadAndWelded) {
  const auto path = write_text("tetra.stl", ASCII_TETRA);
  const TriangleMesh m = read_stl(path);
  EXPECT_EQ(m.size(), 4u);
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_TRUE(m.is_closed());
  EXPECT_NEAR(m.volume(), 1.0 / 6.0, 1e-12);
}

TEST(Stl, BinaryRoundTripKeepsTrianglesAndVolume) {
  const TriangleMesh b = box({-1.0, -2.0, -0.5}, {1.0, 2.0, 0.5});
  const auto path = tmp_path("box.stl");
  write_stl_binary(b, path);
  EXPECT_EQ(file_bytes(path).size(), 84u + 50u * 12u);
  const TriangleMesh m = read_stl(path);
  EXPECT_EQ(m.size(), 12u);
  EXPECT_EQ(m.vertices.size(), 8u);
  EXPECT_TRUE(m.is_closed());
  EXPECT_NEAR(m.volume(), 8.0, 1e-9);
}

TEST(Stl, BinaryWhoseHeaderStartsWithSolidIsReadAsBinary) {
  const auto path = tmp_path("solid_header.stl");
  write_stl_binary(box({0, 0, 0}, {1, 1, 1}), path);
  std::string bytes = file_bytes(path);
  std::memcpy(bytes.data(), "solid box exported by a CAD program", 35);
  std::ofstream(path, std::ios::binary) << bytes;
  const TriangleMesh m = read_stl(path);
  EXPECT_EQ(m.size(), 12u);
  EXPECT_NEAR(m.volume(), 1.0, 1e-9);
}

TEST(Stl, AsciiAndBinaryOfTheSameMeshAgree) {
  const auto ascii = write_text("tetra2.stl", ASCII_TETRA);
  const TriangleMesh a = read_stl(ascii);
  const auto bin = tmp_path("tetra2_bin.stl");
  write_stl_binary(a, bin);
  const TriangleMesh b = read_stl(bin);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t t = 0; t < a.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Vec3 d = a.vertex(static_cast<int>(t), k) - b.vertex(static_cast<int>(t), k);
      EXPECT_LT(norm(d), 1e-7);
    }
}

TEST(Stl, ScaleRotationTranslationAreApplied) {
  const auto path = write_text("tetra3.stl", ASCII_TETRA);
  MeshTransform tr;
  tr.scale = 1e-3;
  tr.rotation_axis = {0, 0, 1};
  tr.rotation_angle = std::numbers::pi / 2;
  tr.translation = {0.0, 0.0, 0.01};
  const TriangleMesh m = read_stl(path, tr);
  EXPECT_NEAR(m.volume(), 1e-9 / 6.0, 1e-18);
  // (1, 0, 0) mm rotated a quarter turn about z is (0, 1, 0) mm, lifted 10 mm.
  bool found = false;
  for (const Vec3& v : m.vertices)
    found = found || norm(v - Vec3{0.0, 1e-3, 0.01}) < 1e-12;
  EXPECT_TRUE(found);
}

TEST(Stl, TruncatedBinaryNamesFileAndByteOffset) {
  const auto path = tmp_path("trunc.stl");
  write_stl_binary(box({0, 0, 0}, {1, 1, 1}), path);
  std::string bytes = file_bytes(path);
  bytes.resize(84 + 50 * 5 + 17);
  std::ofstream(path, std::ios::binary) << bytes;
  const std::string msg = input_error_of([&] { read_stl(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("byte 334"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
}

TEST(Stl, TruncatedAsciiNamesFileAndLine) {
  std::string text = ASCII_TETRA;
  text.resize(text.find("vertex 0 0 1\n      vertex 0 1 0") + 9);  // ends inside a vertex
  const auto path = write_text("trunc_ascii.stl", text);
  const std::string msg = input_error_of([&] { read_stl(path); });
  EXPECT_NE(msg.find(path + ":19"), std::string::npos) << msg;
  EXPECT_NE(msg.find("truncated"), std::string::npos) << msg;
}

TEST(Stl, BadNumberNamesLine) {
  std::string text = ASCII_TETRA;
  text.replace(text.find("vertex 1 0 0"), 12, "vertex 1 x 0");
  const auto path = write_text("bad_number.stl", text);
  const std::string msg = input_error_of([&] { read_stl(path); });
  EXPECT_NE(msg.find(path + ":6"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'x'"), std::string::npos) << msg;
}

TEST(Stl, GarbageAndEmptyFilesAreInputErrors) {
  const auto garbage = write_text("garbage.stl", std::string(1000, '\x07') + "not an stl at all");
  const std::string m1 = input_error_of([&] { read_stl(garbage); });
  EXPECT_NE(m1.find(garbage), std::string::npos) << m1;
  EXPECT_NE(m1.find("byte"), std::string::npos) << m1;
  const auto empty = write_text("empty.stl", "");
  EXPECT_NE(input_error_of([&] { read_stl(empty); }).find("empty"), std::string::npos);
  const auto words = write_text("words.stl", "solid x\n facet normal 0 0 1\n outer lop\n");
  EXPECT_NE(input_error_of([&] { read_stl(words); }).find(words + ":3: expected 'loop'"), std::string::npos);
  EXPECT_NE(input_error_of([&] { read_stl(tmp_path("does_not_exist.stl")); }).find("cannot open"),
            std::string::npos);
}

TEST(Stl, ReferenceBladeReadsInMillimetres) {
  const std::string path = ft4dem::test::reference_file("ft4-blade-48mm.stl");
  if (path.empty()) GTEST_SKIP() << "../shared/reference absent";
  MeshTransform tr;
  tr.scale = 1e-3;
  const TriangleMesh m = read_stl(path, tr);
  Vec3 lo, hi;
  m.bounds(lo, hi);
  EXPECT_NEAR(lo.x, -0.024, 1e-6);
  EXPECT_NEAR(hi.x, 0.024, 1e-6);
  EXPECT_GT(m.size(), 9000u);
  EXPECT_LT(m.size(), 11000u);
  EXPECT_LT(m.vertices.size(), m.size());  // welded: about half as many vertices as triangles
  EXPECT_GT(m.volume(), 0.0);
  std::printf("reference blade: %zu triangles, %zu vertices, closed %d, volume %.1f mm3\n", m.size(),
              m.vertices.size(), m.is_closed() ? 1 : 0, m.volume() * 1e9);
}
