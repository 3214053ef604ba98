// A step computes the next step's first half kick and drift ahead, in its last pass over the
// particles (Simulation::Ahead); the next step takes them only if nothing changed since. A run
// whose time step or particle velocities change between two steps gives the bits of a run that
// resumes from a saved state (which never takes a step's work ahead) and makes the same change.
#include <gtest/gtest.h>

#include <sstream>

#include "physics_util.hpp"

namespace ft4dem::physics_test {
namespace {

constexpr double R_MIN = 0.8e-3;  // m, the smallest radius
constexpr int STEPS = 300;

/// 300 spheres in a 20 mm box and a paddle at 200 rad/s (physics_util.hpp).
PaddleBox make_box() {
  SimulationOptions opt;
  opt.threads = 1;
  return paddle_box(opt, 0.1 * dem::rayleigh_time(R_MIN, soft()), 0.02, 300, 0.007, 200.0, 11);
}

/// The box after STEPS steps, its state saved and loaded into a fresh copy of the scene.
PaddleBox resumed_after_steps() {
  PaddleBox first = make_box();
  first.sim.run(STEPS);
  std::stringstream state;
  first.sim.save_state(state);
  PaddleBox resumed = make_box();
  std::stringstream in(state.str());
  resumed.sim.load_state(in);
  return resumed;
}

}  // namespace

TEST(PhysicsStep, ANewTimeStepBetweenStepsIsTaken) {
  PaddleBox run = make_box();
  run.sim.run(STEPS);
  const double dt = run.sim.time_step();
  run.sim.set_time_step(0.5 * dt);
  run.sim.run(STEPS);
  PaddleBox resumed = resumed_after_steps();
  resumed.sim.set_time_step(0.5 * dt);
  resumed.sim.run(STEPS);
  EXPECT_FALSE(run.sim.contacts().empty()) << "the spheres must touch";
  EXPECT_TRUE(same_state(run.sim, resumed.sim, run.paddle));
  // A run without the change ends elsewhere: the comparison tells the two apart.
  PaddleBox unchanged = make_box();
  unchanged.sim.run(2 * STEPS);
  EXPECT_FALSE(same_state(unchanged.sim, run.sim, run.paddle));
}

TEST(PhysicsStep, AVelocitySetBetweenStepsIsTaken) {
  auto push = [](Simulation& sim) {
    for (std::size_t i = 0; i < sim.particles().size(); i += 7) sim.particles_mut().v[i].x += 0.05;
  };
  PaddleBox run = make_box();
  run.sim.run(STEPS);
  push(run.sim);
  run.sim.run(STEPS);
  PaddleBox resumed = resumed_after_steps();
  push(resumed.sim);
  resumed.sim.run(STEPS);
  EXPECT_TRUE(same_state(run.sim, resumed.sim, run.paddle));
  PaddleBox unchanged = make_box();
  unchanged.sim.run(2 * STEPS);
  EXPECT_FALSE(same_state(unchanged.sim, run.sim, run.paddle));
}

}  // namespace ft4dem::physics_test
