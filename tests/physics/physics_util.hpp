#pragma once
/// Helpers shared by the physics tests: materials of Chung & Ooi (2011), scene building through
/// the Simulation API, the Hertz analytic solution, and an impact runner that measures contact
/// time, peak overlap/force and the rebound state with sub-step interpolation of the contact
/// start and end.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "dem/geometry/mesh_grid.hpp"
#include "dem/simulation.hpp"
#include "../common/tmp_dir.hpp"

namespace ft4dem::physics_test {

using dem::Interaction;
using dem::Material;
using dem::Simulation;
using dem::SimulationOptions;
using dem::Wall;
using dem::WallType;

// Materials (Chung & Ooi 2011, Table 1 of each test; SI).
inline Material glass() { return {"glass", 4.8e10, 0.20, 2800.0}; }
inline Material limestone() { return {"limestone", 2.0e10, 0.25, 2500.0}; }
inline Material alumina() { return {"alumina", 3.8e11, 0.23, 4000.0}; }  // aluminium oxide
inline Material cast_iron() { return {"cast_iron", 1.0e11, 0.25, 7000.0}; }
inline Material al_alloy() { return {"al_alloy", 7.0e10, 0.33, 2700.0}; }
inline Material nylon() { return {"nylon", 2.5e9, 0.40, 1000.0}; }
inline Material magnesium() { return {"magnesium", 4.5e10, 0.35, 1800.0}; }  // typical Mg alloy
/// A wall that does not deform: 1/Y* and 1/G* get no contribution from it.
inline Material rigid() { return {"rigid", 1.0e30, 0.25, 1.0e30}; }
/// A soft material for the slow (gravity-driven) tests, so the time step is large.
inline Material soft() { return {"soft", 1.0e8, 0.20, 2500.0}; }

inline Interaction interaction(double e, double mu_s = 0.0, double mu_r = 0.0,
                               const std::string& model = "cdt",
                               double k = 0.0) {
  Interaction in;
  in.restitution = e;
  in.friction = mu_s;
  in.rolling_friction = mu_r;
  in.rolling_model = model;
  in.cohesion_energy_density = k;
  return in;
}

inline double sphere_mass(const Material& m, double r) {
  return m.density * 4.0 / 3.0 * M_PI * r * r * r;
}
inline double y_eff(const Material& a, const Material& b) {
  return 1.0 / ((1 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

/// Hertz elastic impact, analytic (Johnson, Contact Mechanics, 11.4): approach speed v.
struct HertzImpact {
  double overlap_max, force_max, contact_time;
};
inline HertzImpact hertz_impact(double y_eff, double r_eff, double m_eff, double v) {
  HertzImpact h;
  h.overlap_max = std::pow(15.0 * m_eff * v * v / (16.0 * y_eff * std::sqrt(r_eff)), 0.4);
  h.force_max = 4.0 / 3.0 * y_eff * std::sqrt(r_eff) * std::pow(h.overlap_max, 1.5);
  // t_c = 2 (delta_max / v) int_0^1 dx / sqrt(1 - x^(5/2)) = 2.9432 delta_max / v
  const double integral = std::tgamma(1.4) * std::sqrt(M_PI) / std::tgamma(0.9);
  h.contact_time = 2.0 * h.overlap_max / v * integral;
  return h;
}

/// What an impact run measured.
struct ImpactResult {
  double contact_time = 0.0;  ///< from interpolated gap zero crossings, s
  double overlap_max = 0.0;   ///< m
  double force_max = 0.0;     ///< largest |normal force| on particle 0, N
  std::vector<Vec3> v, w;     ///< velocities after separation
  long steps = 0;
};

/// Runs `sim` until the contact between particle 0 and its partner (particle 1, or the plane
/// through the origin with normal +z when there is one particle) has begun and ended.
inline ImpactResult run_impact(Simulation& sim, long max_steps = 100000) {
  const auto& P = sim.particles();
  auto gap = [&] {
    if (P.size() == 1) return P.x[0].z - P.radius[0];
    return norm(P.x[0] - P.x[1]) - P.radius[0] - P.radius[1];
  };
  sim.prepare();
  const double dt = sim.time_step();
  ImpactResult r;
  double g_prev = gap(), t_start = -1.0;
  bool done = false;
  while (!done && r.steps < max_steps) {
    sim.step();
    ++r.steps;
    const double g = gap();
    r.overlap_max = std::max(r.overlap_max, -g);
    for (const auto& c : sim.contacts())
      if (c.i == 0 || c.j == 0) r.force_max = std::max(r.force_max, std::fabs(c.f_normal));
    const double t = sim.time();
    if (g_prev > 0.0 && g <= 0.0) t_start = t - dt + dt * g_prev / (g_prev - g);
    if (t_start >= 0.0 && g_prev <= 0.0 && g > 0.0) {
      const double t_end = t - dt + dt * (-g_prev) / (g - g_prev);
      r.contact_time = t_end - t_start;
      done = true;
    }
    g_prev = g;
  }
  if (!done) throw SimulationError("run_impact: the contact did not end");
  // One more step so that the last half kick with a zero force has been applied.
  sim.step();
  r.v = P.v;
  r.w = P.w;
  return r;
}

/// A simulation with SI defaults for the tests: no gravity, a cubic domain of +-half_box m (kept
/// small: the cell grid spans the whole domain and is rebuilt with it).
inline Simulation make_sim(double dt, const Vec3& gravity = {}, SimulationOptions opt = {},
                           double half_box = 0.05) {
  opt.domain_lo = {-half_box, -half_box, -half_box};
  opt.domain_hi = {half_box, half_box, half_box};
  Simulation sim(opt);
  sim.set_time_step(dt);
  sim.set_gravity(gravity);
  return sim;
}

inline Wall plane_wall(const std::string& name, int material, const Vec3& point,
                       const Vec3& normal) {
  Wall w;
  w.name = name;
  w.type = WallType::plane;
  w.material = material;
  w.point = point;
  w.normal = normalized(normal);
  return w;
}

/// Hertz overlap at which the elastic force equals f (sphere on a wall or a pair).
inline double hertz_overlap(double y_eff, double r_eff, double f) {
  return std::pow(f / (4.0 / 3.0 * y_eff * std::sqrt(r_eff)), 2.0 / 3.0);
}

inline std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ft4test::tmp_dir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

/// The message of the exception of type E thrown by f, or "" if none.
template <class E>
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

/// A floor at z = 0 and four side walls at x, y = 0 and `side`, of material `m`.
inline void add_open_box(Simulation& sim, int m, double side) {
  sim.add_wall(plane_wall("floor", m, {0, 0, 0}, {0, 0, 1}));
  for (int a = 0; a < 2; ++a) {
    Vec3 n{};
    n[a] = 1;
    sim.add_wall(plane_wall("lo" + std::to_string(a), m, {0, 0, 0}, n));
    sim.add_wall(plane_wall("hi" + std::to_string(a), m, {side, side, side}, -n));
  }
}

/// A box of side `side` (floor and four walls), a paddle mesh (half-length `half`, 4.4 mm wide,
/// z 3 to 8 mm) turning at `spin` rad/s about the box's vertical axis, and up to `count` spheres
/// of radius 0.8-1.0 mm (soft, friction 0.6, CDT rolling friction 0.4, SJKR 2e4 J/m3) on a
/// jittered lattice of pitch 2.3 mm that avoids the paddle, with random velocities (seeded).
/// The scene of the determinism tests: friction, rolling friction, cohesion, walls and a mesh.
/// `spheres` may narrow the radii (one radius: r_lo = r_hi) and give sphere 0 a twin of the
/// material (the same properties and interactions under another index).
struct PaddleBox {
  Simulation sim;
  int paddle = -1;
  int placed = 0;
};
struct PaddleBoxSpheres {
  double r_lo = 0.8e-3, r_hi = 1.0e-3;  ///< m
  bool twin_material_for_first = false;
  /// Each face of the paddle as divisions x divisions quads (1: two triangles a face).
  int paddle_divisions = 1;
};

inline PaddleBox paddle_box(SimulationOptions opt, double dt, double side, int count,
                            double half, double spin, std::uint64_t seed,
                            PaddleBoxSpheres spheres = {}) {
  PaddleBox b{make_sim(dt, {0, 0, -9.81}, opt, 0.05)};
  Simulation& sim = b.sim;
  const int ms = sim.add_material(soft());
  const Interaction in = interaction(0.6, 0.4, 0.1, "cdt", 2e4);
  sim.set_interaction(ms, ms, in);
  int twin = ms;
  if (spheres.twin_material_for_first) {
    Material m = soft();
    m.name = "soft_twin";
    twin = sim.add_material(m);
    sim.set_interaction(ms, twin, in);
    sim.set_interaction(twin, twin, in);
  }
  add_open_box(sim, ms, side);
  Wall paddle;
  paddle.name = "paddle";
  paddle.type = WallType::mesh;
  paddle.material = ms;
  for (int k = 0; k < 8; ++k)
    paddle.mesh.vertices.push_back(
        {(k & 1) ? half : -half, (k & 2) ? 0.0022 : -0.0022, (k & 4) ? 0.008 : 0.003});
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                       {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  const int d = spheres.paddle_divisions;
  if (d == 1) {
    for (const auto& f : q) {
      paddle.mesh.triangles.push_back({f[0], f[1], f[2]});
      paddle.mesh.triangles.push_back({f[0], f[2], f[3]});
    }
  } else {
    const std::vector<Vec3> corner = paddle.mesh.vertices;
    paddle.mesh.vertices.clear();
    for (const auto& f : q) {
      const Vec3 &a = corner[f[0]], &b = corner[f[1]], &c = corner[f[2]], &e = corner[f[3]];
      const int base = static_cast<int>(paddle.mesh.vertices.size());
      for (int v = 0; v <= d; ++v)
        for (int u = 0; u <= d; ++u) {
          const double s = double(u) / d, t = double(v) / d;
          paddle.mesh.vertices.push_back(a * ((1 - s) * (1 - t)) + b * (s * (1 - t)) +
                                         c * (s * t) + e * ((1 - s) * t));
        }
      for (int v = 0; v < d; ++v)
        for (int u = 0; u < d; ++u) {
          const int p00 = base + v * (d + 1) + u, p10 = p00 + 1, p01 = p00 + d + 1,
                    p11 = p01 + 1;
          paddle.mesh.triangles.push_back({p00, p10, p11});
          paddle.mesh.triangles.push_back({p00, p11, p01});
        }
    }
    paddle.mesh.weld(1e-12);
  }
  paddle.grid = dem::MeshGrid(paddle.mesh, 2e-3);
  paddle.motion.origin0 = {side / 2, side / 2, 0};
  paddle.motion.segments.push_back({0.0, 1.0, {}, spin});
  b.paddle = sim.add_wall(std::move(paddle));
  Rng rng(seed);
  const int per_side = static_cast<int>(side / 2.3e-3);
  for (int k = 0; k < per_side && b.placed < count; ++k)
    for (int j = 0; j < per_side && b.placed < count; ++j)
      for (int i = 0; i < per_side && b.placed < count; ++i) {
        const Vec3 x{(i + 0.5) * 2.3e-3, (j + 0.5) * 2.3e-3, 1.2e-3 + k * 2.3e-3};
        // Not inside the paddle (+-half x +-2.2 x 3..8 mm about the centre) or touching it.
        if (x.z < 0.0093 && x.z > 0.0017 && std::fabs(x.x - side / 2) < half + 0.0012 &&
            std::fabs(x.y - side / 2) < 0.0033)
          continue;
        sim.add_particle(b.placed == 0 ? twin : ms, rng.uniform(spheres.r_lo, spheres.r_hi),
                         x + Vec3{rng.uniform(-1e-4, 1e-4), rng.uniform(-1e-4, 1e-4), 0},
                         Vec3{rng.normal(), rng.normal(), rng.normal()} * 0.2);
        ++b.placed;
      }
  return b;
}

/// Whether two simulations hold the same positions, velocities and spins, bit for bit, and
/// the same load on wall `wall`.
inline bool same_state(const Simulation& a, const Simulation& b, int wall) {
  const auto& p = a.particles();
  const auto& q = b.particles();
  auto eq = [](const std::vector<Vec3>& u, const std::vector<Vec3>& v) {
    return u.size() == v.size() && std::memcmp(u.data(), v.data(), u.size() * sizeof(Vec3)) == 0;
  };
  return eq(p.x, q.x) && eq(p.v, q.v) && eq(p.w, q.w) &&
         a.wall_load(wall).force == b.wall_load(wall).force &&
         a.wall_load(wall).torque == b.wall_load(wall).torque;
}

}  // namespace ft4dem::physics_test
