#include "ft4/shear.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include <boost/math/distributions/students_t.hpp>

#include "core/trace_phase.hpp"
#include "dem/geometry/stl.hpp"
#include "ft4/piston.hpp"
#include "ft4/state_io.hpp"

namespace ft4dem::ft4 {

namespace {
constexpr double SAMPLE = 1e-3;  ///< s: samples of the normal and shear stress

double mean_of_last(const std::vector<double>& v, std::size_t n, std::size_t skip = 0) {
  double s = 0.0;
  for (std::size_t k = v.size() - skip - n; k < v.size() - skip; ++k) s += v[k];
  return s / static_cast<double>(n);
}

/// Appends the quad (a, b, c, d), counter-clockwise seen from outside, as two triangles.
void quad(dem::TriangleMesh& m, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const int i = static_cast<int>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), {a, b, c, d});
  m.triangles.push_back({i, i + 1, i + 2});
  m.triangles.push_back({i, i + 2, i + 3});
}
}  // namespace

dem::TriangleMesh make_shear_head(double diameter, int vanes, double h, double t) {
  dem::TriangleMesh m;
  const double r = 0.5 * diameter, r0 = 0.2 * r;
  // The plate's lower face: a fan of 72 triangles at z = h, facing down.
  constexpr int SEGMENTS = 72;
  const int centre = 0;
  m.vertices.push_back({0.0, 0.0, h});
  for (int k = 0; k < SEGMENTS; ++k) {
    const double a = 2.0 * M_PI * k / SEGMENTS;
    m.vertices.push_back({r * std::cos(a), r * std::sin(a), h});
  }
  for (int k = 0; k < SEGMENTS; ++k)
    m.triangles.push_back({centre, 1 + (k + 1) % SEGMENTS, 1 + k});  // clockwise from above
  // The vanes: radial boxes from r0 to r, thickness t, from z = 0 to the plate.
  for (int v = 0; v < vanes; ++v) {
    const double a = 2.0 * M_PI * v / vanes;
    const Vec3 e{std::cos(a), std::sin(a), 0.0}, n{-std::sin(a), std::cos(a), 0.0};
    auto p = [&](double rad, double side, double z) {
      const Vec3 q = e * rad + n * (0.5 * t * side);
      return Vec3{q.x, q.y, z};
    };
    quad(m, p(r0, 1, 0), p(r, 1, 0), p(r, 1, h), p(r0, 1, h));      // +n face
    quad(m, p(r, -1, 0), p(r0, -1, 0), p(r0, -1, h), p(r, -1, h));  // -n face
    quad(m, p(r0, -1, 0), p(r, -1, 0), p(r, 1, 0), p(r0, 1, 0));    // lower edge
    quad(m, p(r, -1, 0), p(r, -1, h), p(r, 1, h), p(r, 1, 0));      // outer end
    quad(m, p(r0, -1, 0), p(r0, 1, 0), p(r0, 1, h), p(r0, -1, h));  // inner end
  }
  return m;
}

dem::TriangleMesh shear_head_mesh(const Ft4Config& c) {
  const ShearParams& q = c.shear;
  if (!q.head_stl.empty()) {
    dem::MeshTransform tr;
    tr.scale = q.head_stl_scale;
    return dem::read_stl(c.resolve_path(q.head_stl), tr);
  }
  if (c.protocol_method == "shear_cell")
    return make_shear_head(q.head_diameter, q.vanes, q.vane_height, q.vane_thickness);
  return {};  // wall friction: the flat disc
}

double ShearGroup::radius(const Ft4Config& c) const { return 0.5 * c.shear.head_diameter; }
double ShearGroup::area(const Ft4Config& c) const {
  const double r = radius(c);
  return M_PI * r * r;
}

void ShearGroup::add_head(const Ft4Config& c, dem::Simulation& sim, const RunState& st,
                          double force) const {
  const ShearParams& q = c.shear;
  sim.add_wall(pressing_wall({"shear_head", sim.material_index(c.head_material()), &mesh, zmin,
                              radius(c), st.bed.top + q.clearance, force, q.max_speed, q.band,
                              0.0, std::max(c.diameter_max, 1e-4)}));
}

ShearStep::ShearStep(const Ft4Config& c, int index, Kind kind, double stress,
                     std::shared_ptr<const ShearGroup> group)
    : config_(c), index_(index), kind_(kind), stress_set_(stress), group_(std::move(group)) {}

std::string ShearStep::name() const {
  char s[48];
  if (kind_ == Kind::preshear && stress_set_ == config_.shear.preshear_stress)
    return std::string(kPreshearPhase) + std::to_string(index_ + 1);
  std::snprintf(s, sizeof s, "%gPa", stress_set_);
  return std::string(kShearPhase) + s;
}

double ShearStep::planned_time() const {
  return config_.shear.load_time_max + config_.shear.rotation_max / config_.shear.spin;
}

void ShearStep::start(RunContext& ctx) {
  t_begin_ = ctx.state.step_begin;
  t_spin_ = -1.0;
  acc_f_ = acc_t_ = sample_f_ = sample_t_ = 0.0;
  acc_n_ = sample_n_ = 0;
  sigma_.clear();
  tau_.clear();
  load_sigma_.clear();
  peak_ = result_tau_ = result_sigma_ = rotation_ = height_ = 0.0;
  steady_ = failed_ = false;
  const double force = stress_set_ * group_->area(config_);
  if (index_ == 0) {
    group_->add_head(config_, ctx.sim, ctx.state, force);
    ctx.sim.prepare();
  }
  dem::Wall& w = ctx.sim.wall(ctx.sim.wall_index("shear_head"));
  w.control.target_force = force;
  w.control.spin = 0.0;
}

void ShearStep::restore(RunContext& ctx) {
  if (group_->blade) group_->blade->add_blade(config_, ctx.sim, ctx.state);
  group_->add_head(config_, ctx.sim, ctx.state, stress_set_ * group_->area(config_));
}

bool ShearStep::advance(RunContext& ctx) {
  dem::Simulation& sim = ctx.sim;
  RunState& st = ctx.state;
  const ShearParams& q = config_.shear;
  const double dt = sim.time_step();
  const int hw = sim.wall_index("shear_head");
  const double area = group_->area(config_), r = group_->radius(config_);
  const double tau_per_torque = 3.0 / (2.0 * M_PI * r * r * r);
  const long per_sample = std::max(1L, static_cast<long>(std::llround(SAMPLE / dt)));
  const std::size_t n = static_cast<std::size_t>(std::llround(q.window / SAMPLE));
  bool done = false;
  for (;;) {
    sim.step();
    const dem::WallLoad& load = sim.wall_load(hw);
    const double f = load.force.z, t = -load.torque.z;  // the bed resists the (positive) spin
    acc_f_ += f;
    acc_t_ += t;
    ++acc_n_;
    sample_f_ += f;
    sample_t_ += t;
    if (++sample_n_ == per_sample) {
      const double sigma = sample_f_ / sample_n_ / area, tau = sample_t_ / sample_n_ * tau_per_torque;
      sample_f_ = sample_t_ = 0.0;
      sample_n_ = 0;
      const double now = sim.time();
      if (t_spin_ < 0.0) {
        load_sigma_.push_back(sigma);
        const double hold = now - t_begin_;
        const bool loaded = load_sigma_.size() >= n && hold + 1e-12 >= q.load_time &&
                            std::fabs(mean_of_last(load_sigma_, n) - stress_set_) <=
                                q.stress_tolerance * stress_set_;
        if (loaded || hold + 0.5 * dt >= q.load_time_max) {
          t_spin_ = now;
          sim.wall(hw).control.spin = q.spin;
        }
      } else {
        sigma_.push_back(sigma);
        tau_.push_back(tau);
        rotation_ = q.spin * (now - t_spin_);
        if (tau_.size() >= 2 * n) {
          const double m1 = mean_of_last(tau_, n), m0 = mean_of_last(tau_, n, n);
          peak_ = std::max(peak_, m1);
          result_sigma_ = mean_of_last(sigma_, n);
          const double min_rotation =
              kind_ == Kind::preshear ? q.preshear_rotation_min : q.rotation_min;
          if (rotation_ + 1e-12 >= min_rotation) {
            steady_ = std::fabs(m1 - m0) <= q.steady_tolerance * std::fabs(m1);
            failed_ = kind_ == Kind::shear && m1 < (1.0 - q.failure_drop) * peak_;
            if (kind_ == Kind::preshear && steady_) result_tau_ = m1, done = true;
            if (kind_ == Kind::shear && (failed_ || steady_)) result_tau_ = peak_, done = true;
          }
          if (!done && rotation_ + 1e-12 >= q.rotation_max) {
            result_tau_ = kind_ == Kind::preshear ? m1 : peak_;
            done = true;
          }
        }
      }
    }
    if (done || sim.time() + 0.5 * dt >= st.next_trace) {
      const dem::Wall& w = sim.walls()[hw];
      height_ = w.origin.z + group_->zmin;
      ctx.trace << sim.time() << ',' << name() << ',' << height_ << ',' << acc_f_ / acc_n_ << ','
                << acc_t_ / acc_n_ << ',' << rotation_ << '\n';
      acc_f_ = acc_t_ = 0.0;
      acc_n_ = 0;
      st.next_trace += config_.trace_interval;
      ctx.write_vtk();
      if (!done) return false;
    }
    if (done) break;
  }
  sim.wall(hw).control.spin = 0.0;
  st.next_trace = sim.time() + config_.trace_interval;
  st.step_begin = sim.time();
  return true;
}

double ShearStep::fraction(const RunContext& ctx) const {
  return std::min(1.0, (ctx.sim.time() - t_begin_) / planned_time());
}

void ShearStep::save(std::ostream& os) const {
  put(os, t_begin_); put(os, t_spin_); put(os, acc_f_); put(os, acc_t_); put(os, acc_n_);
  put(os, sample_f_); put(os, sample_t_); put(os, sample_n_);
  put_doubles(os, sigma_); put_doubles(os, tau_); put_doubles(os, load_sigma_);
  put(os, peak_); put(os, result_tau_); put(os, result_sigma_); put(os, rotation_);
  put(os, height_); put(os, steady_); put(os, failed_);
}

void ShearStep::load(std::istream& is) {
  get(is, t_begin_); get(is, t_spin_); get(is, acc_f_); get(is, acc_t_); get(is, acc_n_);
  get(is, sample_f_); get(is, sample_t_); get(is, sample_n_);
  get_doubles(is, sigma_); get_doubles(is, tau_); get_doubles(is, load_sigma_);
  if (sigma_.size() != tau_.size())
    throw InputError("the shear step's samples of normal and shear stress differ in number");
  get(is, peak_); get(is, result_tau_); get(is, result_sigma_); get(is, rotation_);
  get(is, height_); get(is, steady_); get(is, failed_);
}

StepRecord ShearStep::result() const {
  StepRecord r;
  r.name = name();
  r.kind = "shear";
  r.converged = kind_ == Kind::preshear ? steady_ : (failed_ || steady_);
  r.shear = {kind_ == Kind::preshear ? "preshear" : "shear", stress_set_, result_sigma_,
             result_tau_, peak_, rotation_, height_, steady_, failed_};
  return r;
}

YieldLocus yield_locus(const std::vector<StepRecord>& records) {
  YieldLocus y;
  std::vector<double> x, t;
  int np = 0;
  for (const StepRecord& r : records) {
    if (r.kind != "shear") continue;
    if (r.shear.kind == "preshear") {
      y.preshear_sigma += r.shear.sigma;
      y.preshear_tau += r.shear.tau;
      ++np;
    } else {
      x.push_back(r.shear.sigma);
      t.push_back(r.shear.tau);
    }
  }
  if (np) {
    y.preshear_sigma /= np;
    y.preshear_tau /= np;
  }
  y.points = static_cast<int>(x.size());
  if (x.size() < 2) return y;
  const double nx = static_cast<double>(x.size());
  double mx = 0, mt = 0;
  for (std::size_t k = 0; k < x.size(); ++k) mx += x[k] / nx, mt += t[k] / nx;
  double sxx = 0, sxt = 0, stt = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxx += (x[k] - mx) * (x[k] - mx);
    sxt += (x[k] - mx) * (t[k] - mt);
    stt += (t[k] - mt) * (t[k] - mt);
  }
  if (!(sxx > 0.0)) return y;
  y.slope = sxt / sxx;
  y.cohesion = mt - y.slope * mx;
  double sse = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double e = t[k] - (y.cohesion + y.slope * x[k]);
    sse += e * e;
  }
  y.r2 = stt > 0 ? 1.0 - sse / stt : 1.0;
  if (x.size() > 2) {
    const double s2 = sse / (nx - 2.0);
    const double se_c = std::sqrt(s2 * (1.0 / nx + mx * mx / sxx));
    const boost::math::students_t dist(nx - 2.0);
    y.cohesion_ci95 = boost::math::quantile(boost::math::complement(dist, 0.025)) * se_c;
  }
  const double phi = std::atan(y.slope);
  y.phi_deg = phi * 180.0 / M_PI;
  // Unconfined yield strength: the Mohr circle through the origin tangent to the locus.
  y.uys = 2.0 * y.cohesion * (1.0 + std::sin(phi)) / std::cos(phi);
  // Major principal stress: the circle through the pre-shear point tangent to the locus:
  // centre p, radius R = c cos(phi) + p sin(phi), (sigma_pre - p)^2 + tau_pre^2 = R^2.
  if (np) {
    const double s = std::sin(phi), cc = y.cohesion * std::cos(phi);
    const double a = 1.0 - s * s, b = -2.0 * y.preshear_sigma - 2.0 * cc * s;
    const double k = y.preshear_sigma * y.preshear_sigma + y.preshear_tau * y.preshear_tau - cc * cc;
    const double disc = b * b - 4.0 * a * k;
    if (disc >= 0.0 && a > 0.0) {
      // Of the two circles, the one that touches the locus left of the pre-shear point (the
      // locus ends at the pre-shear point): the smaller root.
      const double p = (-b - std::sqrt(disc)) / (2.0 * a);
      y.mps = p + cc + p * s;
    } else {
      // The pre-shear point lies above the fitted locus (scatter): the circle tangent at the
      // pre-shear point to a line of the locus's slope through it.
      const double p = y.preshear_sigma + y.preshear_tau * y.slope;
      y.mps = p + y.preshear_tau / std::cos(phi);
      y.mps_through_tangent = true;
    }
  }
  if (y.uys > 0.0 && y.mps > 0.0) y.ffc = y.mps / y.uys;
  return y;
}

}  // namespace ft4dem::ft4
