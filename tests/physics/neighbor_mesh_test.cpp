// Neighbour search against brute force; triangle meshes: a sphere resting and rolling on a
// flat mesh of many triangles feels the plane's force, a moving mesh pushes a sphere, and the
// load on a rotating mesh body equals the reaction of the particle forces.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>

#include "core/rng.hpp"
#include "dem/geometry/mesh_grid.hpp"
#include "dem/neighbor/pair_list.hpp"
#include "physics_util.hpp"
#include "../common/meshes.hpp"

namespace ft4dem::physics_test {
namespace {

// CellGrid::pairs must list exactly the pairs of pairs_brute_force (same order) on random
// polydisperse packings: radii ratio 1-5, dense and dilute, particles at the box faces.
TEST(PhysicsNeighbor, CellGridEqualsBruteForce) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u}) {
    Rng rng(seed);
    const int n = 300 + 400 * static_cast<int>(seed);
    const double r_min = 1e-3, r_max = seed % 2 ? 5e-3 : 2e-3;
    const double box = 0.02 * std::cbrt(n / 300.0) * (seed > 2 ? 2.0 : 1.0);
    std::vector<Vec3> x(n);
    std::vector<double> r(n);
    for (int i = 0; i < n; ++i) {
      r[i] = rng.uniform(r_min, r_max);
      x[i] = {rng.uniform(0, box), rng.uniform(0, box), rng.uniform(0, box)};
    }
    x[0] = {0, 0, 0};
    x[1] = {box, box, box};
    const double skin = 0.5 * r_min;
    dem::CellGrid grid;
    ASSERT_EQ(grid.build({0, 0, 0}, {box, box, box}, 2 * r_max + skin, x), -1);
    std::vector<dem::Pair> cell;
    grid.pairs(x, r, skin, cell);
    const auto brute = dem::pairs_brute_force(x, r, skin);
    EXPECT_GT(brute.size(), static_cast<std::size_t>(n / 10)) << "seed " << seed;
    EXPECT_TRUE(cell == brute) << "seed " << seed << ": " << cell.size() << " vs " << brute.size();
  }
}

// A position far outside the grid (1e173 m, as a corrupt state file gave one) or NaN falls in
// an edge cell and is reported as outside, instead of an undefined float-to-int conversion.
TEST(PhysicsNeighbor, CellGridClampsPositionsFarOutsideOrNaN) {
  dem::CellGrid grid;
  const std::vector<Vec3> x = {{0.5, 0.5, 0.5}, {1.41e173, -1e300, 0.5}, {NAN, 0.5, 0.5}};
  EXPECT_EQ(grid.build({0, 0, 0}, {1, 1, 1}, 0.25, x), 1);
  EXPECT_EQ(grid.cell_of({1.41e173, 0.5, 0.5}), grid.cell_of({0.99, 0.5, 0.5}));
  EXPECT_EQ(grid.cell_of({-1e300, -1e300, -1e300}), 0);
  EXPECT_EQ(grid.cell_of({NAN, NAN, NAN}), 0);
  EXPECT_EQ(grid.cell_of({0.3, 0.6, 0.9}), (3 * 4 + 2) * 4 + 1);
}

using test::flat_grid;

Wall mesh_wall(const std::string& name, int material, dem::TriangleMesh mesh, double cell) {
  Wall w;
  w.name = name;
  w.type = WallType::mesh;
  w.material = material;
  w.grid = dem::MeshGrid(mesh, cell);
  w.mesh = std::move(mesh);
  return w;
}

/// Runs a sphere on the floor (plane or 20x20 mesh of 4 mm squares) and returns its positions.
std::vector<Vec3> floor_run(bool mesh, const Vec3& x0, const Vec3& v0, int steps, Vec3* f0) {
  const Material mat = soft();
  const double r = 5e-3, g = 9.81;
  Simulation sim = make_sim(0.1 * dem::rayleigh_time(r, mat), {0, 0, -g}, {}, 0.2);
  const int ms = sim.add_material(mat);
  sim.set_interaction(ms, ms, interaction(0.5, 0.3, 0.02));
  if (mesh) sim.add_wall(mesh_wall("floor", ms, flat_grid(20, 4e-3), 1e-2));
  else sim.add_wall(plane_wall("floor", ms, {0, 0, 0}, {0, 0, 1}));
  sim.add_particle(ms, r, x0, v0);
  sim.prepare();
  *f0 = sim.particles().f[0];
  std::vector<Vec3> out;
  for (int s = 0; s < steps; ++s) {
    sim.step();
    out.push_back(sim.particles().x[0]);
    EXPECT_LE(sim.contacts().size(), 1u) << "one contact, step " << s;
  }
  return out;
}

// A sphere on a vertex shared by six triangles (and on the edges it rolls over) gets one contact
// with the plane's force: resting at the vertex (40 mm, 40 mm), and rolling with friction and
// rolling friction across ~10 triangles from there. Positions agree with the analytic plane to
// 1e-12 m (the same contact point, normal and overlap up to rounding).
TEST(PhysicsMesh, SharedVertexAndEdgesActAsOnePlane) {
  const double r = 5e-3;
  const Vec3 vertex{0.04, 0.04, r - 2e-6};
  Vec3 f_mesh, f_plane;
  const auto rest_mesh = floor_run(true, vertex, {}, 2000, &f_mesh);
  const auto rest_plane = floor_run(false, vertex, {}, 2000, &f_plane);
  EXPECT_NEAR(f_mesh.z, f_plane.z, 1e-12 * std::fabs(f_plane.z));
  EXPECT_GT(f_plane.z, 0.0);
  double worst = 0;
  for (std::size_t k = 0; k < rest_mesh.size(); ++k) worst = std::max(worst, norm(rest_mesh[k] - rest_plane[k]));
  EXPECT_LT(worst, 1e-12);
  const auto roll_mesh = floor_run(true, vertex, {0.3, 0.1, 0}, 6000, &f_mesh);
  const auto roll_plane = floor_run(false, vertex, {0.3, 0.1, 0}, 6000, &f_plane);
  worst = 0;
  for (std::size_t k = 0; k < roll_mesh.size(); ++k) worst = std::max(worst, norm(roll_mesh[k] - roll_plane[k]));
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(roll_plane.back().x - vertex.x, 0.015) << "it must cross several triangles";
  std::printf("[measured] mesh vs plane: largest position difference %.3g m (rolling %.3g m)\n",
              worst, roll_plane.back().x - vertex.x);
}

/// Runs a sphere rocking in a 90-degree trough along x (two faces, as a mesh of four triangles
/// or as two planes) and returns its positions; `swaps` counts the steps at which the deeper
/// face changed (the sign of y: the mesh finds its contacts deepest first).
std::vector<Vec3> trough_run(bool mesh, int steps, int* swaps) {
  const Material mat = soft();
  const double r = 5e-3, g = 9.81, a = 0.08, b = 0.02;
  Simulation sim = make_sim(0.1 * dem::rayleigh_time(r, mat), {0, 0, -g}, {}, 0.2);
  const int ms = sim.add_material(mat);
  sim.set_interaction(ms, ms, interaction(0.9, 0.3, 0.02));
  if (mesh) {
    dem::TriangleMesh m;
    m.vertices = {{-a, 0, 0}, {a, 0, 0}, {a, -b, b}, {-a, -b, b}, {a, b, b}, {-a, b, b}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 4, 1}, {0, 5, 4}};
    sim.add_wall(mesh_wall("trough", ms, std::move(m), 1e-2));
  } else {
    sim.add_wall(plane_wall("left", ms, {0, 0, 0}, {0, 1, 1}));
    sim.add_wall(plane_wall("right", ms, {0, 0, 0}, {0, -1, 1}));
  }
  // Resting on both faces less 1 um, moving along the trough and across it.
  sim.add_particle(ms, r, {-0.05, 0, r * std::sqrt(2.0) - 1e-6}, {0.3, 0.04, 0});
  sim.prepare();
  std::vector<Vec3> out;
  *swaps = 0;
  for (int s = 0; s < steps; ++s) {
    sim.step();
    const Vec3 x = sim.particles().x[0];
    if (!out.empty() && (x.y > 0) != (out.back().y > 0)) ++*swaps;
    out.push_back(x);
  }
  return out;
}

// A sphere rocking in a trough of two mesh faces touches both; they are found deepest first, so
// their order changes each time it rocks across the bottom line, and each contact's history
// must follow its face to another slot (Simulation::find_wall_contacts). Its positions agree
// with those in the same trough of two planes (whose contacts keep their order) to 1e-12 m.
TEST(PhysicsMesh, HistoryFollowsEachFaceOfATroughWhenTheirOrderChanges) {
  int swaps_mesh = 0, swaps_plane = 0;
  const auto in_mesh = trough_run(true, 8000, &swaps_mesh);
  const auto in_planes = trough_run(false, 8000, &swaps_plane);
  double worst = 0;
  for (std::size_t k = 0; k < in_mesh.size(); ++k)
    worst = std::max(worst, norm(in_mesh[k] - in_planes[k]));
  EXPECT_LT(worst, 1e-12);
  EXPECT_GE(swaps_mesh, 4) << "the deeper face must change several times";
  EXPECT_GE(swaps_plane, 4);
  EXPECT_GT(in_planes.back().x - in_planes.front().x, 0.01) << "it must slide along the trough";
  std::printf("[measured] trough, mesh vs planes: largest position difference %.3g m over %d "
              "changes of the deeper face\n", worst, swaps_mesh);
}

// A square plate (two triangles, plane x = 0) moving at V = 0.5 m/s along +x hits a sphere at
// rest: an elastic bounce off an infinite mass leaves the sphere at (1 + e) V; e = 1 and 0.5,
// within 1% at dt = t_c/100.
TEST(PhysicsMesh, MovingPlatePushesSphere) {
  const Material mat = glass();
  const double r = 5e-3, v_wall = 0.5;
  for (double e : {1.0, 0.5}) {
    const HertzImpact h = hertz_impact(y_eff(mat, mat), r, sphere_mass(mat, r), v_wall);
    Simulation sim = make_sim(h.contact_time / 400, {}, {}, 0.05);
    const int ms = sim.add_material(mat);
    sim.set_interaction(ms, ms, interaction(e));
    dem::TriangleMesh plate;
    const double a = 0.01;
    plate.vertices = {{0, -a, -a}, {0, a, -a}, {0, a, a}, {0, -a, a}};
    plate.triangles = {{0, 1, 2}, {0, 2, 3}};
    Wall w = mesh_wall("plate", ms, plate, 0.01);
    w.motion.segments.push_back({0.0, 1.0, {v_wall, 0, 0}, 0.0});
    sim.add_wall(std::move(w));
    sim.add_particle(ms, r, {r + 1e-4, 0, 0});
    sim.prepare();
    while (sim.time() < 1e-4 / v_wall + 5 * h.contact_time) sim.step();
    const double v = sim.particles().v[0].x;
    EXPECT_NEAR(v, (1 + e) * v_wall, 0.01 * (1 + e) * v_wall) << "e = " << e;
    EXPECT_GT(sim.particles().x[0].x - sim.walls()[0].origin.x, r) << "separated";
    std::printf("[measured] moving plate e %.1f: sphere %.6g m/s ((1+e)V = %.6g)\n", e, v,
                (1 + e) * v_wall);
  }
}

/// An axis-aligned box [lo, hi] as 12 outward triangles.
dem::TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi) {
  dem::TriangleMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.push_back({(k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z});
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  return m;
}

// A paddle (box mesh, 40 x 4 x 10 mm) rotating at 20 rad/s about z through 40 spheres, with
// friction and rolling friction, no gravity, no other walls. At every step the load summed in
// the contact loop equals minus the particles' total force, and its torque about the origin
// minus the particles' total torque about it (sum of (x_i - o) x f_i + t_i: pair forces cancel
// in it), to 1e-9 of the scale, with the lever arm at the wall's surface point
// (wall_lever_arm = "surface_point"); with rolling_reaction_on_walls off (LIGGGHTS) the
// difference is the rolling torques' sum, non-zero here. With LIGGGHTS' lever arm R - delta/2
// (the default) the particle's tangential couple is taken at R - delta/2 while the force acts
// on the wall at R - delta: a mismatch of O(delta/2 F_t), measured 4.3e-4 of the scale here.
TEST(PhysicsMesh, RotatingBodyLoadEqualsParticleReaction) {
  for (int variant : {0, 1, 2}) {
    const bool reaction = variant != 1;
    const Material mat = soft();
    const double r = 2e-3;
    SimulationOptions opt;
    opt.rolling_reaction_on_walls = reaction;
    opt.wall.lever_arm =
        variant == 2 ? dem::WallLeverArm::half_overlap : dem::WallLeverArm::surface_point;
    Simulation sim = make_sim(0.1 * dem::rayleigh_time(r, mat), {}, opt, 0.05);
    const int ms = sim.add_material(mat);
    sim.set_interaction(ms, ms, interaction(0.5, 0.4, 0.1));
    Wall w = mesh_wall("paddle", ms, box_mesh({-0.02, -0.002, -0.005}, {0.02, 0.002, 0.005}), 4e-3);
    w.motion.segments.push_back({0.0, 1.0, {}, 20.0});
    const int k = sim.add_wall(std::move(w));
    Rng rng(3);
    std::vector<Vec3> xs;
    while (xs.size() < 40) {
      const double rho = rng.uniform(0.005, 0.022), phi = rng.uniform(0, 2 * M_PI);
      const Vec3 x{rho * std::cos(phi), rho * std::sin(phi), rng.uniform(-0.004, 0.004)};
      if (std::fabs(x.y) < 0.002 + r + 1e-4 && std::fabs(x.x) < 0.02 + r) continue;
      bool ok = true;
      for (const Vec3& y : xs) ok = ok && norm(x - y) > 2 * r;
      if (ok) xs.push_back(x);
    }
    for (const Vec3& x : xs) sim.add_particle(ms, r, x);
    sim.prepare();
    double worst_f = 0, worst_t = 0, rolling_gap = 0;
    int touching = 0;
    for (int s = 0; s < 3000; ++s) {
      sim.step();
      const auto& P = sim.particles();
      Vec3 f{}, t{};
      double fs = 1e-30, ts = 1e-30;  // scales: sums of the magnitudes of the terms
      for (std::size_t i = 0; i < P.size(); ++i) {
        const Vec3 ti = cross(P.x[i] - sim.walls()[k].origin, P.f[i]) + P.t[i];
        f += P.f[i];
        t += ti;
        fs += norm(P.f[i]);
        ts += norm(ti);
      }
      const auto& load = sim.wall_load(k);
      if (norm(load.force) > 0) ++touching;
      worst_f = std::max(worst_f, norm(load.force + f) / fs);
      const double dt_rel = norm(load.torque + t) / ts;
      if (reaction) worst_t = std::max(worst_t, dt_rel);
      else rolling_gap = std::max(rolling_gap, dt_rel);
    }
    EXPECT_GT(touching, 200) << "the paddle must push spheres";
    EXPECT_LT(worst_f, 1e-9);
    if (variant == 0) {
      EXPECT_LT(worst_t, 1e-9);
    }
    if (variant == 1) {
      EXPECT_GT(rolling_gap, 1e-6);
    }
    if (variant == 2) {
      EXPECT_LT(worst_t, 2e-3);
      EXPECT_GT(worst_t, 1e-6);
    }
    std::printf("[measured] paddle variant %d: force mismatch %.3g, torque mismatch %.3g, "
                "without rolling reaction %.3g\n", variant, worst_f, worst_t, rolling_gap);
  }
}

// A wall's frame changes (Wall::to_body, to_world, dir_to_world) skip the rotation's arithmetic
// at angle 0 for vectors without a zero component: the same bits as the formula, for every
// vector -- zeros of either sign included -- at angle 0 (and -0) and at an angle that turns.
TEST(PhysicsWall, FrameChangesGiveTheRotationsBitsAtAngleZeroAndTurned) {
  auto bits = [](const Vec3& a) {
    return std::array<std::uint64_t, 3>{std::bit_cast<std::uint64_t>(a.x),
                                        std::bit_cast<std::uint64_t>(a.y),
                                        std::bit_cast<std::uint64_t>(a.z)};
  };
  Rng rng(11);
  for (double angle : {0.0, -0.0, 0.3}) {
    Wall w;
    w.motion.axis = normalized(Vec3{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)});
    w.origin = {0.01, -0.02, 0.03};
    w.cos_angle = std::cos(angle);
    w.sin_angle = std::sin(angle);
    int zeros = 0;
    for (int n = 0; n < 2000; ++n) {
      Vec3 v{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1)};
      for (int d = 0; d < 3; ++d)  // some components +0 or -0
        if (n % 5 == d) v[d] = n % 2 ? 0.0 : -0.0;
      const Vec3 p = v + w.origin;  // to_body's difference p - origin is v again, or near it
      zeros += v.x == 0.0 || v.y == 0.0 || v.z == 0.0;
      EXPECT_EQ(bits(w.to_body(p)), bits(rotate_cs(p - w.origin, w.motion.axis, w.cos_angle,
                                                   -w.sin_angle)));
      EXPECT_EQ(bits(w.to_world(v)),
                bits(w.origin + rotate_cs(v, w.motion.axis, w.cos_angle, w.sin_angle)));
      EXPECT_EQ(bits(w.dir_to_world(v)),
                bits(rotate_cs(v, w.motion.axis, w.cos_angle, w.sin_angle)));
      const Vec3 b = w.to_body(v);  // the body frame of a point at the origin's offset
      EXPECT_EQ(bits(b), bits(rotate_cs(v - w.origin, w.motion.axis, w.cos_angle, -w.sin_angle)));
    }
    EXPECT_GT(zeros, 1000);
  }
}

}  // namespace
}  // namespace ft4dem::physics_test
