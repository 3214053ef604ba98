#include <chrono>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "dem/geometry/mesh_contact.hpp"
#include "dem/geometry/mesh_grid.hpp"
#include "ft4/blade.hpp"

using namespace ft4dem;
using namespace ft4dem::dem;

namespace {
struct Cost { double build, step; int contacts; std::size_t listed; };
/// Seconds per particle for spheres of 2 mm radius scattered around the blade (4 mm cells):
/// `build` for a Verlet list of the triangles within radius + 0.2 mm skin, `step` for the
/// contacts from that list, as the engine would do each step for each particle near the blade.
Cost cost_of(const TriangleMesh& m) {
  const MeshGrid grid(m, 0.004);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> uxy(-0.025, 0.025), uz(-0.01, 0.02);
  std::vector<Vec3> q(20000);
  for (Vec3& p : q) p = {uxy(rng), uxy(rng), uz(rng)};
  std::vector<std::vector<int>> lists(q.size());
  Cost c{0, 0, 0, 0};
  auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < q.size(); ++i) grid.candidates_within(m, q[i], 0.0022, lists[i]);
  c.build = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / q.size();
  for (const auto& l : lists) c.listed += l.size();
  std::vector<MeshContact> out;
  t0 = std::chrono::steady_clock::now();
  for (int rep = 0; rep < 20; ++rep)
    for (std::size_t i = 0; i < q.size(); ++i) {
      out.clear();
      c.contacts += mesh_contacts(m, lists[i], q[i], 0.002, out);
    }
  c.step = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / (20.0 * q.size());
  c.contacts /= 20;
  return c;
}
}  // namespace

TEST(MeshGrid, FineBladeQueriesCostAboutAsMuchAsCoarse) {
  const TriangleMesh coarse = ft4::make_blade(), fine = ft4::make_blade(ft4::BladeParams::fine());
  const Cost a = cost_of(coarse), b = cost_of(fine);
  std::printf("%zu triangles: list build %.0f ns, per-step contacts %.1f ns, %zu listed, %d contacts\n",
              coarse.size(), a.build * 1e9, a.step * 1e9, a.listed, a.contacts);
  std::printf("%zu triangles: list build %.0f ns, per-step contacts %.1f ns, %zu listed, %d contacts\n",
              fine.size(), b.build * 1e9, b.step * 1e9, b.listed, b.contacts);
  EXPECT_GT(a.contacts, 0);
  EXPECT_NEAR(b.contacts, a.contacts, 0.05 * a.contacts);  // the same shape, about the same contacts
  EXPECT_LT(b.step, 20.0 * a.step);  // loose: timings on a shared machine; the figures are printed
}
