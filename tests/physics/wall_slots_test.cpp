// The wall-contact slots: only a particle that may touch a wall until the next rebuild, or holds
// a wall contact, has a block of them (Simulation::wall_block_). A particle far from every wall
// costs no slot memory; a kept particle's contacts move with it when others are removed; a
// state with contacts resumes bit for bit (of the slots in use only, state-file layout 9).
#include <gtest/gtest.h>

#include <omp.h>

#include <cstring>
#include <sstream>

#include "physics_util.hpp"

namespace ft4dem::physics_test {
namespace {

constexpr double R = 1.0e-3;       // m, the spheres' radius
constexpr double SPACING = 1.98e-3;  // m: neighbours and walls overlap by 20 um at the start
constexpr int SIDE = 6;              // spheres along x and y
constexpr int LAYERS = 4;

/// 144 spheres of 1 mm in a 6 x 6 x 4 lattice pressed into a floor and four side walls (the
/// outer ones overlap their walls by 20 um), stirred by small velocities and spins, after 300
/// steps: 132 wall contacts at the start, with tangential and rolling history.
Simulation pressed_box(int threads, bool run = true) {
  SimulationOptions opt;
  opt.threads = threads;
  Simulation sim = make_sim(0.1 * dem::rayleigh_time(R, soft()), {0, 0, -9.81}, opt, 0.02);
  const int m = sim.add_material(soft());
  sim.set_interaction(m, m, interaction(0.5, 0.4, 0.1, "cdt", 1e4));
  const double side = 2 * (R - 0.5 * (2 * R - SPACING)) + (SIDE - 1) * SPACING;
  add_open_box(sim, m, side);
  const double first = 0.5 * SPACING;
  int k = 0;
  for (int c = 0; c < LAYERS; ++c)
    for (int b = 0; b < SIDE; ++b)
      for (int a = 0; a < SIDE; ++a, ++k)
        sim.add_particle(m, R, {first + SPACING * a, first + SPACING * b, first + SPACING * c},
                         {0.01 * std::sin(k), 0.01 * std::cos(k), 0.0},
                         {10.0 * std::cos(3 * k), 0.0, 10.0 * std::sin(2 * k)});
  if (run) sim.run(300);
  return sim;
}

std::vector<dem::ContactRecord> wall_contacts(const Simulation& sim) {
  std::vector<dem::ContactRecord> out;
  for (const dem::ContactRecord& c : sim.contacts())
    if (c.wall >= 0) out.push_back(c);
  return out;
}

/// The same contacts, in the same order, with the same overlaps and forces.
void expect_same(const std::vector<dem::ContactRecord>& got,
                 const std::vector<dem::ContactRecord>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t k = 0; k < got.size(); ++k) {
    EXPECT_EQ(got[k].i, want[k].i) << k;
    EXPECT_EQ(got[k].wall, want[k].wall) << k;
    EXPECT_EQ(got[k].overlap, want[k].overlap) << k;
    EXPECT_EQ(got[k].f_normal, want[k].f_normal) << k;
    EXPECT_EQ(got[k].f_tangential, want[k].f_tangential) << k;
  }
}

}  // namespace

// The slots of the old layout were 8 x 104 bytes for every particle: 832 bytes a particle before
// any other array. 1,000 spheres 20 mm above the floor, beyond any skin, hold none: the engine's
// arrays stay below 600 bytes a particle (positions, velocities, forces, the step ahead, the
// lists' offsets and the cell grid of a 40 mm domain; no pairs, the spheres are apart).
TEST(PhysicsWallSlots, ASphereFarFromEveryWallHoldsNoSlots) {
  Simulation sim = make_sim(1e-6, {0, 0, -9.81}, {}, 0.02);
  const int m = sim.add_material(soft());
  sim.set_interaction(m, m, interaction(0.5, 0.3));
  sim.add_wall(plane_wall("floor", m, {0, 0, -0.02}, {0, 0, 1}));
  const int side = 10;
  for (int a = 0; a < side; ++a)
    for (int b = 0; b < side; ++b)
      for (int c = 0; c < side; ++c)
        sim.add_particle(m, 0.4e-3, {-0.009 + 0.002 * a, -0.009 + 0.002 * b, 0.002 * c});
  sim.run(1);
  const double per_particle = double(sim.memory_bytes()) / (side * side * side);
  EXPECT_LT(per_particle, 600.0);
  EXPECT_TRUE(wall_contacts(sim).empty());
}

// Every other sphere removed while most touch a wall: each kept sphere keeps its wall contacts,
// in order, with their overlap and forces; the run then goes on.
TEST(PhysicsWallSlots, AKeptSpheresWallContactsMoveWithIt) {
  Simulation sim = pressed_box(1);
  const std::vector<dem::ContactRecord> before = wall_contacts(sim);
  ASSERT_GT(before.size(), 100u);
  const std::size_t n = sim.particles().size();
  std::vector<bool> keep(n);
  std::vector<int> new_index(n, -1);
  for (std::size_t i = 0, k = 0; i < n; ++i) {
    keep[i] = i % 2 == 1;
    if (keep[i]) new_index[i] = static_cast<int>(k++);
  }
  sim.remove_particles(keep);
  std::vector<dem::ContactRecord> expected;
  for (const dem::ContactRecord& c : before)
    if (keep[c.i]) {
      dem::ContactRecord e = c;
      e.i = new_index[c.i];
      expected.push_back(e);
    }
  expect_same(wall_contacts(sim), expected);
  sim.run(200);
  EXPECT_FALSE(wall_contacts(sim).empty());
}

// A state saved with over a hundred wall contacts, loaded into a fresh copy of the scene on two
// threads, goes on with the bits of the run that was not interrupted (on one thread).
TEST(PhysicsWallSlots, AStateWithWallContactsResumesBitForBit) {
  const int saved = omp_get_max_threads();
  Simulation first = pressed_box(1);
  ASSERT_GT(wall_contacts(first).size(), 100u);
  std::stringstream state;
  first.save_state(state);
  first.run(300);
  Simulation resumed = pressed_box(2, false);
  std::stringstream in(state.str());
  resumed.load_state(in);
  resumed.run(300);
  omp_set_num_threads(saved);
  const dem::Particles& a = first.particles();
  const dem::Particles& b = resumed.particles();
  ASSERT_EQ(a.size(), b.size());
  const std::size_t bytes = a.size() * sizeof(Vec3);
  EXPECT_EQ(std::memcmp(a.x.data(), b.x.data(), bytes), 0);
  EXPECT_EQ(std::memcmp(a.v.data(), b.v.data(), bytes), 0);
  EXPECT_EQ(std::memcmp(a.w.data(), b.w.data(), bytes), 0);
  expect_same(wall_contacts(resumed), wall_contacts(first));
}

}  // namespace ft4dem::physics_test
