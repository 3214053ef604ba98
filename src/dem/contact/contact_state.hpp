#pragma once
/// The one contact-state builder shared by particle pairs and walls. A wall is a partner of
/// infinite radius, mass and inertia (zero inverse mass and inertia); where LIGGGHTS 3.8 treats
/// a wall contact in its own way, the choice is a named field of WallConventions, not a second
/// copy of the code. Units SI. `normal` points from partner j to particle i.
#include <cmath>
#include <limits>

#include "core/vec3.hpp"

/// The contact kernels and the contact builder are forced inline into the force loops: left to
/// its heuristics GCC 12 kept mindlin_tangential out of line (10.9% of BM_Ft4's instructions),
/// which also kept every ContactState field computed whether the law reads it or not.
#define FT4DEM_KERNEL [[gnu::always_inline]] inline

namespace ft4dem::dem {

namespace kernels {
/// What the contact geometry gives a contact model.
struct ContactState {
  Vec3 normal;             ///< unit, from j to i
  double overlap;          ///< delta, m (> 0)
  double r_eff;            ///< R* = R_i R_j / (R_i + R_j), m (R_i for a wall)
  double m_eff;            ///< m*, kg (m_i for a wall)
  double i_eff;            ///< I* = I_i I_j / (I_i + I_j), kg m2 (I_i for a wall): CDT stop limit
  double roll_inertia;     ///< (m_i R_i^2)(m_j R_j^2) / (m_i R_i^2 + m_j R_j^2), kg m2: EPSD dashpot
  double cohesion_radius;  ///< A = 2 pi delta * cohesion_radius: 2R* particle-particle, R wall
  Vec3 v_rel;              ///< velocity of i's surface relative to j's at the contact point, m/s
  Vec3 w_rel;              ///< rolling rate: angular velocity of i relative to j, rad/s
  double dt;               ///< s
};
}  // namespace kernels

inline constexpr double INFINITE = std::numeric_limits<double>::infinity();

/// One body at a contact: a particle, or a wall (radius, mass and inertia INFINITE).
struct ContactBody {
  Vec3 v;                    ///< particle: centre velocity; wall: its velocity at the contact point, m/s
  Vec3 w;                    ///< angular velocity, rad/s
  double radius = INFINITE;  ///< m
  double mass = INFINITE;    ///< kg
  double inertia = INFINITE; ///< kg m2
  Vec3 point;                ///< wall: its surface point nearest the particle's centre (world), m
  bool is_wall() const { return std::isinf(mass); }
};

/// The lever arm of a particle at a wall contact.
enum class WallLeverArm {
  surface_point,  ///< from the centre to the wall's surface point: |arm| = R - delta
  half_overlap,   ///< R - delta/2 along -normal, as between two particles (LIGGGHTS 3.8)
};

/// How a wall contact differs from a particle pair (docs/physics.md, "Walls").
struct WallConventions {
  WallLeverArm lever_arm = WallLeverArm::half_overlap;
  /// A = 2 pi delta * factor * R at a wall; LIGGGHTS sjkr2 uses 1 (half the particle formula).
  double cohesion_radius_factor = 1.0;
  /// The wall's own angular velocity enters the rolling rate (LIGGGHTS: never).
  bool wall_spin_in_rolling = false;
  /// The rolling rate at a wall is w_i (R - delta/2) / (R - delta) (LIGGGHTS' w_r), not w_i.
  bool scale_rolling_rate = true;
};

/// x * y / (x + y), or x when y is infinite (a wall).
FT4DEM_KERNEL double harmonic(double x, double y) { return std::isinf(y) ? x : x * y / (x + y); }
/// harmonic() of a finite y (a particle partner), without the test for infinity; also of the
/// lanes of the pair loop (contact/lanes.hpp), element by element.
template <class R>
FT4DEM_KERNEL R harmonic_finite(R x, R y) {
  return x * y / (x + y);
}

/// A contact as the force loop needs it: the models' state and the two lever arms.
struct ContactPoint {
  kernels::ContactState state;
  Vec3 arm_i;  ///< from i's centre to where the force acts on i, m
  Vec3 arm_j;  ///< from j's centre (zero for a wall), m
};

/// What the partner of a contact is, when the caller knows it (the force loops do).
enum class Partner { particle, wall };

/// The effective radius, mass and inertias of a contact (ContactState's fields of that name).
struct PairEffective {
  double r_eff, m_eff, i_eff, roll_inertia;
};

/// PairEffective of particle i with partner j, whose kind is known at compile time.
template <Partner P>
FT4DEM_KERNEL PairEffective effective_with(const ContactBody& i, const ContactBody& j) {
  if constexpr (P == Partner::wall)
    return {harmonic(i.radius, j.radius), harmonic(i.mass, j.mass), harmonic(i.inertia, j.inertia),
            i.mass * i.radius * i.radius};  // harmonic(m R^2, INFINITE)
  else
    return {harmonic_finite(i.radius, j.radius), harmonic_finite(i.mass, j.mass),
            harmonic_finite(i.inertia, j.inertia),
            harmonic_finite(i.mass * i.radius * i.radius, j.mass * j.radius * j.radius)};
}

/// Builds the contact of particle i (centre x_i) with partner j, whose kind is known at
/// compile time, from their PairEffective `e` (effective_with<P>(i, j); a force loop whose
/// pairs all share one e computes it once, the same bits).
template <Partner P>
FT4DEM_KERNEL ContactPoint make_contact_from(const PairEffective& e, const Vec3& normal,
                                             double overlap, const Vec3& x_i, const ContactBody& i,
                                             const ContactBody& j, const WallConventions& wc,
                                             double dt) {
  constexpr bool wall = P == Partner::wall;
  ContactPoint out;
  kernels::ContactState& c = out.state;
  c.normal = normal;
  c.overlap = overlap;
  c.r_eff = e.r_eff;
  c.m_eff = e.m_eff;
  c.i_eff = e.i_eff;
  c.roll_inertia = e.roll_inertia;
  c.cohesion_radius = wall ? wc.cohesion_radius_factor * i.radius : 2.0 * c.r_eff;
  if (wall && wc.lever_arm == WallLeverArm::surface_point) out.arm_i = j.point - x_i;
  else out.arm_i = normal * -(i.radius - 0.5 * overlap);
  out.arm_j = wall ? Vec3{} : normal * (j.radius - 0.5 * overlap);
  c.v_rel = (i.v + cross(i.w, out.arm_i)) - (wall ? j.v : j.v + cross(j.w, out.arm_j));
  c.w_rel = (wall && !wc.wall_spin_in_rolling) ? i.w : i.w - j.w;
  if (wall && wc.scale_rolling_rate)
    c.w_rel *= (i.radius - 0.5 * overlap) / (i.radius - overlap);
  c.dt = dt;
  return out;
}

/// Builds the contact of particle i (centre x_i) with partner j, whose kind is known at
/// compile time: a particle (finite radius, mass, inertia) or a wall (j.is_wall()).
template <Partner P>
FT4DEM_KERNEL ContactPoint make_contact_with(const Vec3& normal, double overlap, const Vec3& x_i,
                                             const ContactBody& i, const ContactBody& j,
                                             const WallConventions& wc, double dt) {
  return make_contact_from<P>(effective_with<P>(i, j), normal, overlap, x_i, i, j, wc, dt);
}

/// Builds the contact of particle i (centre x_i) with partner j (a wall when j.is_wall()).
FT4DEM_KERNEL ContactPoint make_contact(const Vec3& normal, double overlap, const Vec3& x_i,
                                        const ContactBody& i, const ContactBody& j,
                                        const WallConventions& wc, double dt) {
  return j.is_wall() ? make_contact_with<Partner::wall>(normal, overlap, x_i, i, j, wc, dt)
                     : make_contact_with<Partner::particle>(normal, overlap, x_i, i, j, wc, dt);
}

}  // namespace ft4dem::dem
