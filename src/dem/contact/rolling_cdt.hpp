#pragma once
/// Rolling slot `cdt`: constant directional torque (Eq. 3; LIGGGHTS 3.8 rolling_model_cdt.h).
/// No contact history.
#include <string_view>

#include "dem/contact/kernels.hpp"

namespace ft4dem::dem {

struct RollingCdt {
  static constexpr std::string_view slot = "rolling";
  static constexpr std::string_view name = "cdt";
  static constexpr std::string_view summary =
      "constant torque mu_r k_n d R* against the relative rotation";
  static constexpr int history_size = 0;

  /// Limit the torque to the one that stops the relative rotation within a step
  /// ([simulation] cdt_stop_limit; not in LIGGGHTS). Off by default: on the LIGGGHTS beds it
  /// moved BFE by 4.3%, more than LIGGGHTS' own bed-to-bed spread (VALIDATION.md).
  bool stop_limit = false;
  /// Keep the torque's component along the contact normal, so that it also resists twisting
  /// ([simulation] rolling_torsion_torque; LIGGGHTS `torsionTorque on`, off by default).
  bool torsion_torque = false;

  FT4DEM_KERNEL Vec3 apply(const PairParams& p, const kernels::ContactState& c,
                           const kernels::NormalResult& n, const kernels::TangentialResult&, double,
                           Vec3&) const {
    return kernels::rolling_cdt(p, c, n.f_elastic, stop_limit, torsion_torque);
  }
};

}  // namespace ft4dem::dem
