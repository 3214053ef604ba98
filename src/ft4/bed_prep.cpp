#include "ft4/bed_prep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "dem/state_file.hpp"
#include "ft4/bed.hpp"
#include "ft4/blade_traverse.hpp"
#include "ft4/state_io.hpp"
#include "io/vtk.hpp"

namespace ft4dem::ft4 {

namespace fs = std::filesystem;
using dem::Simulation;
using dem::Wall;
using dem::WallType;

namespace {

double wall_height(const Ft4Config& c, double fill_top) {
  return std::max(c.vessel_height, fill_top + 0.005);
}

/// Insertion lattice: sites inside the vessel in two alternating layers (the second shifted by
/// half a spacing, so spheres fall into the gaps below).
struct Lattice {
  double spacing = 0.0, jitter = 0.0, rmax = 0.0;
  std::vector<Vec3> layers[2];
  double z_of_layer(long k) const { return rmax + jitter + k * spacing; }
};

Lattice make_lattice(const Ft4Config& c) {
  Lattice l;
  const double rv = 0.5 * c.vessel_diameter;
  l.rmax = 0.5 * c.diameter_max;
  l.spacing = 2.0 * l.rmax * 1.1;
  l.jitter = 0.09 * l.rmax;  // keeps neighbours apart: the gap is 0.2 rmax
  const double reach = rv - l.rmax - l.jitter - 1e-6;
  const int nside = static_cast<int>(std::floor(reach / l.spacing)) + 1;
  for (int k = 0; k < 2; ++k) {
    const double shift = k ? 0.5 * l.spacing : 0.0;
    for (int ix = -nside; ix <= nside; ++ix)
      for (int iy = -nside; iy <= nside; ++iy) {
        const double x = ix * l.spacing + shift, y = iy * l.spacing + shift;
        if (x * x + y * y <= reach * reach) l.layers[k].push_back({x, y, 0.0});
      }
    if (l.layers[k].empty())
      throw InputError(c.file + ": bed.diameter: particles do not fit in the vessel");
  }
  return l;
}

}  // namespace

Simulation make_vessel_simulation(const Ft4Config& c, double fill_top, int threads) {
  dem::SimulationOptions opt = c.sim;
  opt.threads = threads;
  const double rv = 0.5 * c.vessel_diameter;
  const double margin = 2.0 * c.diameter_max + 0.002;
  opt.domain_lo = {-rv - margin, -rv - margin, -margin};
  opt.domain_hi = {rv + margin, rv + margin, wall_height(c, fill_top) + 0.05};
  Simulation sim(opt);
  for (const auto& m : c.materials) sim.add_material(m);
  for (const auto& e : c.interactions)
    sim.set_interaction(sim.material_index(e.a), sim.material_index(e.b), e.params);
  sim.set_gravity(c.gravity);
  const int vessel = sim.material_index(c.vessel_material);
  Wall base;
  base.name = "vessel_base";
  base.type = WallType::disc;
  base.material = vessel;
  base.point = {0.0, 0.0, 0.0};
  base.normal = {0.0, 0.0, 1.0};
  base.radius = rv;
  sim.add_wall(base);
  Wall side;
  side.name = "vessel_wall";
  side.type = WallType::cylinder;
  side.material = vessel;
  side.point = {0.0, 0.0, 0.0};
  side.normal = {0.0, 0.0, 1.0};
  side.radius = rv;
  side.z_lo = 0.0;
  side.z_hi = wall_height(c, fill_top);
  sim.add_wall(side);
  return sim;
}

void fill_bed(const Ft4Config& c, Simulation& sim, long count) {
  Rng rng(static_cast<std::uint64_t>(c.seed));
  const Lattice l = make_lattice(c);
  const int m = sim.material_index(c.bed_material);
  long placed = 0;
  for (long k = 0; placed < count; ++k) {
    std::vector<Vec3> sites = l.layers[k % 2];
    for (std::size_t a = sites.size(); a > 1; --a)
      std::swap(sites[a - 1], sites[static_cast<std::size_t>(rng.uniform() * a)]);
    const double z = l.z_of_layer(k);
    for (const Vec3& s : sites) {
      if (placed == count) break;
      const double r = 0.5 * (c.diameter_min + (c.diameter_max - c.diameter_min) * rng.uniform());
      const Vec3 x{s.x + l.jitter * (2.0 * rng.uniform() - 1.0),
                   s.y + l.jitter * (2.0 * rng.uniform() - 1.0),
                   z + l.jitter * (2.0 * rng.uniform() - 1.0)};
      const Vec3 v{0.1 * (2.0 * rng.uniform() - 1.0), 0.1 * (2.0 * rng.uniform() - 1.0),
                   -0.1 * rng.uniform()};
      sim.add_particle(m, r, x, v);
      ++placed;
    }
  }
}

long particles_for(const Ft4Config& c) {
  return c.count > 0 ? c.count : static_cast<long>(std::ceil(particle_estimate(c)));
}

double particle_estimate(const Ft4Config& c) {
  if (c.count > 0) return static_cast<double>(c.count);
  const double rv = 0.5 * c.vessel_diameter;
  // Mean sphere volume for diameters uniform in [d_min, d_max]: E[d^3] pi / 6.
  const double a = c.diameter_min, b = c.diameter_max;
  const double d3 = a == b ? a * a * a : (std::pow(b, 4) - std::pow(a, 4)) / (4.0 * (b - a));
  const double v = M_PI / 6.0 * d3;
  return M_PI * rv * rv * c.target_height * c.solid_fraction_estimate / v;
}

double fill_top_for(const Ft4Config& c, long count) {
  const Lattice l = make_lattice(c);
  long placed = 0, k = 0;
  for (; placed < count; ++k) placed += static_cast<long>(l.layers[k % 2].size());
  return l.z_of_layer(k - 1) + l.rmax + l.jitter;
}

void split_bed(const Ft4Config& c, Simulation& sim) {
  if (!c.splits()) return;
  const auto& P = sim.particles();
  std::vector<bool> keep(P.size());
  for (std::size_t i = 0; i < P.size(); ++i) keep[i] = P.x[i].z <= c.split_height;
  sim.remove_particles(keep);
}

BedInfo measure_bed(const Ft4Config& c, const Simulation& sim) {
  const auto& P = sim.particles();
  BedInfo b;
  for (std::size_t i = 0; i < P.size(); ++i) {
    b.mass += P.mass[i];
    b.top = std::max(b.top, P.x[i].z + P.radius[i]);
  }
  b.height = c.splits() ? std::min(c.split_height, b.top) : b.top;
  return b;
}

void save_bed(const Ft4Config& c, Simulation& sim, const BedInfo& bed) {
  if (c.bed_save.empty()) return;
  if (fs::path(c.bed_save).extension() == ".csv") {
    io::write_file_atomic(c.resolve_path(c.bed_save), io::particle_table_csv(bed_table(sim)));
    return;
  }
  save_bed_state(c.resolve_path(c.bed_save), sim, bed.height, bed.mass, bed.top);
}

bool loads_table(const Ft4Config& c) {
  return !c.bed_load.empty() && io::is_particle_table(c.resolve_path(c.bed_load));
}

BedInfo load_bed(const Ft4Config& c, Simulation& sim, long& inserted) {
  BedInfo bed;
  if (loads_table(c)) {
    // A particle table from ft4dem or another code: straight to the test, no contact history.
    const io::ParticleTable table = io::read_particle_table(c.resolve_path(c.bed_load));
    check_bed_table(c, table);
    add_bed_table(c, table, sim);
    sim.set_time_step(c.time_step > 0.0 ? c.time_step
                                        : sim.rayleigh_time_step(c.time_step_fraction));
    split_bed(c, sim);
    if (sim.particles().size() == 0)
      throw InputError(c.file + ": bed.split_height: no sphere of " + table.source +
                       " lies below it");
    bed = measure_bed(c, sim);
    inserted = static_cast<long>(table.size());
    return bed;
  }
  const fs::path p = c.resolve_path(c.bed_load);
  if (!fs::exists(p)) throw InputError(c.file + ": bed.load: cannot open \"" + p.string() + "\"");
  load_bed_state(p.string(), sim, bed.height, bed.mass, bed.top);
  inserted = static_cast<long>(sim.particles().size());
  return bed;
}

// --- SettleStep

double SettleStep::planned_time() const { return config_.settle_time_max; }

void SettleStep::start(RunContext& ctx) {
  settle_start_ = ctx.sim.time();
  settled_ = true;
  ctx.sim.prepare();
}

bool SettleStep::advance(RunContext& ctx) {
  Simulation& sim = ctx.sim;
  const Ft4Config& c = config_;
  const double dt = sim.time_step();
  if (threshold_ < 0.0) {
    double mass = 0.0;
    for (double m : sim.particles().mass) mass += m;
    threshold_ = 0.5 * mass * c.settle_speed * c.settle_speed;
  }
  const long check_every = std::max(1L, static_cast<long>(std::llround(1e-3 / dt)));
  bool done = false;
  for (;;) {
    sim.step();
    ctx.write_vtk();
    const double ts = sim.time() - settle_start_;
    if (sim.step_count() % check_every == 0) {
      last_ke_ = sim.kinetic_energy();
      if (ts >= c.settle_time_min && last_ke_ < threshold_) {
        done = true;
      } else if (ts >= c.settle_time_max) {
        settled_ = false;
        done = true;
      }
      break;
    }
  }
  if (!done) return false;
  if (split_) {
    // Split at the bed height, as the FT4's split vessel does.
    split_bed(c, sim);
    ctx.state.bed = measure_bed(c, sim);
    if (sim.particles().size() == 0)
      throw InputError(c.file + ": bed: no particles left below the split height");
    save_bed(c, sim, ctx.state.bed);
  } else {
    ctx.state.bed = measure_bed(c, sim);
    ctx.state.bed.height = ctx.state.bed.top;  // split later (SplitStep)
  }
  ctx.state.step_begin = sim.time();
  return true;
}

double SettleStep::fraction(const RunContext& ctx) const {
  return (ctx.sim.time() - settle_start_) / config_.settle_time_max;
}

std::string SettleStep::label(const RunContext&) const {
  char label[64];
  std::snprintf(label, sizeof label, "settling KE %.1e J", last_ke_);
  return label;
}

void SettleStep::save(std::ostream& os) const {
  put(os, settle_start_);
  put(os, settled_);
}

void SettleStep::load(std::istream& is) {
  get(is, settle_start_);
  get(is, settled_);
}

StepRecord SettleStep::result() const {
  StepRecord r;
  r.name = name();
  r.kind = "settle";
  r.converged = settled_;
  return r;
}

// --- SplitStep

void SplitStep::start(RunContext& ctx) {
  Simulation& sim = ctx.sim;
  split_bed(config_, sim);
  ctx.state.bed = measure_bed(config_, sim);
  if (sim.particles().size() == 0)
    throw InputError(config_.file + ": bed: no particles left below the split height");
  save_bed(config_, sim, ctx.state.bed);
  sim.prepare();
}

void SplitStep::restore(RunContext& ctx) {
  if (blade_) blade_->add_blade(config_, ctx.sim, ctx.state);
}

bool SplitStep::advance(RunContext& ctx) {
  ctx.state.step_begin = ctx.sim.time();
  return true;
}

StepRecord SplitStep::result() const {
  StepRecord r;
  r.name = name();
  r.kind = "split";
  return r;
}

dem::Simulation load_prepared_bed(const Ft4Config& config, const std::string& bed_file,
                                  int threads, double& bed_top) {
  Ft4Config c = config;
  c.bed_load = bed_file;
  Simulation sim = make_vessel_simulation(c, fill_top_for(c, particles_for(c)), threads);
  long inserted = 0;
  bed_top = load_bed(c, sim, inserted).top;
  return sim;
}

}  // namespace ft4dem::ft4
