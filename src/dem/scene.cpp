#include "dem/scene.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>

#include "core/memory.hpp"
#include "core/rng.hpp"
#include "dem/geometry/mesh_contact.hpp"
#include "dem/geometry/primitives.hpp"
#include "dem/geometry/stl.hpp"

namespace ft4dem::dem {

namespace fs = std::filesystem;

Material read_material(io::ConfigTable& m, const std::string& name) {
  Material mat;
  mat.name = name;
  mat.youngs_modulus = m.get_double("youngs_modulus");
  m.require(mat.youngs_modulus > 0.0, "youngs_modulus", "must be > 0 Pa");
  mat.poisson_ratio = m.get_double("poisson_ratio");
  m.require(mat.poisson_ratio > -1.0 && mat.poisson_ratio < 0.5, "poisson_ratio",
            "must be in (-1, 0.5)");
  mat.density = m.get_double("density");
  m.require(mat.density > 0.0, "density", "must be > 0 kg/m3");
  m.finish();
  return mat;
}

Interaction read_interaction_params(io::ConfigTable& it) {
  Interaction in;
  in.restitution = it.get_double("restitution");
  it.require(in.restitution > 0.0 && in.restitution <= 1.0, "restitution", "must be in (0, 1]");
  in.friction = it.get_double("friction", 0.0);
  it.require(in.friction >= 0.0, "friction", "must be >= 0");
  in.rolling_friction = it.get_double("rolling_friction", 0.0);
  it.require(in.rolling_friction >= 0.0, "rolling_friction", "must be >= 0");
  {
    const auto names = model_names<RollingModel>();
    in.rolling_model = it.get_choice("rolling_model", {names.begin(), names.end()}, "cdt");
  }
  in.rolling_damping = it.get_double("rolling_damping", 0.0);
  it.require(in.rolling_damping >= 0.0, "rolling_damping",
             "must be >= 0 (the epsd dashpot's eta_r; 0 = no dashpot)");
  it.require(in.rolling_damping == 0.0 || in.rolling_model == "epsd", "rolling_damping",
             "is the dashpot of rolling_model \"epsd\" only");
  in.cohesion_energy_density = it.get_double("cohesion_energy_density", 0.0);
  it.require(in.cohesion_energy_density >= 0.0, "cohesion_energy_density", "must be >= 0 J/m3");
  return in;
}

void read_materials(io::ConfigTable& root, Simulation& sim) {
  io::ConfigTable mats = root.table("materials");
  for (const std::string& name : mats.keys()) {
    io::ConfigTable m = mats.table(name);
    sim.add_material(read_material(m, name));
  }
}

void read_interactions(io::ConfigTable& root, Simulation& sim) {
  for (io::ConfigTable& it : root.tables("interactions")) {
    const auto names = it.get_strings("materials");
    it.require(names.size() == 2, "materials", "must name two materials, e.g. [\"glass\", \"steel\"]");
    const int a = sim.material_index(names[0]), b = sim.material_index(names[1]);
    it.require(a >= 0, "materials", "\"" + names[0] + "\" is not a [materials] entry");
    it.require(b >= 0, "materials", "\"" + names[1] + "\" is not a [materials] entry");
    it.require(!sim.has_interaction(a, b), "materials", "this pair already has an interaction");
    const Interaction in = read_interaction_params(it);
    it.finish();
    sim.set_interaction(a, b, in);
  }
}

void read_law_options(io::ConfigTable& s, SimulationOptions& o) {
  // Each key sets an option of the model it belongs to (law_registry.hpp).
  bool& clamp = o.law.get<NormalHertz>().clamp;
  clamp = s.get_bool("clamp_normal_force", clamp);
  bool& stop = o.law.get<RollingCdt>().stop_limit;
  stop = s.get_bool("cdt_stop_limit", stop);
  bool& reduce = o.law.get<CohesionSjkr2>().tangential_reduce;
  reduce = s.get_bool("tangential_reduce", reduce);
  // Rolling resistance resists rolling, not twisting, unless asked (LIGGGHTS torsionTorque).
  const bool torsion = s.get_bool("rolling_torsion_torque", false);
  o.law.get<RollingCdt>().torsion_torque = torsion;
  o.law.get<RollingEpsd>().torsion_torque = torsion;
  o.law.get<RollingEpsd2>().torsion_torque = torsion;
  const std::string arm = s.get_choice("wall_lever_arm", {"half_overlap", "surface_point"},
                                       "half_overlap");
  o.wall.lever_arm = arm == "half_overlap" ? WallLeverArm::half_overlap : WallLeverArm::surface_point;
  o.rolling_reaction_on_walls = s.get_bool("rolling_reaction_on_walls", o.rolling_reaction_on_walls);
  o.skin = s.get_double("skin", o.skin);
  s.require(o.skin >= 0.0, "skin", "must be >= 0 m (0 = adaptive: chosen at each neighbour rebuild)");
  o.max_overlap_fraction = s.get_double("max_overlap_fraction", o.max_overlap_fraction);
  s.require(o.max_overlap_fraction > 0.0 && o.max_overlap_fraction < 1.0, "max_overlap_fraction",
            "must be in (0, 1)");
}

static Vec3 unit(io::ConfigTable& t, const std::string& key, const Vec3& fallback) {
  const Vec3 v = t.get_vec3(key, fallback);
  t.require(norm(v) > 0.0, key, "must be a non-zero vector");
  return normalized(v);
}

Wall read_wall(io::ConfigTable& t, const Simulation& sim, const std::string& base_dir,
               double mesh_cell) {
  Wall w;
  w.name = t.get_string("name");
  const std::string type = t.get_choice("type", {"plane", "disc", "cylinder", "mesh"}, "plane");
  const std::string mat = t.get_string("material");
  w.material = sim.material_index(mat);
  t.require(w.material >= 0, "material", "\"" + mat + "\" is not a [materials] entry");
  // Motion: the body origin and rotation axis, and segments of constant velocity.
  w.motion.origin0 = t.get_vec3("origin", {});
  w.motion.axis = unit(t, "rotation_axis", {0.0, 0.0, 1.0});
  for (io::ConfigTable& m : t.tables("motion")) {
    MotionSegment s;
    s.t_begin = m.get_double("start", 0.0);
    s.t_end = m.get_double("end", std::numeric_limits<double>::infinity());
    m.require(s.t_end > s.t_begin, "end", "must be later than start");
    s.velocity = m.get_vec3("velocity", {});
    s.angular_velocity = m.get_double("angular_velocity", 0.0);
    m.finish();
    w.motion.segments.push_back(s);
  }
  // Geometry is given in world coordinates at t = 0 and stored relative to the origin.
  const Vec3 o = w.motion.origin0;
  if (type == "plane") {
    w.type = WallType::plane;
    w.point = t.get_vec3("point") - o;
    w.normal = unit(t, "normal", {0.0, 0.0, 1.0});
  } else if (type == "disc") {
    w.type = WallType::disc;
    w.point = t.get_vec3("point") - o;
    w.normal = unit(t, "normal", {0.0, 0.0, 1.0});
    w.radius = t.get_double("radius");
    t.require(w.radius > 0.0, "radius", "must be > 0 m");
  } else if (type == "cylinder") {
    w.type = WallType::cylinder;
    w.point = t.get_vec3("point") - o;
    w.normal = unit(t, "axis", {0.0, 0.0, 1.0});
    w.radius = t.get_double("radius");
    t.require(w.radius > 0.0, "radius", "must be > 0 m");
    if (t.has("height")) {
      const double h = t.get_double("height");
      t.require(h > 0.0, "height", "must be > 0 m (omit it for an endless cylinder)");
      w.z_lo = 0.0;
      w.z_hi = h;
    }
  } else {
    w.type = WallType::mesh;
    const std::string stl = t.get_string("stl");
    MeshTransform tr;
    tr.scale = t.get_double("scale", 1.0);
    t.require(tr.scale > 0.0, "scale", "must be > 0 (e.g. 0.001 for millimetres)");
    tr.rotation_axis = unit(t, "rotate_axis", {0.0, 0.0, 1.0});
    tr.rotation_angle = t.get_double("rotate_angle", 0.0);
    tr.translation = t.get_vec3("translate", {}) - o;
    const fs::path path = fs::path(stl).is_absolute() ? fs::path(stl) : fs::path(base_dir) / stl;
    w.mesh = read_stl(path.string(), tr);
    t.require(w.mesh.size() > 0, "stl", "the STL file has no triangles");
    Vec3 lo, hi;
    w.mesh.bounds(lo, hi);
    const Vec3 ext = hi - lo;
    // Cells about a particle diameter, but not more than ~100 per side.
    const double cell = std::max(mesh_cell, std::max({ext.x, ext.y, ext.z}) / 100.0);
    w.grid = MeshGrid(w.mesh, cell);
  }
  t.finish();
  return w;
}

Simulation load_scene(const std::string& path, SceneRun& run, int threads) {
  const toml::table doc = io::parse_toml_file(path);
  io::ConfigTable root(doc, path, "");
  const std::string base_dir = fs::path(path).parent_path().string();
  io::ConfigTable s = root.table("simulation");
  SimulationOptions opt;
  opt.threads = threads;
  read_law_options(s, opt);
  run.duration = s.get_double("duration");
  s.require(run.duration > 0.0, "duration", "must be > 0 s");
  run.output_interval = s.get_double("output_interval");
  s.require(run.output_interval > 0.0, "output_interval", "must be > 0 s");
  run.write_contacts = s.get_bool("write_contacts", true);
  const Vec3 gravity = s.get_vec3("gravity", {0.0, 0.0, -9.81});
  const bool has_dt = s.has("time_step"), has_frac = s.has("time_step_fraction");
  s.require(!(has_dt && has_frac), "time_step", "give time_step or time_step_fraction, not both");
  const double dt = has_dt ? s.get_double("time_step") : 0.0;
  const double frac = s.get_double("time_step_fraction", 0.1);
  if (has_dt) s.require(dt > 0.0, "time_step", "must be > 0 s");
  s.require(frac > 0.0 && frac <= 1.0, "time_step_fraction", "must be in (0, 1]");
  const bool has_domain = s.has("domain_lo") || s.has("domain_hi");
  Vec3 dlo, dhi;
  if (has_domain) {
    dlo = s.get_vec3("domain_lo");
    dhi = s.get_vec3("domain_hi");
    s.require(dhi.x > dlo.x && dhi.y > dlo.y && dhi.z > dlo.z, "domain_hi",
              "must be above domain_lo in x, y and z");
  }
  s.finish();

  // Build in a temporary to know the particles before the domain is fixed.
  Simulation sim(opt);
  read_materials(root, sim);
  read_interactions(root, sim);
  std::vector<std::string> particle_where;
  for (io::ConfigTable& p : root.tables("particles")) {
    const std::string mat = p.get_string("material");
    const int m = sim.material_index(mat);
    p.require(m >= 0, "material", "\"" + mat + "\" is not a [materials] entry");
    const double r = p.get_double("radius");
    p.require(r > 0.0, "radius", "must be > 0 m");
    const Vec3 x = p.get_vec3("position");
    const Vec3 v = p.get_vec3("velocity", {});
    const Vec3 w = p.get_vec3("angular_velocity", {});
    p.finish();
    sim.add_particle(m, r, x, v, w);
    particle_where.push_back(p.where("position"));
  }
  for (io::ConfigTable& f : root.tables("fill")) {
    const std::string mat = f.get_string("material");
    const int m = sim.material_index(mat);
    f.require(m >= 0, "material", "\"" + mat + "\" is not a [materials] entry");
    const long count = f.get_int("count");
    f.require(count > 0, "count", "must be > 0");
    check_particle_memory(static_cast<double>(sim.particles().size()) + static_cast<double>(count),
                          f.where("count"));
    const double rmin = f.has("radius") ? f.get_double("radius") : f.get_double("radius_min");
    const double rmax = f.has("radius") ? rmin : f.get_double("radius_max");
    f.require(rmin > 0.0 && rmax >= rmin, "radius", "radius (or radius_min <= radius_max) must be > 0 m");
    const Vec3 lo = f.get_vec3("lo"), hi = f.get_vec3("hi");
    f.require(hi.x - lo.x > 2 * rmax && hi.y - lo.y > 2 * rmax && hi.z - lo.z > 2 * rmax, "hi",
              "the box [lo, hi] must be larger than a particle in x, y and z");
    const long seed = f.get_int("seed", 1);
    const Vec3 v = f.get_vec3("velocity", {});
    f.finish();
    Rng rng(static_cast<std::uint64_t>(seed));
    long placed = 0, tries = 0;
    const std::size_t first = sim.particles().size();
    std::vector<Vec3> xs;
    std::vector<double> rs;
    while (placed < count) {
      if (++tries > 1000 * count)
        throw InputError(f.where("count") + ": could place only " + std::to_string(placed) +
                         " of " + std::to_string(count) + " spheres without overlap in the box");
      const double r = rmin + (rmax - rmin) * rng.uniform();
      const Vec3 x{rng.uniform(lo.x + r, hi.x - r), rng.uniform(lo.y + r, hi.y - r),
                   rng.uniform(lo.z + r, hi.z - r)};
      bool ok = true;
      for (std::size_t k = 0; k < xs.size() && ok; ++k)
        ok = norm2(x - xs[k]) >= (r + rs[k]) * (r + rs[k]);
      for (std::size_t k = 0; k < first && ok; ++k) {
        const double rr = r + sim.particles().radius[k];
        ok = norm2(x - sim.particles().x[k]) >= rr * rr;
      }
      if (!ok) continue;
      xs.push_back(x);
      rs.push_back(r);
      sim.add_particle(m, r, x, v, {});
      particle_where.push_back(f.where("lo"));
      ++placed;
    }
  }
  for (io::ConfigTable& w : root.tables("walls")) {
    double rmax = 0.0;
    for (double r : sim.particles().radius) rmax = std::max(rmax, r);
    Wall wall = read_wall(w, sim, base_dir, 2.0 * rmax);
    if (sim.wall_index(wall.name) >= 0)
      throw InputError(w.where("name") + ": wall name \"" + wall.name + "\" is used twice");
    sim.add_wall(std::move(wall));
  }
  root.finish();

  const Particles& P = sim.particles();
  if (P.size() == 0) throw InputError(path + ": the scene has no [[particles]] or [[fill]]");
  // A particle must not start inside a wall.
  for (std::size_t i = 0; i < P.size(); ++i)
    for (const Wall& w : sim.walls()) {
      std::optional<WallContact> c;
      const Vec3 xb = w.to_body(P.x[i]);
      if (w.type == WallType::plane) c = plane_contact(w.point, w.normal, xb, P.radius[i]);
      if (w.type == WallType::disc) c = disc_contact(w.point, w.normal, w.radius, xb, P.radius[i]);
      if (w.type == WallType::cylinder)
        c = cylinder_inner_contact(w.point, w.normal, w.radius, w.z_lo, w.z_hi, xb, P.radius[i]);
      if (w.type == WallType::mesh) {
        std::vector<int> all(w.mesh.size());
        for (std::size_t k = 0; k < all.size(); ++k) all[k] = static_cast<int>(k);
        std::vector<MeshContact> hits;
        mesh_contacts(w.mesh, all, xb, P.radius[i], hits);
        if (!hits.empty()) c = WallContact{hits[0].point, hits[0].normal, hits[0].overlap};
      }
      if (c && c->overlap > 1e-12 * P.radius[i])
        throw InputError(particle_where[i] + ": particle " + std::to_string(i) +
                         " starts inside wall \"" + w.name + "\" (overlap " +
                         std::to_string(c->overlap) + " m); move it or the wall");
    }
  // Domain: given, or the particles' box grown generously.
  if (!has_domain) {
    dlo = P.x[0];
    dhi = P.x[0];
    double rmax = 0.0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      for (int a = 0; a < 3; ++a) {
        dlo[a] = std::min(dlo[a], P.x[i][a]);
        dhi[a] = std::max(dhi[a], P.x[i][a]);
      }
      rmax = std::max(rmax, P.radius[i]);
    }
    const Vec3 ext = dhi - dlo;
    const double grow = std::max({20.0 * rmax, ext.x, ext.y, ext.z});
    dlo -= Vec3{grow, grow, grow};
    dhi += Vec3{grow, grow, grow};
  }
  opt.domain_lo = dlo;
  opt.domain_hi = dhi;
  // Rebuild with the final options (materials, particles and walls copied over).
  Simulation out(opt);
  for (const Material& m : sim.materials()) out.add_material(m);
  {
    // Re-read interactions (cheap) to copy them.
    io::ConfigTable root2(doc, path, "");
    read_interactions(root2, out);
  }
  for (std::size_t i = 0; i < P.size(); ++i)
    out.add_particle(P.material[i], P.radius[i], P.x[i], P.v[i], P.w[i]);
  for (const Wall& w : sim.walls()) out.add_wall(w);
  out.set_gravity(gravity);
  out.set_time_step(has_dt ? dt : out.rayleigh_time_step(frac));
  return out;
}

void run_scene(Simulation& sim, const SceneRun& run, const std::string& out_dir, bool progress) {
  fs::create_directories(out_dir);
  auto open = [&](const std::string& name) {
    std::ofstream f(fs::path(out_dir) / name);
    if (!f) throw InputError(out_dir + ": cannot write " + name);
    f.precision(12);
    return f;
  };
  std::ofstream pf = open("particles.csv"), cf = open("contacts.csv"), bf = open("bodies.csv");
  pf << "# units: t s; x y z m; vx vy vz m/s; wx wy wz rad/s\n"
        "t,id,x,y,z,vx,vy,vz,wx,wy,wz\n";
  cf << "# units: t s; overlap m; fn ft N (fn > 0 repulsive); j is a particle id or a wall name\n"
        "t,i,j,overlap,fn,ft\n";
  bf << "# units: t s; fx fy fz N (force on the body); tx ty tz N m (torque about the body "
        "origin)\nt,body,fx,fy,fz,tx,ty,tz\n";
  const auto write = [&] {
    const Particles& P = sim.particles();
    const double t = sim.time();
    for (std::size_t i = 0; i < P.size(); ++i)
      pf << t << ',' << P.id[i] << ',' << P.x[i].x << ',' << P.x[i].y << ',' << P.x[i].z << ','
         << P.v[i].x << ',' << P.v[i].y << ',' << P.v[i].z << ',' << P.w[i].x << ','
         << P.w[i].y << ',' << P.w[i].z << '\n';
    if (run.write_contacts)
      for (const ContactRecord& c : sim.contacts()) {
        cf << t << ',' << P.id[c.i] << ',';
        if (c.j >= 0) cf << P.id[c.j];
        else cf << sim.walls()[c.wall].name;
        cf << ',' << c.overlap << ',' << c.f_normal << ',' << c.f_tangential << '\n';
      }
    for (std::size_t k = 0; k < sim.walls().size(); ++k) {
      const WallLoad& l = sim.wall_load(static_cast<int>(k));
      bf << t << ',' << sim.walls()[k].name << ',' << l.force.x << ',' << l.force.y << ','
         << l.force.z << ',' << l.torque.x << ',' << l.torque.y << ',' << l.torque.z << '\n';
    }
  };
  const double dt = sim.time_step();
  const long total = static_cast<long>(std::ceil(run.duration / dt - 1e-9));
  const long every = std::max(1L, static_cast<long>(std::llround(run.output_interval / dt)));
  sim.prepare();
  write();
  long done = 0;
  int last_pct = -1;
  while (done < total) {
    sim.step();
    ++done;
    if (done % every == 0) write();
    if (progress) {
      const int pct = static_cast<int>(100 * done / total);
      if (pct != last_pct) {
        std::fprintf(stderr, "\rscene: %3d%% (step %ld of %ld)", pct, done, total);
        last_pct = pct;
      }
    }
  }
  if (progress) std::fprintf(stderr, "\n");
}

}  // namespace ft4dem::dem
