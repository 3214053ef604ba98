#pragma once
/// Rolling slot `epsd2`: elastic-plastic spring without dashpot, k_r = k_t R*^2 (LIGGGHTS 3.8
/// rolling_model_epsd2.h). History: the spring torque (3 doubles).
#include <string_view>

#include "dem/contact/kernels.hpp"

namespace ft4dem::dem {

struct RollingEpsd2 {
  static constexpr std::string_view slot = "rolling";
  static constexpr std::string_view name = "epsd2";
  static constexpr std::string_view summary =
      "spring k_r = k_t R*^2 capped at mu_r R* |F_n|, no dashpot";
  static constexpr int history_size = 3;

  /// Use the whole relative rotation, twist included ([simulation] rolling_torsion_torque).
  bool torsion_torque = false;

  FT4DEM_KERNEL Vec3 apply(const PairParams& p, const kernels::ContactState& c,
                           const kernels::NormalResult&, const kernels::TangentialResult& t,
                           double f_cap_normal, Vec3& spring) const {
    const double k_r = t.k_t * c.r_eff * c.r_eff;
    return kernels::rolling_spring(p, c, k_r, f_cap_normal, torsion_torque, false, spring);
  }
};

}  // namespace ft4dem::dem
