#pragma once
/// Contact kernels: pure functions of their inputs (no hidden state, no allocation), shared by
/// every partner type (particle, wall, mesh triangle) and written so a CUDA port can reuse them.
/// Units SI. Sign convention: `normal` points from partner j to particle i; forces are on i.
/// pair_lanes.hpp holds a lane form of hertz_normal, mindlin_tangential, rolling_cdt and
/// cohesion_sjkr, operation for operation: a change here must be made there too
/// (tests/physics/lanes_test.cpp fails until both give the same bits).
#include <algorithm>
#include <cmath>

#include "core/vec3.hpp"
#include "dem/contact/contact_state.hpp"
#include "dem/material.hpp"

namespace ft4dem::dem::kernels {

/// sqrt(5/6) * 2, the factor of the Hertz-Mindlin damping term (Tsuji; LIGGGHTS hertz).
inline constexpr double DAMPING_FACTOR = 1.8257418583505538;  // 2 sqrt(5/6)

struct NormalResult {
  double f_elastic;  ///< k_n delta, N (the CDT torque uses this, as LIGGGHTS)
  double f_total;    ///< elastic + damping (+ clamp), N, along +normal
  double k_n;        ///< 4/3 Y* sqrt(R* delta), N/m
  double s_n;        ///< 2 Y* sqrt(R* delta), N/m
};

/// Hertz normal force with viscous damping (Eq. 1; SPEC Physics):
/// F_n = 4/3 Y* sqrt(R* d) d - 2 sqrt(5/6) beta sqrt(S_n m*) v_n, S_n = 2 Y* sqrt(R* d).
/// Without the clamp the damped force may turn slightly attractive at the end of a contact,
/// as in LIGGGHTS (rebound ratio = e exactly); `clamp` limits the total at zero.
FT4DEM_KERNEL NormalResult hertz_normal(const PairParams& p, const ContactState& c, bool clamp) {
  const double sqrt_rd = std::sqrt(c.r_eff * c.overlap);
  const double k_n = 4.0 / 3.0 * p.y_eff * sqrt_rd;
  const double s_n = 2.0 * p.y_eff * sqrt_rd;
  const double gamma_n = -DAMPING_FACTOR * p.beta * std::sqrt(s_n * c.m_eff);
  const double v_n = dot(c.v_rel, c.normal);
  const double f_elastic = k_n * c.overlap;
  double f = f_elastic - gamma_n * v_n;
  if (clamp && f < 0.0) f = 0.0;
  return {f_elastic, f, k_n, s_n};
}

struct TangentialResult {
  Vec3 force;    ///< on i, N (in the tangent plane)
  bool sliding;  ///< the Coulomb cap was reached
  double k_t;    ///< 8 G* sqrt(R* delta), N/m (the EPSD2 rolling spring uses it, as LIGGGHTS)
};

/// Mindlin no-slip tangential spring on the accumulated displacement `shear` (history, m),
/// with damping, capped by mu_s |F_n| (Eq. 2). As LIGGGHTS 3.8: the stored displacement is
/// projected onto the current tangent plane each step; the cap is tested against the elastic
/// spring force only; while sliding the spring is truncated to the cap and damping is dropped.
FT4DEM_KERNEL TangentialResult mindlin_tangential(const PairParams& p, const ContactState& c,
                                                  double f_normal, Vec3& shear) {
  const Vec3 v_t = c.v_rel - c.normal * dot(c.v_rel, c.normal);
  shear += v_t * c.dt;
  shear -= c.normal * dot(shear, c.normal);
  const double sqrt_rd = std::sqrt(c.r_eff * c.overlap);
  const double k_t = 8.0 * p.g_eff * sqrt_rd;  // also S_t
  const double gamma_t = -DAMPING_FACTOR * p.beta * std::sqrt(k_t * c.m_eff);
  const double f_spring = k_t * norm(shear);
  const double f_cap = p.mu_s * std::fabs(f_normal);
  if (f_spring > f_cap) {
    if (f_spring > 0.0) {
      shear *= f_cap / f_spring;
      return {shear * (-k_t), true, k_t};
    }
    return {Vec3{}, true, k_t};
  }
  return {shear * (-k_t) - v_t * gamma_t, false, k_t};
}

/// Constant directional torque (Eq. 3, LIGGGHTS `cdt`): T = -mu_r k_n delta R* w_rel/|w_rel|,
/// with the elastic normal force. With `stop_limit`, the torque is limited to the one that
/// stops the relative rotation within one step (I* |w_rel| / dt), so that a sphere at rest
/// does not jitter as the direction flips; LIGGGHTS has no such limit. Without
/// `torsion_torque`, the torque's component along the normal is then removed (T -= (T.n) n,
/// LIGGGHTS' default): rolling resistance resists rolling, not twisting. The direction is
/// normalised by the full |w_rel|, as LIGGGHTS does, so the projected torque is smaller than
/// mu_r k_n delta R* when w_rel has a normal component.
FT4DEM_KERNEL Vec3 rolling_cdt(const PairParams& p, const ContactState& c, double f_elastic,
                               bool stop_limit, bool torsion_torque) {
  const double w = norm(c.w_rel);
  if (w <= 0.0 || p.mu_r <= 0.0) return {};
  double t = p.mu_r * std::fabs(f_elastic) * c.r_eff;
  if (stop_limit) t = std::min(t, c.i_eff * w / c.dt);
  Vec3 torque = c.w_rel * (-t / w);
  if (!torsion_torque) torque -= c.normal * dot(torque, c.normal);
  return torque;
}

/// Elastic-plastic rolling spring (LIGGGHTS `epsd` and `epsd2`): the spring torque on i,
/// `spring` (history, N m), grows by -k_r w dt with w the relative rotation rate (its
/// tangential part unless `torsion_torque`) and is capped at mu_r R* |F_n| (plastic). The stored
/// torque is not rotated with the contact frame (as LIGGGHTS). With `dashpot` (epsd), while the
/// spring is below the cap a viscous torque -eta_r 2 sqrt(1.4 I_r k_r) w is added
/// (I_r = roll_inertia; eta_r = the pair's rolling_damping). Returns the torque on i, N m.
FT4DEM_KERNEL Vec3 rolling_spring(const PairParams& p, const ContactState& c, double k_r,
                                  double f_normal, bool torsion_torque, bool dashpot,
                                  Vec3& spring) {
  if (p.mu_r <= 0.0) return {};
  const Vec3 w = torsion_torque ? c.w_rel : c.w_rel - c.normal * dot(c.w_rel, c.normal);
  Vec3 torque = spring - w * (k_r * c.dt);
  const double t_max = p.mu_r * c.r_eff * std::fabs(f_normal);
  const double t = norm(torque);
  if (t > t_max) {
    torque *= t_max / t;
    spring = torque;
    return torque;
  }
  spring = torque;
  if (dashpot) torque -= w * (p.rolling_damping * 2.0 * std::sqrt(1.4 * c.roll_inertia * k_r));
  return torque;
}

/// Simplified JKR cohesion (Eqs. 4-5, LIGGGHTS `sjkr2`): F = -k A along the normal (attractive),
/// A = 2 pi delta * cohesion_radius (2R* particle-particle, R particle-wall). Returns the signed
/// normal force, N (negative = attractive).
FT4DEM_KERNEL double cohesion_sjkr(const PairParams& p, const ContactState& c) {
  return -p.cohesion * 2.0 * M_PI * c.overlap * c.cohesion_radius;
}

}  // namespace ft4dem::dem::kernels
