#pragma once
/// The contact law of W particle pairs at once (lanes.hpp; apply() also of W wall contacts,
/// wall_loop.hpp), for the laws whose slots have a lane form: normal `hertz`, tangential
/// `mindlin`, rolling `none` or `cdt`, cohesion `none` or `sjkr2` -- the FT4 decks' laws. Every
/// line is the scalar kernel's (kernels.hpp, contact_state.hpp, contact_law.hpp) with its
/// operations in the same order and its branches as selects, so each lane gives
/// ContactLaw::apply's bits (tests/physics/lanes_test.cpp); a change to a kernel must be made in
/// both, and that test fails until it is.
#include <type_traits>

#include "dem/contact/lanes.hpp"
#include "dem/contact/law_registry.hpp"

namespace ft4dem::dem::lanes {

/// Whether the pair loop may compute the pairs of `Law` in lanes.
template <class Law>
inline constexpr bool has_lanes =
    std::is_same_v<typename Law::NormalType, NormalHertz> &&
    std::is_same_v<typename Law::TangentialType, TangentialMindlin> &&
    (std::is_same_v<typename Law::RollingType, RollingNone> ||
     std::is_same_v<typename Law::RollingType, RollingCdt>) &&
    (std::is_same_v<typename Law::CohesionType, CohesionNone> ||
     std::is_same_v<typename Law::CohesionType, CohesionSjkr2>);

/// PairParams of the lanes (the fields these models read).
template <int W>
struct Params {
  Real<W> y_eff, g_eff, beta, mu_s, mu_r, cohesion;
  static Params of(const PairParams& p) {
    return {broadcast<W>(p.y_eff), broadcast<W>(p.g_eff), broadcast<W>(p.beta),
            broadcast<W>(p.mu_s),  broadcast<W>(p.mu_r),  broadcast<W>(p.cohesion)};
  }
  /// Lane l = f(l), a PairParams.
  template <class F>
  FT4DEM_LANE static Params of_lanes(F&& f) {
    return {lanes_of<W>([&](int l) { return f(l).y_eff; }),
            lanes_of<W>([&](int l) { return f(l).g_eff; }),
            lanes_of<W>([&](int l) { return f(l).beta; }),
            lanes_of<W>([&](int l) { return f(l).mu_s; }),
            lanes_of<W>([&](int l) { return f(l).mu_r; }),
            lanes_of<W>([&](int l) { return f(l).cohesion; })};
  }
};

/// kernels::ContactState of W particle pairs (the fields these models read).
template <int W>
struct State {
  V3<W> normal;
  Real<W> overlap, r_eff, m_eff, i_eff, cohesion_radius;
  V3<W> v_rel, w_rel;
  double dt;
};

/// The effective radius, mass and inertia of the lanes (PairEffective).
template <int W>
struct Effective {
  Real<W> r_eff, m_eff, i_eff;
};

/// make_contact_from<Partner::particle>() of the lanes: the state and the two lever arms.
template <int W>
struct Point {
  State<W> state;
  V3<W> arm_i, arm_j;
};
template <int W>
FT4DEM_LANE Point<W> make_pair_contact(const Effective<W>& e, const V3<W>& normal,
                                       Real<W> overlap, Real<W> r_i, Real<W> r_j,
                                       const V3<W>& v_i, const V3<W>& w_i, const V3<W>& v_j,
                                       const V3<W>& w_j, double dt) {
  Point<W> out;
  State<W>& c = out.state;
  c.normal = normal;
  c.overlap = overlap;
  c.r_eff = e.r_eff;
  c.m_eff = e.m_eff;
  c.i_eff = e.i_eff;
  c.cohesion_radius = 2.0 * c.r_eff;
  out.arm_i = normal * -(r_i - 0.5 * overlap);
  out.arm_j = normal * (r_j - 0.5 * overlap);
  c.v_rel = (v_i + cross(w_i, out.arm_i)) - (v_j + cross(w_j, out.arm_j));
  c.w_rel = w_i - w_j;
  c.dt = dt;
  return out;
}

/// ContactOutput of the lanes.
template <int W>
struct Output {
  V3<W> force, torque;
  Real<W> f_normal, f_tangential2;
};

/// ContactLaw<...>::apply() of the lanes; `shear` is the lanes' tangential history.
template <int W, class Law>
FT4DEM_LANE Output<W> apply(const Law& law, const Params<W>& p, const State<W>& c, V3<W>& shear) {
  static_assert(has_lanes<Law>);
  using R = Real<W>;
  using V = V3<W>;
  const R zero = broadcast<W>(0.0);
  // normal: kernels::hertz_normal
  const R sqrt_rd = sqrt(c.r_eff * c.overlap);
  const R k_n = 4.0 / 3.0 * p.y_eff * sqrt_rd;
  const R s_n = 2.0 * p.y_eff * sqrt_rd;
  const R gamma_n = -kernels::DAMPING_FACTOR * p.beta * sqrt(s_n * c.m_eff);
  const R v_n = dot(c.v_rel, c.normal);
  const R f_elastic = k_n * c.overlap;
  R f_total = f_elastic - gamma_n * v_n;
  if (law.normal.clamp) f_total = select(f_total < zero, zero, f_total);
  // cohesion: kernels::cohesion_sjkr (CohesionNone adds 0.0, as the scalar law does)
  R f_coh = zero;
  if constexpr (std::is_same_v<typename Law::CohesionType, CohesionSjkr2>)
    f_coh = -p.cohesion * 2.0 * M_PI * c.overlap * c.cohesion_radius;
  const R f_normal = f_total + f_coh;
  const R f_cap = law.cohesion.reduces_caps() ? f_normal : f_total;
  // tangential: kernels::mindlin_tangential
  const V v_t = c.v_rel - c.normal * dot(c.v_rel, c.normal);
  shear += v_t * broadcast<W>(c.dt);
  shear -= c.normal * dot(shear, c.normal);
  const R k_t = 8.0 * p.g_eff * sqrt_rd;
  const R gamma_t = -kernels::DAMPING_FACTOR * p.beta * sqrt(k_t * c.m_eff);
  const R f_spring = k_t * norm(shear);
  const R cap = p.mu_s * fabs(f_cap);
  const Mask<W> sliding = f_spring > cap;
  const Mask<W> truncated = sliding & (f_spring > zero);
  shear = select(truncated, shear * (cap / f_spring), shear);
  const V f_t = select(sliding, select(truncated, shear * (-k_t), V{}),
                        shear * (-k_t) - v_t * gamma_t);
  Output<W> out;
  out.force = c.normal * f_normal + f_t;
  // rolling: kernels::rolling_cdt (RollingNone's zero torque is added, as the scalar law does)
  if constexpr (std::is_same_v<typename Law::RollingType, RollingCdt>) {
    const R w = norm(c.w_rel);
    R t = p.mu_r * fabs(f_elastic) * c.r_eff;
    if (law.rolling.stop_limit) t = min(t, c.i_eff * w / broadcast<W>(c.dt));
    V torque = c.w_rel * (-t / w);
    if (!law.rolling.torsion_torque) torque -= c.normal * dot(torque, c.normal);
    out.torque = select((w <= zero) | (p.mu_r <= zero), V{}, torque);
  }
  out.f_normal = f_normal;
  out.f_tangential2 = norm2(f_t);
  return out;
}

}  // namespace ft4dem::dem::lanes
