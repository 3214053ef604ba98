#pragma once
/// Contact kernels: pure functions of their inputs (no hidden state, no allocation), shared by
/// every partner type (particle, wall, mesh triangle) and written so a CUDA port can reuse them.
/// Units SI. Sign convention: `normal` points from partner j to particle i; forces are on i.
#include <algorithm>
#include <cmath>

#include "core/vec3.hpp"
#include "dem/material.hpp"

namespace ft4dem::dem::kernels {

/// sqrt(5/6) * 2, the factor of the Hertz-Mindlin damping term (Tsuji; LIGGGHTS hertz).
inline constexpr double DAMPING_FACTOR = 1.8257418583505538;  // 2 sqrt(5/6)

/// What the contact geometry gives a kernel.
struct ContactState {
  Vec3 normal;           ///< unit, from j to i
  double overlap;        ///< delta, m (> 0)
  double r_eff;          ///< R*, m (R for a wall)
  double m_eff;          ///< m*, kg (m for a wall)
  double i_eff;          ///< I* = I_i I_j / (I_i + I_j), kg m2 (I_i for a wall): rolling stop limit
  double cohesion_radius;  ///< A = 2 pi delta * cohesion_radius: 2R* particle-particle, R wall
  Vec3 v_rel;            ///< velocity of i relative to j at the contact point, m/s
  Vec3 w_rel;            ///< angular velocity of i minus that of j, rad/s
  double dt;             ///< s
};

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
inline NormalResult hertz_normal(const PairParams& p, const ContactState& c, bool clamp) {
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
};

/// Mindlin no-slip tangential spring on the accumulated displacement `shear` (history, m),
/// with damping, capped by mu_s |F_n| (Eq. 2). As LIGGGHTS 3.8: the stored displacement is
/// projected onto the current tangent plane each step; the cap is tested against the elastic
/// spring force only; while sliding the spring is truncated to the cap and damping is dropped.
inline TangentialResult mindlin_tangential(const PairParams& p, const ContactState& c,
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
      return {shear * (-k_t), true};
    }
    return {Vec3{}, true};
  }
  return {shear * (-k_t) - v_t * gamma_t, false};
}

/// Constant directional torque (Eq. 3, LIGGGHTS `cdt`): T = -mu_r k_n delta R* w_rel/|w_rel|,
/// with the elastic normal force. With `stop_limit`, the torque is limited to the one that
/// stops the relative rotation within one step (I* |w_rel| / dt), so that a sphere at rest
/// does not jitter as the direction flips; LIGGGHTS has no such limit.
inline Vec3 rolling_cdt(const PairParams& p, const ContactState& c, double f_elastic,
                        bool stop_limit) {
  const double w = norm(c.w_rel);
  if (w <= 0.0 || p.mu_r <= 0.0) return {};
  double t = p.mu_r * std::fabs(f_elastic) * c.r_eff;
  if (stop_limit) t = std::min(t, c.i_eff * w / c.dt);
  return c.w_rel * (-t / w);
}

/// Elastic-plastic spring-dashpot rolling resistance (LIGGGHTS `epsd2` form): an elastic
/// rolling spring k_r = 2.25 k_n mu_r^2 R*^2 on the accumulated relative rolling rotation,
/// capped at mu_r R* |F_n| (plastic). `torque` is the stored spring torque (history, N m),
/// kept in the tangent plane. No rolling damping (epsd2).
inline Vec3 rolling_epsd(const PairParams& p, const ContactState& c, double k_n,
                         double f_normal, Vec3& torque) {
  if (p.mu_r <= 0.0) return {};
  const Vec3 w_roll = c.w_rel - c.normal * dot(c.w_rel, c.normal);
  torque -= c.normal * dot(torque, c.normal);
  const double k_r = 2.25 * k_n * p.mu_r * p.mu_r * c.r_eff * c.r_eff;
  torque -= w_roll * (k_r * c.dt);
  const double t_max = p.mu_r * c.r_eff * std::fabs(f_normal);
  const double t = norm(torque);
  if (t > t_max && t > 0.0) torque *= t_max / t;
  return torque;
}

/// Simplified JKR cohesion (Eqs. 4-5, LIGGGHTS `sjkr2`): F = -k A along the normal (attractive),
/// A = 2 pi delta * cohesion_radius (2R* particle-particle, R particle-wall). Returns the signed
/// normal force, N (negative = attractive).
inline double cohesion_sjkr(const PairParams& p, const ContactState& c) {
  return -p.cohesion * 2.0 * M_PI * c.overlap * c.cohesion_radius;
}

}  // namespace ft4dem::dem::kernels
