#pragma once
/// Rolling slot `epsd`: elastic-plastic spring-dashpot (Iwashita & Oda; Ai et al. 2011 model
/// type C; LIGGGHTS 3.8 rolling_model_epsd.h). History: the spring torque (3 doubles).
#include <string_view>

#include "dem/contact/kernels.hpp"

namespace ft4dem::dem {

struct RollingEpsd {
  static constexpr std::string_view slot = "rolling";
  static constexpr std::string_view name = "epsd";
  static constexpr std::string_view summary =
      "spring k_r = 2.25 k_n mu_r^2 R*^2 capped at mu_r R* |F_n|, dashpot while not capped";
  static constexpr int history_size = 3;

  /// Use the whole relative rotation, twist included ([simulation] rolling_torsion_torque).
  bool torsion_torque = false;

  FT4DEM_KERNEL Vec3 apply(const PairParams& p, const kernels::ContactState& c,
                           const kernels::NormalResult& n, const kernels::TangentialResult&,
                           double f_cap_normal, Vec3& spring) const {
    const double k_r = 2.25 * n.k_n * p.mu_r * p.mu_r * c.r_eff * c.r_eff;
    return kernels::rolling_spring(p, c, k_r, f_cap_normal, torsion_torque, true, spring);
  }
};

}  // namespace ft4dem::dem
