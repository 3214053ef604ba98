#pragma once
/// The contact law assembled from slots, called in one documented order:
///   1. normal (Hertz + damping)   2. cohesion (SJKR, adds to the normal force)
///   3. tangential (Mindlin, capped by mu_s |F_n|)   4. rolling (CDT or EPSD torque)
/// Slots pass values through explicit fields; a `none` slot compiles away. Which Rolling and
/// Cohesion slot is used is chosen once at setup (see law_registry.hpp).
#include <string_view>

#include "dem/contact/kernels.hpp"

namespace ft4dem::dem {

/// Per-contact state carried from step to step (both vectors live in the tangent plane).
struct ContactHistory {
  Vec3 shear{};  ///< accumulated tangential displacement, m
  Vec3 roll{};   ///< EPSD rolling spring torque, N m
};

/// Behaviour switches, LIGGGHTS 3.8 by default (docs/physics.md).
struct LawOptions {
  bool clamp_normal = false;       ///< limit the damped normal force at >= 0
  bool cdt_stop_limit = true;      ///< CDT torque never reverses the relative rotation in a step
  bool tangential_reduce = false;  ///< friction cap ignores the cohesion force (LIGGGHTS: off)
};

struct ContactOutput {
  Vec3 force{};        ///< on i, N (acts at the contact point)
  Vec3 torque{};       ///< extra torque on i, N m (rolling resistance; -torque on j)
  double f_normal = 0.0;      ///< signed normal force, N (> 0 repulsive)
  double f_tangential = 0.0;  ///< |tangential force|, N
};

struct RollingNone {
  static constexpr std::string_view name = "none";
  static Vec3 apply(const PairParams&, const kernels::ContactState&, const kernels::NormalResult&,
                    double, ContactHistory&, const LawOptions&) {
    return {};
  }
};

struct RollingCdt {
  static constexpr std::string_view name = "cdt";
  static Vec3 apply(const PairParams& p, const kernels::ContactState& c,
                    const kernels::NormalResult& n, double, ContactHistory&,
                    const LawOptions& o) {
    return kernels::rolling_cdt(p, c, n.f_elastic, o.cdt_stop_limit);
  }
};

struct RollingEpsd {
  static constexpr std::string_view name = "epsd";
  static Vec3 apply(const PairParams& p, const kernels::ContactState& c,
                    const kernels::NormalResult& n, double f_normal, ContactHistory& h,
                    const LawOptions&) {
    return kernels::rolling_epsd(p, c, n.k_n, f_normal, h.roll);
  }
};

struct CohesionNone {
  static constexpr std::string_view name = "none";
  static double apply(const PairParams&, const kernels::ContactState&) { return 0.0; }
};

struct CohesionSjkr {
  static constexpr std::string_view name = "sjkr";
  static double apply(const PairParams& p, const kernels::ContactState& c) {
    return kernels::cohesion_sjkr(p, c);
  }
};

template <class Rolling, class Cohesion>
struct ContactLaw {
  static ContactOutput apply(const PairParams& p, const kernels::ContactState& c,
                             ContactHistory& h, const LawOptions& o) {
    const kernels::NormalResult n = kernels::hertz_normal(p, c, o.clamp_normal);
    const double f_coh = Cohesion::apply(p, c);
    const double f_normal = n.f_total + f_coh;
    const double f_cap = o.tangential_reduce ? n.f_total : f_normal;
    const kernels::TangentialResult t = kernels::mindlin_tangential(p, c, f_cap, h.shear);
    ContactOutput out;
    out.force = c.normal * f_normal + t.force;
    out.torque = Rolling::apply(p, c, n, f_normal, h, o);
    out.f_normal = f_normal;
    out.f_tangential = norm(t.force);
    return out;
  }
};

}  // namespace ft4dem::dem
