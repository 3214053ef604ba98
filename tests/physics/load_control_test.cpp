// Load-controlled walls (wall.hpp, LoadControl): a piston on a column of spheres of known Hertz
// stiffness reaches its force set points without overshoot, backs off to a lower one, holds
// its position at the analytic overlaps, resumes from a checkpoint bit for bit, and refuses bad
// parameters.
#include <gtest/gtest.h>

#include <sstream>

#include "physics_util.hpp"

namespace ft4dem::physics_test {
namespace {

constexpr double R = 0.002;      // m, sphere radius
constexpr int N = 3;             // spheres in the column
constexpr double GAP = 1e-4;     // m between the piston and the top sphere at the start

struct Column {
  Simulation sim;
  int piston = -1;
  Material m = soft(), wall = rigid();
};

/// N spheres stacked on a fixed base plane at z = 0, a load-controlled plane above them
/// pressing down (its normal -z), no gravity.
Column make_column(double target, double max_speed = 0.01, double band = 0.5) {
  Column c{make_sim(1.0)};
  const int s = c.sim.add_material(c.m), w = c.sim.add_material(c.wall);
  c.sim.set_interaction(s, s, interaction(0.5));
  c.sim.set_interaction(s, w, interaction(0.5));
  c.sim.add_wall(plane_wall("base", w, {0, 0, 0}, {0, 0, 1}));
  for (int k = 0; k < N; ++k) c.sim.add_particle(s, R, {0, 0, R + 2 * R * k});
  Wall p = plane_wall("piston", w, {0, 0, 2 * R * N + GAP}, {0, 0, -1});
  p.control.active = true;
  p.control.direction = {0, 0, -1};
  p.control.target_force = target;
  p.control.max_speed = max_speed;
  p.control.band = band;
  c.piston = c.sim.add_wall(p);
  c.sim.set_time_step(c.sim.rayleigh_time_step(0.1));
  c.sim.prepare();
  return c;
}

/// The piston's height where every contact of the column carries force f (Hertz, exact).
double analytic_height(const Column& c, double f) {
  const double d_ss = hertz_overlap(y_eff(c.m, c.m), 0.5 * R, f);
  const double d_sw = hertz_overlap(y_eff(c.m, c.wall), R, f);
  return 2 * R * N - 2 * d_sw - (N - 1) * d_ss;
}

struct Hold {
  double mean_force = 0.0;  ///< N over the last 0.05 s
  double max_force = 0.0;   ///< N over the whole hold
  double min_force = 1e300;
  double height = 0.0;      ///< m, the piston at the end
};

/// Runs `time` s at set point `target` (N); the piston's push F = load.z (the particles push it
/// up, against its motion).
Hold hold(Column& c, double target, double time) {
  c.sim.wall(c.piston).control.target_force = target;
  Hold h;
  const long steps = static_cast<long>(time / c.sim.time_step());
  const long window = static_cast<long>(0.05 / c.sim.time_step());
  for (long k = 0; k < steps; ++k) {
    c.sim.step();
    const double f = c.sim.wall_load(c.piston).force.z;
    h.max_force = std::max(h.max_force, f);
    h.min_force = std::min(h.min_force, f);
    if (k >= steps - window) h.mean_force += f / window;
  }
  h.height = c.sim.walls()[c.piston].origin.z + 2 * R * N + GAP;
  return h;
}

// Approach from a gap at 10 mm/s, then set points 1 N, 4 N and back to 0.5 N. Each hold ends
// within 0.2% of its set point and at the analytic Hertz height (within 0.2% of the column's
// total overlap); the force never passes a rising set point by more than 10%, and when the set
// point falls the piston backs off without pulling (the force stays >= 0 and comes down to it).
TEST(PhysicsLoadControl, PistonOnAHertzColumnReachesEachSetPoint) {
  Column c = make_column(1.0);
  const double total_overlap_1n = 2 * R * N - analytic_height(c, 1.0);
  double previous = 0.0;
  for (double target : {1.0, 4.0, 0.5}) {
    const Hold h = hold(c, target, 0.25);
    EXPECT_NEAR(h.mean_force, target, 2e-3 * target) << "set point " << target << " N";
    EXPECT_NEAR(h.height, analytic_height(c, target), 2e-3 * total_overlap_1n)
        << "set point " << target << " N";
    if (target > previous) {
      EXPECT_LT(h.max_force, 1.1 * target) << "overshoot at " << target;
    }
    EXPECT_GE(h.min_force, 0.0);
    previous = target;
  }
}

// The controller's state (offset, speed, spin and the rotation turned) is part of the
// simulation's state: a checkpoint taken mid-approach, the piston spinning, resumes to the same
// piston position, angle and forces, bit for bit; the angle is the spin's integral.
TEST(PhysicsLoadControl, CheckpointResumesBitForBit) {
  Column a = make_column(2.0);
  a.sim.wall(a.piston).control.spin = 3.0;  // rad/s
  hold(a, 2.0, 0.01);
  EXPECT_NEAR(a.sim.walls()[a.piston].angle, 3.0 * a.sim.time(), 1e-12);
  EXPECT_EQ(a.sim.walls()[a.piston].angular_velocity, 3.0);
  std::stringstream state;
  a.sim.save_state(state);
  hold(a, 2.0, 0.02);
  Column b = make_column(2.0);
  b.sim.load_state(state);
  hold(b, 2.0, 0.02);
  EXPECT_EQ(a.sim.walls()[a.piston].origin.z, b.sim.walls()[b.piston].origin.z);
  EXPECT_EQ(a.sim.walls()[a.piston].angle, b.sim.walls()[b.piston].angle);
  EXPECT_EQ(b.sim.walls()[b.piston].angular_velocity, 3.0);
  EXPECT_EQ(a.sim.wall_load(a.piston).force.z, b.sim.wall_load(b.piston).force.z);
  for (int k = 0; k < N; ++k) EXPECT_EQ(a.sim.particles().x[k].z, b.sim.particles().x[k].z);
}

TEST(PhysicsLoadControl, BadParametersAreInputErrors) {
  auto add = [](auto change) {
    return error_of<InputError>([&] {
      Simulation sim = make_sim(1e-6);
      const int w = sim.add_material(rigid());
      Wall p = plane_wall("piston", w, {0, 0, 0.01}, {0, 0, -1});
      p.control.active = true;
      p.control.target_force = 1.0;
      p.control.max_speed = 0.01;
      change(p);
      sim.add_wall(p);
    });
  };
  EXPECT_EQ(add([](Wall&) {}), "");
  EXPECT_NE(add([](Wall& p) { p.control.target_force = 0.0; }).find("target force must be > 0 N"),
            std::string::npos);
  EXPECT_NE(add([](Wall& p) { p.control.max_speed = -1.0; }).find("max speed must be > 0 m/s"),
            std::string::npos);
  EXPECT_NE(add([](Wall& p) { p.control.band = 1.5; }).find("band must be in (0, 1]"),
            std::string::npos);
  EXPECT_NE(add([](Wall& p) { p.control.direction = {0, 0, -2}; }).find("unit vector"),
            std::string::npos);
  EXPECT_NE(add([](Wall& p) {
              p.motion.segments.push_back({0.0, 1.0, {0, 0, -0.01}, 0.0});
            }).find("may only rotate it"),
            std::string::npos);
  EXPECT_NE(add([](Wall& p) { p.control.max_speed = 0.0; }).find("wall \"piston\""),
            std::string::npos);
}

}  // namespace
}  // namespace ft4dem::physics_test
