#include <cmath>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>

#include "dem/geometry/stl.hpp"
#include "ft4/blade.hpp"
#include "test_util.hpp"

using namespace ft4dem;
using namespace ft4dem::dem;
using namespace ft4dem::ft4;

namespace {
constexpr double MM = 1e-3;
constexpr double DEG = std::numbers::pi / 180.0;

/// The region compared between blades: the arms beyond the hub, and everything, within
/// 8 mm of the mid-plane.
struct Swept { double arms, all; };
Swept swept_of(const TriangleMesh& m, double cell) {
  return {swept_volume(m, 5.5 * MM, 24.5 * MM, -8 * MM, 8 * MM, cell),
          swept_volume(m, 0.0, 24.5 * MM, -8 * MM, 8 * MM, cell)};
}
}  // namespace

TEST(Blade, DefaultIsClosedWithPositiveVolumeAndAFewHundredTriangles) {
  const TriangleMesh m = make_blade();
  EXPECT_TRUE(m.is_closed());
  EXPECT_GT(m.volume(), 0.0);
  EXPECT_GE(m.size(), 300u);
  EXPECT_LE(m.size(), 1200u);
  for (std::size_t t = 0; t < m.size(); ++t) EXPECT_GT(norm(cross(m.vertex(int(t), 1) - m.vertex(int(t), 0), m.vertex(int(t), 2) - m.vertex(int(t), 0))), 0.0);
  std::printf("default blade: %zu triangles, %zu vertices\n", m.size(), m.vertices.size());
}

TEST(Blade, FineHasAboutTenThousandTrianglesAndIsClosed) {
  const TriangleMesh m = make_blade(BladeParams::fine());
  EXPECT_TRUE(m.is_closed());
  EXPECT_GT(m.size(), 8000u);
  EXPECT_LT(m.size(), 12000u);
  std::printf("fine blade: %zu triangles\n", m.size());
}

TEST(Blade, SpanIs48mmAndTipAxialExtentAbout9p5mm) {
  const TriangleMesh m = make_blade();
  EXPECT_NEAR(blade_axis_angle(m), 0.0, 1e-9);
  EXPECT_NEAR(blade_span(m), 48.0 * MM, 1e-9);
  // Reference: 9.1-9.6 mm at the tip. Ours: chord_tip sin(67.5) + thickness cos(67.5) = 9.51 mm.
  EXPECT_NEAR(tip_axial_extent(m), 9.5 * MM, 0.3 * MM);
  Vec3 lo, hi;
  m.bounds(lo, hi);
  EXPECT_NEAR(hi.z, 0.100, 1e-12);  // shaft top
}

TEST(Blade, SectionsFollowTheTwistChordAndThicknessLaws) {
  const BladeParams p;
  const TriangleMesh m = make_blade(BladeParams::fine());
  for (double r_mm : {8.0, 11.0, 15.0, 19.0, 23.0}) {
    for (double sign : {1.0, -1.0}) {
      const BladeSection s = measure_section(m, sign * r_mm * MM);
      ASSERT_GT(s.segments, 0);
      // Both arms twist the same way: the edge ahead for anticlockwise rotation is higher.
      EXPECT_NEAR(s.pitch, p.pitch_at(r_mm * MM), 0.3 * DEG) << r_mm << " mm, arm " << sign;
      EXPECT_NEAR(s.chord, p.chord_at(r_mm * MM), 0.05 * MM) << r_mm;
      EXPECT_NEAR(s.thickness, p.thickness, 0.05 * MM) << r_mm;
      EXPECT_NEAR(s.center_z, 0.0, 1e-9) << r_mm;
    }
  }
  EXPECT_NEAR(p.pitch_at(5 * MM), 0.0, 1e-12);
  EXPECT_NEAR(p.pitch_at(15 * MM), 35.8 * DEG, 1e-12);
  EXPECT_NEAR(p.pitch_at(24 * MM), 67.5 * DEG, 1e-12);
  EXPECT_GT(p.pitch_at(13 * MM), p.pitch_at(12 * MM));  // monotone between the table's points
}

TEST(Blade, MirroredBladeMeasuresNegativePitch) {
  TriangleMesh m = make_blade();
  MeshTransform mirror;
  mirror.scale = -1.0;  // point reflection = a mirror image composed with a half turn
  apply_transform(m, mirror);
  EXPECT_LT(measure_section(m, 15 * MM).pitch, 0.0);
}

TEST(Blade, BadParametersAreInputErrors) {
  BladeParams p;
  p.thickness = -1.0;
  EXPECT_NE(ft4dem::test::input_error_of([&] { make_blade(p); }).find("thickness"), std::string::npos);
  p = BladeParams{};
  p.pitch_table_deg = {{0.01, 10.0}, {0.005, 20.0}};
  EXPECT_NE(ft4dem::test::input_error_of([&] { make_blade(p); }).find("pitch_table_deg"), std::string::npos);
}

TEST(Blade, SweptVolumeOfSimpleSolidsByHand) {
  // An off-axis box x in [1, 2], y in [-0.5, 0.5], z in [0, 1] sweeps the annulus
  // 1 <= r <= sqrt(4.25): pi (4.25 - 1).
  const TriangleMesh b = ft4dem::test::box({1, -0.5, 0}, {2, 0.5, 1});
  EXPECT_NEAR(swept_volume(b, 0.0, 3.0, -1.0, 2.0, 0.005), std::numbers::pi * 3.25, 0.01 * std::numbers::pi * 3.25);
  // A box around the axis is filled inside (winding test): pi * (r_max^2) * h with r_max = sqrt(2).
  const TriangleMesh c = ft4dem::test::box({-1, -1, 0}, {1, 1, 1});
  EXPECT_NEAR(swept_volume(c, 0.0, 2.0, -1.0, 2.0, 0.005), 2.0 * std::numbers::pi, 0.01 * 2.0 * std::numbers::pi);
}

TEST(Blade, ComparedWithTheReferenceStl) {
  const std::string path = ft4dem::test::reference_file("ft4-blade-48mm.stl");
  if (path.empty()) GTEST_SKIP() << "../shared/reference absent";
  MeshTransform tr;
  tr.scale = 1e-3;
  TriangleMesh ref = read_stl(path, tr);
  // Put the reference's mid-plane at z = 0 as ours: the height of its section near the hub.
  const double mid = measure_section(ref, 6.5 * MM).center_z;
  MeshTransform lift;
  lift.translation = {0.0, 0.0, -mid};
  apply_transform(ref, lift);
  const TriangleMesh ours = make_blade();
  const TriangleMesh fine = make_blade(BladeParams::fine());

  std::printf("reference mid-plane found at z = %.3f mm in its own frame\n", mid / MM);
  std::printf("%-28s %10s %10s %10s\n", "", "reference", "ours", "ours fine");
  std::printf("%-28s %10zu %10zu %10zu\n", "triangles", ref.size(), ours.size(), fine.size());
  std::printf("%-28s %10.3f %10.3f %10.3f\n", "span (mm)", blade_span(ref) / MM, blade_span(ours) / MM,
              blade_span(fine) / MM);
  std::printf("%-28s %10.3f %10.3f %10.3f\n", "tip axial extent (mm)", tip_axial_extent(ref) / MM,
              tip_axial_extent(ours) / MM, tip_axial_extent(fine) / MM);
  for (double r_mm : {6.5, 8.0, 11.0, 15.0, 19.0, 23.0, 23.9}) {
    const BladeSection a = measure_section(ref, r_mm * MM), b = measure_section(ours, r_mm * MM),
                       c = measure_section(fine, r_mm * MM);
    std::printf("r = %4.1f mm  pitch (deg)     %10.2f %10.2f %10.2f\n", r_mm, a.pitch / DEG, b.pitch / DEG, c.pitch / DEG);
    std::printf("r = %4.1f mm  chord (mm)      %10.3f %10.3f %10.3f\n", r_mm, a.chord / MM, b.chord / MM, c.chord / MM);
    std::printf("r = %4.1f mm  thickness (mm)  %10.3f %10.3f %10.3f\n", r_mm, a.thickness / MM, b.thickness / MM, c.thickness / MM);
    std::printf("r = %4.1f mm  axial ext. (mm) %10.3f %10.3f %10.3f\n", r_mm, a.axial_extent / MM, b.axial_extent / MM, c.axial_extent / MM);
    if (r_mm >= 11.0 && r_mm <= 23.0) {
      EXPECT_NEAR(b.pitch, a.pitch, 3.0 * DEG) << r_mm;
      EXPECT_NEAR(c.chord, a.chord, 0.6 * MM) << r_mm;
      EXPECT_NEAR(c.thickness, a.thickness, 0.15 * MM) << r_mm;
    }
  }
  const double h1 = 0.1 * MM, h2 = 0.05 * MM;
  const Swept r1 = swept_of(ref, h1), r2 = swept_of(ref, h2);
  const Swept o1 = swept_of(ours, h1), o2 = swept_of(ours, h2);
  const Swept f1 = swept_of(fine, h1), f2 = swept_of(fine, h2);
  auto ex = [](double a, double b) { return 2.0 * b - a; };  // the bias is linear in the cell
  const double mm3 = 1e-9;
  std::printf("swept, arms r 5.5-24.5 mm, |z| <= 8 mm (mm3): cell 0.1 mm %8.1f %8.1f %8.1f\n", r1.arms / mm3, o1.arms / mm3, f1.arms / mm3);
  std::printf("                                     cell 0.05 mm %8.1f %8.1f %8.1f\n", r2.arms / mm3, o2.arms / mm3, f2.arms / mm3);
  std::printf("                                      extrapolated %8.1f %8.1f %8.1f\n", ex(r1.arms, r2.arms) / mm3,
              ex(o1.arms, o2.arms) / mm3, ex(f1.arms, f2.arms) / mm3);
  std::printf("swept, all r 0-24.5 mm, |z| <= 8 mm (mm3):    cell 0.1 mm %8.1f %8.1f %8.1f\n", r1.all / mm3, o1.all / mm3, f1.all / mm3);
  std::printf("                                     cell 0.05 mm %8.1f %8.1f %8.1f\n", r2.all / mm3, o2.all / mm3, f2.all / mm3);
  std::printf("                                      extrapolated %8.1f %8.1f %8.1f\n", ex(r1.all, r2.all) / mm3,
              ex(o1.all, o2.all) / mm3, ex(f1.all, f2.all) / mm3);
  EXPECT_NEAR(blade_span(ours), blade_span(ref), 0.2 * MM);
  EXPECT_NEAR(tip_axial_extent(ours), tip_axial_extent(ref), 0.5 * MM);
  EXPECT_NEAR(ex(o1.arms, o2.arms), ex(r1.arms, r2.arms), 0.05 * ex(r1.arms, r2.arms));
  EXPECT_NEAR(ex(f1.arms, f2.arms), ex(r1.arms, r2.arms), 0.05 * ex(r1.arms, r2.arms));
  EXPECT_NEAR(ex(o1.all, o2.all), ex(r1.all, r2.all), 0.05 * ex(r1.all, r2.all));
}
