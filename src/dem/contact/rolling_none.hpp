#pragma once
/// Rolling slot `none`: no rolling resistance (an empty type that compiles away).
#include <string_view>

#include "dem/contact/kernels.hpp"

namespace ft4dem::dem {

struct RollingNone {
  static constexpr std::string_view slot = "rolling";
  static constexpr std::string_view name = "none";
  static constexpr std::string_view summary = "no rolling resistance";
  static constexpr int history_size = 0;

  FT4DEM_KERNEL Vec3 apply(const PairParams&, const kernels::ContactState&,
                           const kernels::NormalResult&, const kernels::TangentialResult&, double,
                           Vec3&) const {
    return {};
  }
};

}  // namespace ft4dem::dem
