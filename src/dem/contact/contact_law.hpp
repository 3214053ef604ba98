#pragma once
/// The contact law assembled from four slots, called in one documented order (LIGGGHTS 3.8,
/// contact_models.h):
///   1. normal (Hertz + damping)   2. cohesion (adds to the normal force)
///   3. tangential (Mindlin, capped by mu_s |F_n|)   4. rolling (CDT, EPSD, EPSD2 torque)
/// Slots pass values through explicit fields (NormalResult, TangentialResult, the cap force);
/// a `none` slot compiles away. Which model fills each slot is chosen once at setup through
/// law_registry.hpp; the force loop is instantiated per combination.
#include "dem/contact/kernels.hpp"

namespace ft4dem::dem {

/// Per-contact state carried from step to step. Each model declares how much of it it uses
/// (`history_size`, doubles); the file header of checkpoints and beds records the layout.
struct ContactHistory {
  Vec3 shear{};  ///< tangential slot: accumulated tangential displacement, m
  Vec3 roll{};   ///< rolling slot: spring torque on i (EPSD, EPSD2), N m
};
inline constexpr int HISTORY_STORED = sizeof(ContactHistory) / sizeof(double);

struct ContactOutput {
  Vec3 force{};               ///< on i, N (acts at the contact point)
  Vec3 torque{};              ///< extra torque on i, N m (rolling resistance; -torque on j)
  double f_normal = 0.0;      ///< signed normal force, N (> 0 repulsive)
  /// |tangential force|^2, N^2: the force loops store it and take the root only where it is
  /// shown (sqrt of it is norm(force), bit for bit).
  double f_tangential2 = 0.0;
  double f_tangential() const { return std::sqrt(f_tangential2); }  ///< N
};

template <class Normal, class Tangential, class Rolling, class Cohesion>
struct ContactLaw {
  static_assert(Tangential::history_size <= 3 && Rolling::history_size <= 3,
                "ContactHistory holds 3 doubles for the tangential and 3 for the rolling slot");
  static_assert(Normal::history_size == 0 && Cohesion::history_size == 0,
                "ContactHistory holds no normal or cohesion history");
  using NormalType = Normal;
  using TangentialType = Tangential;
  using RollingType = Rolling;
  using CohesionType = Cohesion;
  static constexpr int history_size = Normal::history_size + Tangential::history_size +
                                      Rolling::history_size + Cohesion::history_size;

  Normal normal;
  Tangential tangential;
  Rolling rolling;
  Cohesion cohesion;

  FT4DEM_KERNEL ContactOutput apply(const PairParams& p, const kernels::ContactState& c,
                                    ContactHistory& h) const {
    const kernels::NormalResult n = normal.apply(p, c);
    const double f_coh = cohesion.apply(p, c);
    const double f_normal = n.f_total + f_coh;
    // The force whose magnitude caps friction and EPSD (LIGGGHTS' sidata.Fn).
    const double f_cap = cohesion.reduces_caps() ? f_normal : n.f_total;
    const kernels::TangentialResult t = tangential.apply(p, c, f_cap, h.shear);
    ContactOutput out;
    out.force = c.normal * f_normal + t.force;
    out.torque = rolling.apply(p, c, n, t, f_cap, h.roll);
    out.f_normal = f_normal;
    out.f_tangential2 = norm2(t.force);
    return out;
  }
};

}  // namespace ft4dem::dem
