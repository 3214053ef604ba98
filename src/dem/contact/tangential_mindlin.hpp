#pragma once
/// Tangential slot `mindlin`: Mindlin no-slip spring on the accumulated tangential displacement,
/// damped, with a Coulomb cap (Eq. 2; LIGGGHTS 3.8 tangential_model_history.h). History: the
/// displacement vector (3 doubles).
#include <string_view>

#include "dem/contact/kernels.hpp"

namespace ft4dem::dem {

struct TangentialMindlin {
  static constexpr std::string_view slot = "tangential";
  static constexpr std::string_view name = "mindlin";
  static constexpr std::string_view summary =
      "Mindlin spring 8 G* sqrt(R* d) on the stored displacement, damped while sticking, capped "
      "at mu_s |F_n|";
  static constexpr int history_size = 3;

  /// `f_cap_normal`: the normal force whose magnitude times mu_s caps the spring, N.
  FT4DEM_KERNEL kernels::TangentialResult apply(const PairParams& p, const kernels::ContactState& c,
                                                double f_cap_normal, Vec3& shear) const {
    return kernels::mindlin_tangential(p, c, f_cap_normal, shear);
  }
};

}  // namespace ft4dem::dem
