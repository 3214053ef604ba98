// A bed of one kind of sphere (one material, radius, mass and inertia) takes the pair loop's
// uniform path, which computes the pairs' effective radius, mass and inertias once: it must give
// the same bits as the general path. The same scene of spheres of one radius (1,200 settling in a
// box with friction, CDT rolling friction, SJKR cohesion and a rotating paddle mesh) is run as
// it is (uniform) and with sphere 0 of a twin material (the same properties and interactions
// under another index, so the general path), on one and two threads.
#include <gtest/gtest.h>

#include <utility>

#include "physics_util.hpp"

namespace ft4dem::physics_test {
namespace {

constexpr double RADIUS = 0.9e-3;  // m

PaddleBox make_box(bool twin, int threads) {
  SimulationOptions opt;
  opt.threads = threads;
  PaddleBoxSpheres spheres;
  spheres.r_lo = spheres.r_hi = RADIUS;
  spheres.twin_material_for_first = twin;
  return paddle_box(opt, 0.1 * dem::rayleigh_time(RADIUS, soft()), 0.03, 1200, 0.01, 200.0, 5,
                    spheres);
}

}  // namespace

TEST(PhysicsUniformBed, OneKindOfSphereGivesTheSameBitsAsTheGeneralPath) {
  // Two threads for fewer steps: on a loaded 2-core machine a two-thread run waits for cores.
  for (auto [threads, steps] : {std::pair{1, 2000}, std::pair{2, 300}}) {
    SCOPED_TRACE(threads);
    PaddleBox general = make_box(true, 1);
    general.sim.run(steps);
    EXPECT_FALSE(general.sim.uniform_bed());
    EXPECT_GT(general.sim.contacts().size(), 20u) << "the spheres must touch one another";
    EXPECT_GT(norm(general.sim.wall_load(general.paddle).torque), 0.0)
        << "the paddle must touch spheres";
    PaddleBox uniform = make_box(false, threads);
    uniform.sim.run(steps);
    EXPECT_TRUE(uniform.sim.uniform_bed());
    EXPECT_TRUE(same_state(general.sim, uniform.sim, general.paddle));
  }
}

TEST(PhysicsUniformBed, SpheresOfTwoRadiiTakeTheGeneralPath) {
  SimulationOptions opt;
  opt.threads = 1;
  PaddleBox b = paddle_box(opt, 0.1 * dem::rayleigh_time(0.8e-3, soft()), 0.03, 50, 0.01, 0.0, 5);
  b.sim.run(1);
  EXPECT_FALSE(b.sim.uniform_bed());
}

}  // namespace ft4dem::physics_test
