#include "ft4/piston.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "core/trace_phase.hpp"
#include "dem/geometry/stl.hpp"
#include "ft4/state_io.hpp"

namespace ft4dem::ft4 {

namespace {
constexpr double SAMPLE = 1e-3;  ///< s: the criterion's samples of the face height and stress
/// The bed's surface as the piston finds it: where the 1 ms mean stress first reaches this
/// fraction of the first set point.
constexpr double SURFACE_STRESS = 0.1;
}  // namespace

dem::TriangleMesh piston_mesh(const Ft4Config& c) {
  if (c.compression.piston_stl.empty()) return {};
  dem::MeshTransform tr;
  tr.scale = c.compression.piston_stl_scale;
  return dem::read_stl(c.resolve_path(c.compression.piston_stl), tr);
}

dem::Wall pressing_wall(const PressingWall& p) {
  dem::Wall w;
  w.name = p.name;
  w.material = p.material;
  if (!p.mesh || p.mesh->size() == 0) {
    w.type = dem::WallType::disc;
    w.point = {0.0, 0.0, 0.0};
    w.normal = {0.0, 0.0, -1.0};  // the face looks down at the bed
    w.radius = p.disc_radius;
    w.motion.origin0 = {0.0, 0.0, p.face_z};
  } else {
    w.type = dem::WallType::mesh;
    w.mesh = *p.mesh;
    w.grid = dem::MeshGrid(w.mesh, p.grid_cell);
    w.motion.origin0 = {0.0, 0.0, p.face_z - p.zmin};
  }
  w.motion.axis = {0.0, 0.0, 1.0};
  w.control.active = true;
  w.control.direction = {0.0, 0.0, -1.0};
  w.control.target_force = p.force;
  w.control.max_speed = p.max_speed;
  w.control.band = p.band;
  w.control.integral_time = p.integral_time;
  return w;
}

void PistonGroup::add_piston(const Ft4Config& c, dem::Simulation& sim, const RunState& st,
                             double force) const {
  const CompressionParams& q = c.compression;
  sim.add_wall(pressing_wall({"piston", sim.material_index(c.piston_material()), &mesh, zmin,
                              0.5 * c.vessel_diameter - q.piston_gap, st.bed.top + q.clearance,
                              force, q.max_speed, q.band, q.integral_time,
                              std::max(c.diameter_max, 1e-4)}));
}

double PistonGroup::face_height(const dem::Simulation& sim) const {
  return sim.walls()[sim.wall_index("piston")].origin.z + zmin;
}

PistonStep::PistonStep(const Ft4Config& c, int index, std::shared_ptr<const PistonGroup> group)
    : config_(c), index_(index), group_(std::move(group)) {}

std::string PistonStep::name() const {
  char s[48];
  std::snprintf(s, sizeof s, "%gPa", set_stress());
  return std::string(kPistonPhase) + s;
}

double PistonStep::planned_time() const { return config_.compression.hold_time_max; }

void PistonStep::start(RunContext& ctx) {
  RunState& st = ctx.state;
  t_begin_ = st.step_begin;
  h0_ = st.bed.height;
  work_ = peak_ = acc_f_ = sample_f_ = 0.0;
  acc_n_ = sample_n_ = 0;
  samples_z_.clear();
  samples_s_.clear();
  converged_ = false;
  stress_ = height_ = mean_overlap_ = hold_time_ = surface_ = creep_ = 0.0;
  contacts_ = 0;
  if (index_ == 0) {
    group_->add_piston(config_, ctx.sim, st, target_force());
    ctx.sim.prepare();
  } else {
    ctx.sim.wall(ctx.sim.wall_index("piston")).control.target_force = target_force();
  }
  z_prev_ = group_->face_height(ctx.sim);
}

void PistonStep::restore(RunContext& ctx) {
  if (group_->blade) group_->blade->add_blade(config_, ctx.sim, ctx.state);
  group_->add_piston(config_, ctx.sim, ctx.state, target_force());
}

bool PistonStep::held(double hold) {
  const CompressionParams& q = config_.compression;
  const std::size_t n = static_cast<std::size_t>(std::llround(q.window / SAMPLE));
  if (samples_z_.size() <= n) return false;
  const std::size_t last = samples_z_.size() - 1;
  double s = 0.0, z = 0.0;
  for (std::size_t k = last + 1 - n; k <= last; ++k) {
    s += samples_s_[k];
    z += samples_z_[k];
  }
  stress_ = s / n;
  height_ = z / n;
  creep_ = std::fabs(samples_z_[last] - samples_z_[last - n]) / (n * SAMPLE) / h0_;
  if (hold + 1e-12 < q.hold_time_min) return false;
  return creep_ < q.creep_rate &&
         std::fabs(stress_ - set_stress()) <= q.stress_tolerance * set_stress();
}

bool PistonStep::advance(RunContext& ctx) {
  dem::Simulation& sim = ctx.sim;
  RunState& st = ctx.state;
  const double dt = sim.time_step();
  const double area = PistonGroup::area(config_);
  const int pw = sim.wall_index("piston");
  const long per_sample = std::max(1L, static_cast<long>(std::llround(SAMPLE / dt)));
  bool done = false;
  for (;;) {
    sim.step();
    const double f = sim.wall_load(pw).force.z;  // the bed pushes the piston up
    const double z = group_->face_height(sim);
    work_ += f * (z_prev_ - z);
    z_prev_ = z;
    acc_f_ += f;
    ++acc_n_;
    sample_f_ += f;
    if (++sample_n_ == per_sample) {
      samples_z_.push_back(z);
      samples_s_.push_back(sample_f_ / sample_n_ / area);
      peak_ = std::max(peak_, samples_s_.back());
      if (surface_ == 0.0 && samples_s_.back() >= SURFACE_STRESS * config_.compression.stresses[0])
        surface_ = z;
      sample_f_ = 0.0;
      sample_n_ = 0;
      const double hold = sim.time() - t_begin_;
      converged_ = held(hold);
      done = converged_ || hold + 0.5 * dt >= config_.compression.hold_time_max;
    }
    if (done || sim.time() + 0.5 * dt >= st.next_trace) {
      const double t = sim.wall_load(pw).torque.z;
      ctx.trace << sim.time() << ',' << name() << ',' << z << ',' << acc_f_ / acc_n_ << ',' << t
                << ',' << work_ << '\n';
      acc_f_ = 0.0;
      acc_n_ = 0;
      st.next_trace += config_.trace_interval;
      ctx.write_vtk();
      if (!done) return false;
    }
    if (done) break;
  }
  double overlap = 0.0;
  long n = 0;
  for (const dem::ContactRecord& r : sim.contacts())
    if (r.j >= 0) {
      overlap += r.overlap;
      ++n;
    }
  mean_overlap_ = n ? overlap / n : 0.0;
  contacts_ = n;
  hold_time_ = sim.time() - t_begin_;
  st.next_trace = sim.time() + config_.trace_interval;
  st.step_begin = sim.time();
  return true;
}

double PistonStep::fraction(const RunContext& ctx) const {
  return (ctx.sim.time() - t_begin_) / config_.compression.hold_time_max;
}

std::string PistonStep::label(const RunContext& ctx) const {
  char s[64];
  const double a = PistonGroup::area(config_);
  std::snprintf(s, sizeof s, "%s at %.0f Pa", name().c_str(),
                ctx.sim.wall_load(ctx.sim.wall_index("piston")).force.z / a);
  return s;
}

void PistonStep::save(std::ostream& os) const {
  put(os, t_begin_); put(os, h0_); put(os, z_prev_); put(os, work_); put(os, peak_);
  put(os, acc_f_); put(os, acc_n_); put(os, sample_f_); put(os, sample_n_);
  put_doubles(os, samples_z_);
  put_doubles(os, samples_s_);
  put(os, converged_); put(os, stress_); put(os, height_); put(os, mean_overlap_);
  put(os, contacts_); put(os, hold_time_); put(os, surface_); put(os, creep_);
}

void PistonStep::load(std::istream& is) {
  get(is, t_begin_); get(is, h0_); get(is, z_prev_); get(is, work_); get(is, peak_);
  get(is, acc_f_); get(is, acc_n_); get(is, sample_f_); get(is, sample_n_);
  get_doubles(is, samples_z_);
  get_doubles(is, samples_s_);
  if (samples_z_.size() != samples_s_.size())
    throw InputError("the piston's samples of height and stress differ in number");
  get(is, converged_); get(is, stress_); get(is, height_); get(is, mean_overlap_);
  get(is, contacts_); get(is, hold_time_); get(is, surface_); get(is, creep_);
}

StepRecord PistonStep::result() const {
  StepRecord r;
  r.name = name();
  r.kind = "piston";
  r.converged = converged_;
  r.energy = work_;
  r.distance = h0_ - height_;
  r.piston = {set_stress(), stress_, peak_, height_, h0_,
              hold_time_, mean_overlap_, contacts_, surface_, creep_};
  return r;
}

}  // namespace ft4dem::ft4
