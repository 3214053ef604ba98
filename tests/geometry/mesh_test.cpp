#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "dem/geometry/mesh_contact.hpp"
#include "dem/geometry/mesh_grid.hpp"
#include "dem/geometry/primitives.hpp"
#include "test_util.hpp"

using namespace ft4dem;
using namespace ft4dem::dem;
using ft4dem::test::box;
using ft4dem::test::flat_grid;

namespace {
/// Random triangles of size up to `size` in the unit cube.
TriangleMesh random_soup(int n, double size, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0), s(-size, size);
  TriangleMesh m;
  for (int t = 0; t < n; ++t) {
    const Vec3 a{u(rng), u(rng), u(rng)};
    m.vertices.push_back(a);
    m.vertices.push_back(a + Vec3{s(rng), s(rng), s(rng)});
    m.vertices.push_back(a + Vec3{s(rng), s(rng), s(rng)});
    m.triangles.push_back({3 * t, 3 * t + 1, 3 * t + 2});
  }
  return m;
}

std::vector<int> brute_candidates(const TriangleMesh& m, const Vec3& c, double r) {
  std::vector<int> out;
  for (int t = 0; t < static_cast<int>(m.size()); ++t) {
    double d2 = 0.0;
    for (int d = 0; d < 3; ++d) {
      const double lo = std::min({m.vertex(t, 0)[d], m.vertex(t, 1)[d], m.vertex(t, 2)[d]});
      const double hi = std::max({m.vertex(t, 0)[d], m.vertex(t, 1)[d], m.vertex(t, 2)[d]});
      if (c[d] < lo) d2 += (lo - c[d]) * (lo - c[d]);
      if (c[d] > hi) d2 += (c[d] - hi) * (c[d] - hi);
    }
    if (d2 <= r * r) out.push_back(t);
  }
  return out;
}

std::vector<MeshContact> contacts_of(const TriangleMesh& m, const Vec3& c, double r) {
  std::vector<int> all(m.size());
  for (std::size_t t = 0; t < m.size(); ++t) all[t] = static_cast<int>(t);
  std::vector<MeshContact> out;
  mesh_contacts(m, all, c, r, out);
  return out;
}
}  // namespace

TEST(TriangleMesh, BoxIsClosedWithPositiveVolume) {
  const TriangleMesh b = box({0, 0, 0}, {1, 2, 3});
  EXPECT_TRUE(b.is_closed());
  EXPECT_NEAR(b.volume(), 6.0, 1e-12);
  TriangleMesh open = b;
  open.triangles.pop_back();
  EXPECT_FALSE(open.is_closed());
  EXPECT_NEAR(b.normal(0).z, -1.0, 1e-12);
}

TEST(TriangleMesh, WeldMergesCopiesAndDropsCollapsedTriangles) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1e-12, 0, 0}, {0, 1, 0}, {1, 1, 0}, {1, 0, 0}, {1, 1e-13, 0}};
  m.triangles = {{0, 1, 2}, {3, 5, 4}, {1, 6, 7}};  // the third collapses onto one edge
  m.weld(1e-9);
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.size(), 2u);
}

TEST(MeshGrid, CandidatesEqualBruteForceOnRandomQueries) {
  std::mt19937_64 rng(42);
  const TriangleMesh m = random_soup(2000, 0.05, rng);
  std::uniform_real_distribution<double> u(-0.2, 1.2), ur(0.0, 0.1);
  for (double cell : {0.02, 0.05, 0.3}) {
    const MeshGrid grid(m, cell);
    for (int q = 0; q < 2000; ++q) {
      const Vec3 c{u(rng), u(rng), u(rng)};
      const double r = ur(rng);
      std::vector<int> got{-7};  // appends: what was there stays
      grid.candidates(c, r, got);
      ASSERT_EQ(got.front(), -7);
      got.erase(got.begin());
      EXPECT_EQ(got, brute_candidates(m, c, r)) << "query " << q << " cell " << cell;
    }
  }
}

TEST(MeshGrid, EmptyMeshAndFarQueriesGiveNothing) {
  const MeshGrid empty(TriangleMesh{}, 0.1);
  std::vector<int> out;
  empty.candidates({0, 0, 0}, 1.0, out);
  EXPECT_TRUE(out.empty());
  const MeshGrid grid(box({0, 0, 0}, {1, 1, 1}), 0.1);
  grid.candidates({5, 5, 5}, 0.5, out);
  EXPECT_TRUE(out.empty());
  grid.candidates({0.5, 0.5, 0.5}, 10.0, out);
  EXPECT_EQ(out.size(), 12u);
}

TEST(MeshContact, ClosestPointMatchesBruteForceSampling) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 400;
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
    const Vec3 p{2 * u(rng), 2 * u(rng), 2 * u(rng)};
    const Vec3 q = closest_point_on_triangle(p, a, b, c);
    // q lies on the triangle: its barycentric coordinates are in [0, 1].
    const Vec3 nrm = cross(b - a, c - a);
    EXPECT_NEAR(dot(q - a, nrm), 0.0, 1e-12);
    double best = 1e300;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n - i; ++j) {
        const Vec3 s = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
        best = std::min(best, norm(p - s));
      }
    const double d = norm(p - q);
    EXPECT_LE(d, best + 1e-12);
    EXPECT_GT(d, best - 0.01);  // the sampling's own resolution
  }
}

TEST(MeshContact, SphereOnFlatMeshGetsOneContactLikeThePlane) {
  const double h = 0.01, r = 0.004;
  const TriangleMesh m = flat_grid(8, h);
  const double height = 0.0031;  // overlap 0.9 mm
  const auto plane = plane_contact({0, 0, 0}, {0, 0, 1}, {0, 0, height}, r);
  ASSERT_TRUE(plane);
  struct Where { const char* name; double x, y; };
  const Where spots[] = {{"face", 0.033, 0.031},    {"edge (axis-aligned)", 0.035, 0.03},
                         {"edge (diagonal)", 0.035, 0.035}, {"vertex shared by 6", 0.03, 0.04},
                         {"near a vertex", 0.03 + 1e-7, 0.04 - 1e-7}};
  for (const Where& w : spots) {
    const Vec3 c{w.x, w.y, height};
    const auto cs = contacts_of(m, c, r);
    ASSERT_EQ(cs.size(), 1u) << w.name;
    EXPECT_NEAR(cs[0].overlap, plane->overlap, 1e-15) << w.name;
    EXPECT_NEAR(norm(cs[0].normal - plane->normal), 0.0, 1e-12) << w.name;
    EXPECT_NEAR(norm(cs[0].point - Vec3{w.x, w.y, 0.0}), 0.0, 1e-15) << w.name;
  }
  // The grid gives the same answer as the full candidate list.
  const MeshGrid grid(m, 2 * r);
  std::vector<int> cand;
  grid.candidates({0.03, 0.04, height}, r, cand);
  std::vector<MeshContact> out;
  EXPECT_EQ(mesh_contacts(m, cand, {0.03, 0.04, height}, r, out), 1);
}

TEST(MeshContact, RollingAcrossAFlatMeshAlwaysFeelsThePlane) {
  const double r = 0.002;
  const TriangleMesh m = flat_grid(10, 0.003);
  for (int s = 0; s <= 1000; ++s) {
    const Vec3 c{0.004 + 0.022 * s / 1000.0, 0.005 + 0.013 * s / 1000.0, 0.0018};
    const auto cs = contacts_of(m, c, r);
    ASSERT_EQ(cs.size(), 1u) << "step " << s;
    EXPECT_NEAR(cs[0].overlap, 0.0002, 1e-15);
  }
}

TEST(MeshContact, ConcaveCornerGivesTwoContacts) {
  // Floor z = 0 (x in [0, 1]) and a wall x = 0 (z in [0, 1]), both triangulated, normals inward.
  TriangleMesh m;
  m.vertices = {{0, -1, 0}, {1, -1, 0}, {1, 1, 0}, {0, 1, 0}, {0, -1, 1}, {0, 1, 1}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {0, 5, 4}};
  const double r = 0.1;
  const auto cs = contacts_of(m, {0.09, 0.0, 0.08}, r);
  ASSERT_EQ(cs.size(), 2u);
  EXPECT_NEAR(cs[0].overlap, 0.02, 1e-14);  // the floor, deeper
  EXPECT_NEAR(cs[0].normal.z, 1.0, 1e-14);
  EXPECT_NEAR(cs[1].overlap, 0.01, 1e-14);  // the wall
  EXPECT_NEAR(cs[1].normal.x, 1.0, 1e-14);
}

TEST(MeshContact, ConvexEdgeAndCornerGiveOneContact) {
  const TriangleMesh b = box({0, 0, 0}, {1, 1, 1});
  const double r = 0.1;
  const Vec3 edge_c{1.05, 0.5, 1.05};
  auto cs = contacts_of(b, edge_c, r);
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_NEAR(cs[0].overlap, r - std::sqrt(2.0) * 0.05, 1e-14);
  EXPECT_NEAR(cs[0].normal.x, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(cs[0].normal.z, std::sqrt(0.5), 1e-12);
  cs = contacts_of(b, {1.04, 1.04, 1.04}, r);
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_NEAR(cs[0].overlap, r - std::sqrt(3.0) * 0.04, 1e-14);
  cs = contacts_of(b, {0.5, 0.5, 1.05}, r);  // on a face made of two triangles, at their diagonal
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_NEAR(cs[0].overlap, 0.05, 1e-14);
}

TEST(MeshGrid, MayTouchRejectsOnlyTrianglesTheExactTestMisses) {
  // Random triangles, slivers (third vertex within 1e-12..1e-3 of the first edge) and collapsed
  // ones; spheres placed at the triangle's plane distance r (1 + e) for e from -1e-3 to 1e-3
  // (through the rejection's margin of 1e-6) and beside its edges. The cheap test may keep a
  // triangle the exact one misses, never the other way round, and mesh_contacts gives the same
  // contacts, bit for bit, with the grid's rejection as without it.
  std::mt19937_64 rng(11);
  TriangleMesh m = random_soup(1500, 0.05, rng);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 300; ++k) {
    const Vec3 a{u(rng), u(rng), u(rng)}, b = a + Vec3{0.05 * u(rng), 0.05 * u(rng), 0.0};
    const Vec3 off = Vec3{0, 0, 1} * (k % 3 == 0 ? 0.0 : std::pow(10.0, -12.0 + 9.0 * u(rng)));
    const int v = static_cast<int>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), {a, b, a + (b - a) * (2.0 * u(rng) - 0.5) + off});
    m.triangles.push_back({v, v + 1, v + 2});
  }
  const MeshGrid grid(m, 0.05);
  long rejected = 0, touching = 0, checked = 0;
  for (int q = 0; q < 40000; ++q) {
    const int t = static_cast<int>(rng() % m.size());
    const Vec3 &a = m.vertex(t, 0), &b = m.vertex(t, 1), &c = m.vertex(t, 2);
    double w1 = u(rng), w2 = u(rng);
    if (w1 + w2 > 1.0) w1 = 1.0 - w1, w2 = 1.0 - w2;
    const double spread = q % 2 ? 1.0 : 1.6;  // beyond the edges for half of them
    const Vec3 on = a + (b - a) * (spread * w1) + (c - a) * (spread * w2);
    const double r = 0.001 + 0.05 * u(rng);
    const double e = (2.0 * u(rng) - 1.0) * std::pow(10.0, -3.0 - 5.0 * u(rng));
    Vec3 n = m.normal(t);
    if (!(norm2(n) > 0.0)) n = {0, 0, 1};
    const Vec3 center = on + n * (r * (1.0 + e) * (q % 4 < 2 ? 1.0 : -1.0));
    const Vec3 cp = closest_point_on_triangle(center, a, b, c);
    const bool touches = !(norm2(center - cp) >= r * r);
    touching += touches;
    if (!grid.may_touch(t, MeshGrid::probe(center, r))) {
      ++rejected;
      EXPECT_FALSE(touches) << "query " << q << " triangle " << t << " e " << e;
    }
    // The same contacts with the rejection as without, over the triangles near the sphere.
    std::vector<int> cand;
    grid.candidates(center, r, cand);
    std::vector<MeshContact> plain, fast;
    mesh_contacts(m, cand.data(), cand.size(), center, r, plain);
    mesh_contacts(m, cand.data(), cand.size(), center, r, fast, &grid);
    ASSERT_EQ(plain.size(), fast.size()) << "query " << q;
    for (std::size_t i = 0; i < plain.size(); ++i) {
      EXPECT_EQ(plain[i].triangle, fast[i].triangle);
      EXPECT_EQ(plain[i].point, fast[i].point);
      EXPECT_EQ(plain[i].normal, fast[i].normal);
      EXPECT_EQ(plain[i].overlap, fast[i].overlap);
    }
    checked += static_cast<long>(cand.size());
  }
  // The test reaches both sides of the margin.
  EXPECT_GT(rejected, 8000);
  EXPECT_GT(touching, 8000);
  EXPECT_GT(checked, 50000);
}

TEST(Primitive, PlaneContactByHand) {
  const Vec3 n = normalized({0, 3, 4});
  const auto c = plane_contact({0, 0, 1}, n, Vec3{2, 0, 1} + n * 0.7, 1.0);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->overlap, 0.3, 1e-14);
  EXPECT_NEAR(norm(c->point - Vec3{2, 0, 1}), 0.0, 1e-14);
  EXPECT_NEAR(norm(c->normal - n), 0.0, 1e-15);
  EXPECT_FALSE(plane_contact({0, 0, 0}, {0, 0, 1}, {0, 0, 1.0}, 1.0));
}

TEST(Primitive, DiscFaceAndRimByHand) {
  const Vec3 p{0, 0, 0}, n{0, 0, 1};
  auto c = disc_contact(p, n, 0.025, {0.01, 0.01, 0.0015}, 0.002);  // face
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->overlap, 0.0005, 1e-15);
  EXPECT_NEAR(c->normal.z, 1.0, 1e-15);
  // Rim: centre 1 mm outside the edge radially and 1 mm above: distance sqrt(2) mm.
  c = disc_contact(p, n, 0.025, {0.026, 0.0, 0.001}, 0.002);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->overlap, 0.002 - std::sqrt(2.0) * 1e-3, 1e-15);
  EXPECT_NEAR(c->point.x, 0.025, 1e-15);
  EXPECT_NEAR(c->normal.x, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(c->normal.z, std::sqrt(0.5), 1e-12);
  EXPECT_FALSE(disc_contact(p, n, 0.025, {0.0275, 0.0, 0.0015}, 0.002));  // beyond the rim
  EXPECT_FALSE(disc_contact(p, n, 0.025, {0.0, 0.0, 0.0025}, 0.002));     // above
}

TEST(Primitive, CylinderInnerWallWithAxialLimitsByHand) {
  const Vec3 p{0, 0, 0}, a{0, 0, 1};
  const double R = 0.025, r = 0.002;
  auto c = cylinder_inner_contact(p, a, R, 0.0, 0.09, {0.0, 0.0235, 0.05}, r);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->overlap, 0.0005, 1e-15);
  EXPECT_NEAR(c->normal.y, -1.0, 1e-15);
  EXPECT_NEAR(c->point.y, R, 1e-15);
  EXPECT_NEAR(c->point.z, 0.05, 1e-15);
  EXPECT_FALSE(cylinder_inner_contact(p, a, R, 0.0, 0.09, {0.0, 0.02, 0.05}, r));
  // Above the top rim (z_hi = 0.09): the rim circle is the contact, 45 degrees.
  c = cylinder_inner_contact(p, a, R, 0.0, 0.09, {0.0, R - 1e-3, 0.091}, r);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->overlap, r - std::sqrt(2.0) * 1e-3, 1e-15);
  EXPECT_NEAR(c->normal.y, -std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(c->normal.z, std::sqrt(0.5), 1e-12);
  // An endless wall through a tilted axis.
  const Vec3 ax = normalized({1, 0, 1});
  c = cylinder_inner_contact({1, 1, 1}, ax, 1.0, -INFINITY, INFINITY, Vec3{1, 1.8, 1} + ax * 50.0, 0.3);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->overlap, 0.1, 1e-12);
  EXPECT_NEAR(c->normal.y, -1.0, 1e-12);
}
