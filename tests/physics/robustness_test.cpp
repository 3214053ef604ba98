// Determinism across thread counts, instability diagnosis, and scene input errors.
#include <omp.h>

#include <gtest/gtest.h>

#include <cstring>
#include <sstream>

#include "core/rng.hpp"
#include "dem/geometry/mesh_grid.hpp"
#include "dem/scene.hpp"
#include "physics_util.hpp"

namespace ft4dem::physics_test {
namespace {

struct Snapshot {
  std::vector<Vec3> x, v, w;
  Vec3 load_f, load_t;
  std::vector<Vec3> f, t;  // the particles' last forces and torques (jammed() only)
};

Snapshot settle(int threads, int near_list = 0) {
  SimulationOptions opt;
  opt.threads = threads;
  opt.near_list = near_list;
  // 5000 spheres (> the 4096 below which loops run serially) in a 46 mm box, the paddle 30 mm.
  PaddleBox b = paddle_box(opt, 0.1 * dem::rayleigh_time(1e-3, soft()), 0.046, 5000, 0.015,
                           100.0, 11);
  EXPECT_EQ(b.placed, 5000);
  b.sim.run(150);
  return {b.sim.particles().x, b.sim.particles().v, b.sim.particles().w,
          b.sim.wall_load(b.paddle).force, b.sim.wall_load(b.paddle).torque, {}, {}};
}

bool bitwise_equal(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
}

// The same scene (5000 spheres settling in a box with friction, CDT rolling friction, SJKR
// cohesion and a rotating paddle mesh) gives bitwise-identical positions, velocities, spins
// and paddle loads with 1 and 2 OpenMP threads.
// Three threads too: the step's loops split the particles into one contiguous run of chunks per
// thread by estimated cost, and an uneven split must not change a bit either. And with near
// lists (each thread makes its own) and without, whatever the automatic rule would choose.
TEST(PhysicsDeterminism, OneTwoAndThreeThreadsBitwiseIdentical) {
  const int saved = omp_get_max_threads();
  const Snapshot one = settle(1, -1);
  for (auto [threads, near_list] : {std::pair{1, 1}, {2, 0}, {2, 1}, {3, -1}, {3, 1}}) {
    SCOPED_TRACE(std::to_string(threads) + " threads, near_list " + std::to_string(near_list));
    const Snapshot many = settle(threads, near_list);
    EXPECT_TRUE(bitwise_equal(one.x, many.x));
    EXPECT_TRUE(bitwise_equal(one.v, many.v));
    EXPECT_TRUE(bitwise_equal(one.w, many.w));
    EXPECT_TRUE(one.load_f == many.load_f);
    EXPECT_TRUE(one.load_t == many.load_t);
  }
  omp_set_num_threads(saved);
  EXPECT_GT(norm(one.load_t), 0.0) << "the paddle must touch spheres";
}

// A jammed lattice (spacing 1.96 mm, radii 1.01-1.04 mm, jittered by 20 um): every sphere
// presses on its neighbours from the first step, so each particle's force and torque are sums
// of some six pair results, about half as the pair's i and half as its j, in an order that
// changes their bits. One thread adds each pair's results to its particles in place, in pair
// order; two and three threads each add them in place to their own run's particles, those of
// pairs across two runs last, in that order (PairLoop::sum_f): the same bits. (The settling box
// above has few contacts in its 150 steps: it passed with the old gather's order reversed; this
// one failed.)
Snapshot jammed(int threads, Vec3 gravity, int then_threads = 0, int near_list = -1) {
  SimulationOptions opt;
  opt.threads = threads;
  opt.near_list = near_list;
  Simulation sim = make_sim(2e-7, gravity, opt, 0.05);
  const int m = sim.add_material(soft());
  sim.set_interaction(m, m, interaction(0.5, 0.5, 0.1, "cdt", 1e4));
  sim.add_wall(plane_wall("floor", m, {0, 0, 0}, {0, 0, 1}));
  Rng rng(7);
  for (int k = 0; k < 8; ++k)
    for (int j = 0; j < 9; ++j)
      for (int i = 0; i < 9; ++i)
        sim.add_particle(m, rng.uniform(1.01e-3, 1.04e-3),
                         Vec3{i * 1.96e-3, j * 1.96e-3, 1.05e-3 + k * 1.96e-3} +
                             Vec3{rng.uniform(-2e-5, 2e-5), rng.uniform(-2e-5, 2e-5),
                                  rng.uniform(0.0, 2e-5)},
                         Vec3{rng.normal(), rng.normal(), rng.normal()} * 0.05);
  // Two spheres falling apart from the rest, 0.1 mm from each other: their pair is listed (the
  // skin) but apart, and nothing else pushes them along x.
  sim.add_particle(m, 1e-3, {0.03, 0.01, 0.02}, {});
  sim.add_particle(m, 1e-3, {0.03, 0.0121, 0.02}, {});
  if (then_threads > 0) {  // 20 steps on `threads`, then 20 on `then_threads`
    sim.run(20);
    sim.set_threads(then_threads);
    sim.run(20);
  } else {
    sim.run(40);
  }
  const auto& p = sim.particles();
  return {p.x, p.v, p.w, sim.wall_load(0).force, sim.wall_load(0).torque, p.f, p.t};
}

TEST(PhysicsDeterminism, AJammedBedIsBitwiseTheSameOnOneTwoAndThreeThreads) {
  const int saved = omp_get_max_threads();
  // Gravity with a -0.0 component: taken as +0.0, so a pair apart (which one thread skips and
  // the gather adds as +0.0) changes no sum: the two lone spheres' forces along x are +0.0 on
  // any thread count (without it -0.0 on one thread).
  for (const Vec3 g : {Vec3{0, 0, -9.81}, Vec3{-0.0, -0.0, -9.81}}) {
    const Snapshot one = jammed(1, g);
    for (auto [threads, near_list] : {std::pair{2, -1}, {3, -1}, {1, 1}, {2, 1}, {3, 1}}) {
      SCOPED_TRACE(std::to_string(threads) + " threads, near_list " + std::to_string(near_list));
      const Snapshot many = jammed(threads, g, 0, near_list);
      EXPECT_TRUE(bitwise_equal(one.x, many.x));
      EXPECT_TRUE(bitwise_equal(one.v, many.v));
      EXPECT_TRUE(bitwise_equal(one.w, many.w));
      EXPECT_TRUE(bitwise_equal(one.f, many.f));
      EXPECT_TRUE(bitwise_equal(one.t, many.t));
      EXPECT_TRUE(one.load_f == many.load_f);
    }
  }
  omp_set_num_threads(saved);
}

// One thread holds no per-pair force arrays (it adds each pair's results in place); a thread
// count raised between steps, before the next rebuild, must size them: the same bits as a run on
// one thread throughout, and back again.
TEST(PhysicsDeterminism, AThreadCountChangedBetweenStepsKeepsTheBits) {
  const int saved = omp_get_max_threads();
  const Vec3 g{0, 0, -9.81};
  const Snapshot one = jammed(1, g);
  for (auto [first, then] : {std::pair{1, 2}, std::pair{2, 1}, std::pair{1, 3}})
  for (int near_list : {-1, 1}) {
    SCOPED_TRACE(std::to_string(first) + " then " + std::to_string(then) + ", near_list " +
                 std::to_string(near_list));
    const Snapshot changed = jammed(first, g, then, near_list);
    EXPECT_TRUE(bitwise_equal(one.x, changed.x));
    EXPECT_TRUE(bitwise_equal(one.v, changed.v));
    EXPECT_TRUE(bitwise_equal(one.f, changed.f));
  }
  omp_set_num_threads(saved);
}

// --threads 0: one thread per PARTICLES_PER_THREAD particles, at least one, at most the cores
// the load average leaves free.
TEST(PhysicsDeterminism, AutomaticThreadCountFollowsParticlesAndFreeCores) {
  const std::size_t per = Simulation::PARTICLES_PER_THREAD;
  EXPECT_EQ(dem::automatic_threads(10, 2, 0.0), 1);
  EXPECT_EQ(dem::automatic_threads(2 * per - 1, 2, 0.0), 1);
  EXPECT_EQ(dem::automatic_threads(2 * per, 2, 0.0), 2);
  EXPECT_EQ(dem::automatic_threads(100 * per, 2, 0.1), 2);  // at most the cores
  EXPECT_EQ(dem::automatic_threads(100 * per, 8, 0.0), 8);
  EXPECT_EQ(dem::automatic_threads(100 * per, 2, 1.2), 1);  // one core busy
  EXPECT_EQ(dem::automatic_threads(100 * per, 2, 5.0), 1);  // overloaded: still one
  EXPECT_EQ(dem::automatic_threads(100 * per, 8, 2.6), 5);
  EXPECT_EQ(dem::automatic_threads(100 * per, 2, std::nan("")), 2);  // no load average
}

// Far too large a time step for the stiffness: two glass spheres at 10 m/s with dt = 20 x the
// Rayleigh time overlap deeply within a step; the run stops with a SimulationError naming the
// particles, the time, and the likely cause.
TEST(PhysicsInstability, TooLargeTimeStepIsDiagnosed) {
  const Material mat = glass();
  Simulation sim = make_sim(1.0, {}, {}, 0.05);
  const int ms = sim.add_material(mat);
  sim.set_interaction(ms, ms, interaction(0.9));
  sim.add_particle(ms, 1e-3, {-1.05e-3, 0, 0}, {10, 0, 0});
  sim.add_particle(ms, 1e-3, {1.05e-3, 0, 0}, {-10, 0, 0});
  sim.set_time_step(20 * sim.rayleigh_time_step(1.0));
  const std::string msg = error_of<SimulationError>([&] { sim.run(100); });
  ASSERT_FALSE(msg.empty());
  EXPECT_NE(msg.find("particle"), std::string::npos) << msg;
  EXPECT_NE(msg.find("t = "), std::string::npos) << msg;
  EXPECT_NE(msg.find("time step is too large"), std::string::npos) << msg;
}

// A particle leaving the domain stops the run, naming it, where and when.
TEST(PhysicsInstability, ParticleLeavingDomainIsDiagnosed) {
  const Material mat = glass();
  Simulation sim = make_sim(1e-5, {}, {}, 0.05);
  const int ms = sim.add_material(mat);
  sim.set_interaction(ms, ms, interaction(0.9));
  sim.add_particle(ms, 1e-3, {0, 0, 0}, {0, 0, 0});
  sim.add_particle(ms, 1e-3, {0.01, 0, 0}, {100, 0, 0});
  const std::string msg = error_of<SimulationError>([&] { sim.run(1000); });
  ASSERT_FALSE(msg.empty());
  EXPECT_NE(msg.find("particle 1 left the simulation domain"), std::string::npos) << msg;
  EXPECT_NE(msg.find("t = "), std::string::npos) << msg;
  EXPECT_NE(msg.find("time step"), std::string::npos) << msg;
}

const char* SCENE = R"([simulation]
duration = 1.0e-4
time_step = 1.0e-7
output_interval = 1.0e-5
gravity = [0.0, 0.0, -9.81]
[materials.glass]
youngs_modulus = 4.8e10
poisson_ratio = 0.2
density = 2800.0
[[interactions]]
materials = ["glass", "glass"]
restitution = 0.9
friction = 0.3
[[particles]]
material = "glass"
radius = 0.001
position = [0.0, 0.0, 0.002]
[[walls]]
name = "floor"
type = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "glass"
)";

std::string scene_error(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = SCENE;
  const auto at = text.find(from);
  if (at == std::string::npos) return "test bug: '" + from + "' not in the scene";
  text.replace(at, from.size(), to);
  const std::string path = write_file(name, text);
  return error_of<InputError>([&] {
    dem::SceneRun run;
    dem::load_scene(path, run, 1);
  });
}

/// Line (1-based) of the first line of the scene text that starts with `key` after replacement.
int line_of(const std::string& text, const std::string& needle) {
  int line = 1;
  for (std::size_t k = 0; k < text.find(needle); ++k) line += text[k] == '\n';
  return line;
}

// Scene input errors name the file, the line and the key.
TEST(PhysicsSceneInput, ErrorsNameFileLineAndKey) {
  struct Case {
    std::string name, from, to, key;
  };
  const std::vector<Case> cases = {
      {"unknown_key.toml", "friction = 0.3", "frictoin = 0.3", "frictoin"},
      {"missing_key.toml", "restitution = 0.9\n", "", "restitution"},
      {"restitution_zero.toml", "restitution = 0.9", "restitution = 0.0", "restitution"},
      {"restitution_high.toml", "restitution = 0.9", "restitution = 1.5", "restitution"},
      {"negative_friction.toml", "friction = 0.3", "friction = -0.1", "friction"},
      {"inside_wall.toml", "position = [0.0, 0.0, 0.002]", "position = [0.0, 0.0, 0.0005]", "position"},
  };
  ASSERT_TRUE(scene_error("valid.toml", "friction", "friction").empty()) << "the base scene is valid";
  for (const Case& c : cases) {
    const std::string msg = scene_error(c.name, c.from, c.to);
    SCOPED_TRACE(c.name + ": " + msg);
    ASSERT_FALSE(msg.empty());
    EXPECT_NE(msg.find(c.key), std::string::npos);
    EXPECT_NE(msg.find(c.name), std::string::npos) << "names the file";
    if (!c.to.empty()) {
      std::string text = SCENE;
      text.replace(text.find(c.from), c.from.size(), c.to);
      const std::string loc = c.name + ":" + std::to_string(line_of(text, c.to));
      EXPECT_NE(msg.find(loc), std::string::npos) << "names the line " << loc;
    } else {
      // A missing key is reported at its table: the [[interactions]] header line (9).
      EXPECT_NE(msg.find(c.name + ":"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace ft4dem::physics_test
