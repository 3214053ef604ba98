// The neighbour skin changes how often the list is rebuilt and how many pairs it holds, never a
// result: the same scene (1,200 spheres settling in a box with friction, CDT rolling friction,
// SJKR cohesion and a rotating paddle mesh) with a small and a large fixed skin and with the
// adaptive one (skin = 0) gives bitwise-identical positions, velocities, spins and paddle loads;
// a state saved mid-run resumes to the same bits with the adaptive skin it was saved with, and
// in a simulation of another, fixed skin. So does the near list's skin (near_skin): the pairs it
// leaves out are those that cannot touch, their history reset as the pair loop resets it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <sstream>

#include "physics_util.hpp"

namespace ft4dem::physics_test {
namespace {

constexpr double R_MIN = 0.8e-3;  // m, the smallest radius

struct Box {
  Simulation sim;
  int paddle = -1;
};

/// 1,200 spheres in a 30 mm box, a 20 mm paddle at 200 rad/s (physics_util.hpp).
Box make_box(double skin, double near_skin = SimulationOptions{}.near_skin, int near_list = 0,
             int threads = 1, int paddle_divisions = 1) {
  SimulationOptions opt;
  opt.threads = threads;
  opt.skin = skin;
  opt.near_skin = near_skin;
  opt.near_list = near_list;
  PaddleBoxSpheres spheres;
  spheres.paddle_divisions = paddle_divisions;
  PaddleBox b = paddle_box(opt, 0.1 * dem::rayleigh_time(R_MIN, soft()), 0.03, 1200, 0.01,
                           200.0, 5, spheres);
  return {std::move(b.sim), b.paddle};
}

constexpr int STEPS = 2000;

std::string state_of(const Simulation& sim) {
  std::stringstream out;
  sim.save_state(out);
  return out.str();
}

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
    EXPECT_TRUE(same_state(fixed.sim, adaptive.sim, adaptive.paddle));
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
    EXPECT_TRUE(same_state(resumed.sim, whole.sim, whole.paddle));
    if (fraction == 0.0) {
      EXPECT_EQ(resumed.sim.skin(), whole.sim.skin());  // the same adaptation, step for step
    }
  }
  // The state ends with the skin and the step of the last build: a skin of 1 m (the whole box in
  // a few cells) or a build after the saved step is a bad file, refused with what is allowed.
  auto refused = [&](std::size_t from_end, double skin, long step) {
    std::string bad = bytes;
    if (from_end == 16) std::memcpy(bad.data() + bad.size() - 16, &skin, sizeof skin);
    else std::memcpy(bad.data() + bad.size() - 8, &step, sizeof step);
    Box b = make_box(0.0);
    std::stringstream in(bad);
    return error_of<InputError>([&] { b.sim.load_state(in); });
  };
  std::string m = refused(16, 1.0, 0);
  EXPECT_NE(m.find("the neighbour skin 1 m is not between 0 and"), std::string::npos) << m;
  m = refused(8, 0.0, STEPS);
  EXPECT_NE(m.find("the step of the last neighbour build (" + std::to_string(STEPS) +
                   ") is not between 0 and the step " + std::to_string(STEPS / 2)),
            std::string::npos)
      << m;
}

// The pair loop takes only the near list's pairs: with its skin a tenth of the skin (the
// default), a fiftieth (made most often) and the whole skin, the same positions, velocities,
// spins and paddle loads as with every pair of the list taken each step (near_list = -1, as
// this bed of ~4,000 pairs is taken by default), and the same saved state -- which holds every
// listed pair's history, so a pair left out with a history it should have lost shows.
TEST(PhysicsSkin, TheNearListGivesTheBitsOfEveryListedPair) {
  Box whole = make_box(0.0, 0.1, -1);
  whole.sim.run(STEPS);
  Box automatic = make_box(0.0);
  automatic.sim.run(STEPS);
  EXPECT_TRUE(state_of(automatic.sim) == state_of(whole.sim));
  for (double near : {0.1, 0.02, 1.0}) {
    SCOPED_TRACE(near);
    Box b = make_box(0.0, near, 1);
    b.sim.run(STEPS);
    EXPECT_TRUE(same_state(b.sim, whole.sim, whole.paddle));
    EXPECT_TRUE(state_of(b.sim) == state_of(whole.sim));
  }
  for (double bad : {0.0, -0.1, 1.5}) {
    Box b = make_box(0.0, bad);
    const std::string m = error_of<InputError>([&] { b.sim.prepare(); });
    EXPECT_NE(m.find("near_skin must be in (0, 1]"), std::string::npos) << m;
  }
  Box b = make_box(0.0, 0.1, 2);
  const std::string m = error_of<InputError>([&] { b.sim.prepare(); });
  EXPECT_NE(m.find("near_list must be -1 (never), 0 (automatic) or 1 (always), not 2"),
            std::string::npos)
      << m;
}

// The paddle, its faces of 16 x 16 quads (3,072 triangles, more than MESH_NEAR_MIN_CANDIDATES
// a particle near it), turns at 200 rad/s (its tips at 2 m/s) through ~4,000 pairs: by default
// (near_list = 0) near lists of the walls only -- each particle's mesh candidates within the
// near skin, until its move and the paddle's could reach another -- and the same bits as every
// candidate tested each step (near_list = -1), on 1, 2 and 3 threads (each thread makes its
// particles' lists), with the near skin a tenth of the skin and a fiftieth (made most often),
// and with near lists of the pairs too (near_list = 1).
TEST(PhysicsSkin, TheMeshNearListGivesTheBitsOfEveryCandidate) {
  constexpr int DIVISIONS = 16;
  Box whole = make_box(0.0, 0.1, -1, 1, DIVISIONS);
  whole.sim.run(STEPS);
  EXPECT_GT(norm(whole.sim.wall_load(whole.paddle).torque), 0.0) << "the paddle must touch";
  const std::string expected = state_of(whole.sim);
  EXPECT_FALSE(whole.sim.mesh_near_lists());
  Box coarse = make_box(0.0);  // 12 triangles: fewer candidates than the rule asks
  coarse.sim.run(10);
  EXPECT_FALSE(coarse.sim.mesh_near_lists());
  for (int threads : {1, 2, 3}) {
    for (double near : {0.1, 0.02}) {
      for (int near_list : {0, 1}) {
        SCOPED_TRACE(testing::Message() << threads << " threads, near skin " << near
                                        << ", near_list " << near_list);
        Box b = make_box(0.0, near, near_list, threads, DIVISIONS);
        b.sim.run(STEPS);
        EXPECT_TRUE(b.sim.mesh_near_lists());
        EXPECT_TRUE(same_state(b.sim, whole.sim, whole.paddle));
        EXPECT_TRUE(state_of(b.sim) == expected);
      }
    }
  }
}

// Particles moved between steps (particles_mut(), invalidate()): a touching pair pulled apart by
// a third of the skin stays listed but leaves the near list, its history from the contact.
// The first step after resets it (the whole list does, as the pair no longer touches): the
// same saved state as with every listed pair taken.
TEST(PhysicsSkin, APairPulledApartBetweenStepsLosesItsHistory) {
  const double skin = 0.5 * R_MIN;
  auto pulled = [&](int near_list) {
    Box b = make_box(skin, 0.1, near_list);
    b.sim.run(STEPS / 2);
    int moved = 0;
    for (const dem::ContactRecord& c : b.sim.contacts()) {
      if (c.j < 0 || c.f_tangential == 0.0) continue;
      auto& p = b.sim.particles_mut();
      const Vec3 n = (p.x[c.j] - p.x[c.i]) / norm(p.x[c.j] - p.x[c.i]);
      p.x[c.j] += n * (c.overlap + skin / 3.0);
      b.sim.invalidate();
      moved = c.j;
      break;
    }
    EXPECT_GT(moved, 0) << "no touching pair with a tangential force";
    b.sim.run(3);
    return b;
  };
  Box whole = pulled(-1);
  Box near = pulled(1);
  EXPECT_TRUE(same_state(near.sim, whole.sim, whole.paddle));
  EXPECT_TRUE(state_of(near.sim) == state_of(whole.sim));
}

}  // namespace ft4dem::physics_test
