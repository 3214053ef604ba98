#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "dem/geometry/mesh_contact.hpp"
#include "dem/geometry/mesh_grid.hpp"
#include "ft4/blade.hpp"

using namespace ft4dem;
using namespace ft4dem::dem;

namespace {
/// Work per query for spheres of 2 mm radius scattered around the blade (4 mm cells): the
/// triangles the grid lists within radius + 0.2 mm skin (what each step then tests, per
/// particle near the blade) and the contacts found from those lists. Counts, not clocks: the
/// time per step of the coarse and fine blades in a real bed is measured by `make bench`
/// (BM_Blade, BENCHMARKS.md).
struct Work { std::size_t queries, listed; int contacts; };
Work work_of(const TriangleMesh& m) {
  const MeshGrid grid(m, 0.004);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> uxy(-0.025, 0.025), uz(-0.01, 0.02);
  std::vector<Vec3> q(20000);
  for (Vec3& p : q) p = {uxy(rng), uxy(rng), uz(rng)};
  Work w{q.size(), 0, 0};
  std::vector<int> list;
  std::vector<MeshContact> out;
  for (const Vec3& p : q) {
    list.clear();
    grid.candidates_within(m, p, 0.0022, list);
    w.listed += list.size();
    out.clear();
    w.contacts += mesh_contacts(m, list, p, 0.002, out);
  }
  return w;
}
}  // namespace

TEST(MeshGrid, FineBladeQueriesListFewTrianglesAndFindTheSameContacts) {
  const TriangleMesh coarse = ft4::make_blade(), fine = ft4::make_blade(ft4::BladeParams::fine());
  const Work a = work_of(coarse), b = work_of(fine);
  for (const auto& [m, w] : {std::pair{&coarse, a}, std::pair{&fine, b}})
    std::printf("%zu triangles: %.2f listed per query, %d contacts in %zu queries\n", m->size(),
                double(w.listed) / w.queries, w.contacts, w.queries);
  EXPECT_GT(a.contacts, 0);
  EXPECT_NEAR(b.contacts, a.contacts, 0.05 * a.contacts);  // the same shape, about the same contacts
  // The fine blade has 11x the triangles, but a query lists only those near it: measured 1.3
  // (coarse) and 7.9 (fine) per query, against 852 and 9,528 for testing every triangle.
  EXPECT_LT(double(a.listed) / a.queries, 3.0);
  EXPECT_LT(double(b.listed) / b.queries, 12.0);
}
