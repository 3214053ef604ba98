// Energy conservation with e = 1 and no friction: a box of 100 random spheres under gravity.
#include <gtest/gtest.h>

#include "core/rng.hpp"
#include "physics_util.hpp"

namespace ft4dem::physics_test {
namespace {

double total_energy(const Simulation& sim, double g, double y_pp, double y_pw) {
  const auto& P = sim.particles();
  double e = sim.kinetic_energy();
  for (std::size_t i = 0; i < P.size(); ++i) e += P.mass[i] * g * P.x[i].z;
  for (const auto& c : sim.contacts()) {
    const double r_eff = c.j >= 0 ? P.radius[c.i] * P.radius[c.j] / (P.radius[c.i] + P.radius[c.j])
                                  : P.radius[c.i];
    const double y = c.j >= 0 ? y_pp : y_pw;
    e += 8.0 / 15.0 * y * std::sqrt(r_eff) * std::pow(c.overlap, 2.5);
  }
  return e;
}

// 100 spheres (R 1.5-2.5 mm, Y = 1e8 Pa) at random positions and velocities (0.5 m/s) in a
// 4 cm box of six planes, gravity, e = 1, mu = 0, dt = 0.1 T_R, 4000 steps (~7000
// contact-steps). Kinetic + gravitational + Hertz elastic energy: measured largest relative
// deviation 4.4e-5; tolerance 2e-4 (about four times that).
TEST(PhysicsEnergy, ElasticFrictionlessBoxConservesEnergy) {
  const Material mat = soft();
  const double g = 9.81, box = 0.04;
  Simulation sim = make_sim(0.1 * dem::rayleigh_time(1.5e-3, mat), {0, 0, -g}, {}, 0.05);
  const int ms = sim.add_material(mat);
  sim.set_interaction(ms, ms, interaction(1.0));
  const Vec3 lo{0, 0, 0}, hi{box, box, box};
  for (int a = 0; a < 3; ++a) {
    Vec3 n{};
    n[a] = 1;
    sim.add_wall(plane_wall("lo" + std::to_string(a), ms, lo, n));
    sim.add_wall(plane_wall("hi" + std::to_string(a), ms, hi, -n));
  }
  Rng rng(7);
  std::vector<Vec3> xs;
  std::vector<double> rs;
  while (xs.size() < 100) {
    const double r = rng.uniform(1.5e-3, 2.5e-3);
    const Vec3 x{rng.uniform(r, box - r), rng.uniform(r, box - r), rng.uniform(r, box - r)};
    bool ok = true;
    for (std::size_t k = 0; k < xs.size() && ok; ++k) ok = norm(x - xs[k]) > r + rs[k];
    if (!ok) continue;
    xs.push_back(x);
    rs.push_back(r);
    sim.add_particle(ms, r, x, Vec3{rng.normal(), rng.normal(), rng.normal()} * 0.5);
  }
  const double y = y_eff(mat, mat);
  sim.prepare();
  const double e0 = total_energy(sim, g, y, y);
  double drift = 0.0;
  long contacts = 0;
  for (int s = 0; s < 4000; ++s) {
    sim.step();
    drift = std::max(drift, std::fabs(total_energy(sim, g, y, y) - e0) / e0);
    contacts += static_cast<long>(sim.contacts().size());
  }
  EXPECT_LT(drift, 2e-4);
  EXPECT_GT(contacts, 500) << "the test must have collisions";
  std::printf("[measured] energy drift %.3g over 4000 steps (%ld contact-steps)\n", drift, contacts);
}

}  // namespace
}  // namespace ft4dem::physics_test
