// The neighbour skin changes how often the list is rebuilt and how many pairs it holds, never a
// result: the same scene (1,200 spheres settling in a box with friction, CDT rolling friction,
// SJKR cohesion and a rotating paddle mesh) with a small and a large fixed skin and with the
// adaptive one (skin = 0) gives bitwise-identical positions, velocities, spins and paddle loads;
// a state saved mid-run resumes to the same bits with the adaptive skin it was saved with, and
// in a simulation of another, fixed skin.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <sstream>

#include "core/rng.hpp"
#include "dem/geometry/mesh_grid.hpp"
#include "physics_util.hpp"

namespace ft4dem::physics_test {
namespace {

constexpr double R_MIN = 0.8e-3;  // m, the smallest radius

struct Box {
  Simulation sim;
  int paddle = -1;
};

Box make_box(double skin) {
  const Material mat = soft();
  SimulationOptions opt;
  opt.threads = 1;
  opt.skin = skin;
  Box b{make_sim(0.1 * dem::rayleigh_time(R_MIN, mat), {0, 0, -9.81}, opt, 0.05)};
  Simulation& sim = b.sim;
  const int ms = sim.add_material(mat);
  sim.set_interaction(ms, ms, interaction(0.6, 0.4, 0.1, "cdt", 2e4));
  const double side = 0.03;
  sim.add_wall(plane_wall("floor", ms, {0, 0, 0}, {0, 0, 1}));
  for (int a = 0; a < 2; ++a) {
    Vec3 n{};
    n[a] = 1;
    sim.add_wall(plane_wall("lo" + std::to_string(a), ms, {0, 0, 0}, n));
    sim.add_wall(plane_wall("hi" + std::to_string(a), ms, {side, side, side}, -n));
  }
  Wall paddle;
  paddle.name = "paddle";
  paddle.type = WallType::mesh;
  paddle.material = ms;
  for (int k = 0; k < 8; ++k)
    paddle.mesh.vertices.push_back(
        {(k & 1) ? 0.01 : -0.01, (k & 2) ? 0.0022 : -0.0022, (k & 4) ? 0.008 : 0.003});
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                       {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    paddle.mesh.triangles.push_back({f[0], f[1], f[2]});
    paddle.mesh.triangles.push_back({f[0], f[2], f[3]});
  }
  paddle.grid = dem::MeshGrid(paddle.mesh, 2e-3);
  paddle.motion.origin0 = {side / 2, side / 2, 0};
  paddle.motion.segments.push_back({0.0, 1.0, {}, 200.0});
  b.paddle = sim.add_wall(std::move(paddle));
  Rng rng(5);
  int placed = 0;
  for (int k = 0; k < 12 && placed < 1200; ++k)
    for (int j = 0; j < 12 && placed < 1200; ++j)
      for (int i = 0; i < 12 && placed < 1200; ++i) {
        const Vec3 x{(i + 0.5) * 2.3e-3, (j + 0.5) * 2.3e-3, 1.2e-3 + k * 2.3e-3};
        if (x.z < 0.0093 && x.z > 0.0017 && std::fabs(x.x - side / 2) < 0.0112 &&
            std::fabs(x.y - side / 2) < 0.0033)
          continue;
        sim.add_particle(ms, rng.uniform(R_MIN, 1.0e-3),
                         x + Vec3{rng.uniform(-1e-4, 1e-4), rng.uniform(-1e-4, 1e-4), 0},
                         Vec3{rng.normal(), rng.normal(), rng.normal()} * 0.2);
        ++placed;
      }
  return b;
}

bool same(const Simulation& a, const Simulation& b, int paddle) {
  const auto& p = a.particles();
  const auto& q = b.particles();
  auto eq = [](const std::vector<Vec3>& u, const std::vector<Vec3>& v) {
    return u.size() == v.size() && std::memcmp(u.data(), v.data(), u.size() * sizeof(Vec3)) == 0;
  };
  return eq(p.x, q.x) && eq(p.v, q.v) && eq(p.w, q.w) &&
         a.wall_load(paddle).force == b.wall_load(paddle).force &&
         a.wall_load(paddle).torque == b.wall_load(paddle).torque;
}

constexpr int STEPS = 2000;

}  // namespace

TEST(PhysicsSkin, FixedAndAdaptiveSkinsGiveTheSameBits) {
  Box adaptive = make_box(0.0);
  adaptive.sim.run(STEPS);
  const double skin = adaptive.sim.skin();
  double r_min = 1.0;
  for (double r : adaptive.sim.particles().radius) r_min = std::min(r_min, r);
  EXPECT_NE(skin, Simulation::SKIN_START * r_min) << "the adaptive skin never changed";
  EXPECT_GE(skin, Simulation::SKIN_MIN * r_min);
  EXPECT_LE(skin, Simulation::SKIN_MAX * r_min);
  EXPECT_GT(norm(adaptive.sim.wall_load(adaptive.paddle).torque), 0.0) << "the paddle must touch spheres";
  for (double fraction : {0.05, 0.5}) {
    SCOPED_TRACE(fraction);
    Box fixed = make_box(fraction * R_MIN);
    fixed.sim.run(STEPS);
    EXPECT_EQ(fixed.sim.skin(), fraction * R_MIN);
    EXPECT_NE(fixed.sim.neighbor_builds(), adaptive.sim.neighbor_builds());
    EXPECT_TRUE(same(fixed.sim, adaptive.sim, adaptive.paddle));
  }
}

TEST(PhysicsSkin, AStateResumesWithItsSkinOrAnother) {
  Box whole = make_box(0.0);
  whole.sim.run(STEPS);
  Box first = make_box(0.0);
  first.sim.run(STEPS / 2);
  std::stringstream state;
  first.sim.save_state(state);
  const std::string bytes = state.str();
  for (double fraction : {0.0, 0.05}) {
    SCOPED_TRACE(fraction);
    Box resumed = make_box(fraction * R_MIN);
    std::stringstream in(bytes);
    resumed.sim.load_state(in);
    EXPECT_EQ(resumed.sim.skin(), fraction > 0 ? fraction * R_MIN : first.sim.skin());
    resumed.sim.run(STEPS - STEPS / 2);
    EXPECT_TRUE(same(resumed.sim, whole.sim, whole.paddle));
    if (fraction == 0.0) {
      EXPECT_EQ(resumed.sim.skin(), whole.sim.skin());  // the same adaptation, step for step
    }
  }
}

}  // namespace ft4dem::physics_test
