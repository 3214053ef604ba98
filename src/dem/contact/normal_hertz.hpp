#pragma once
/// Normal slot `hertz`: Hertz spring with viscous damping (Eq. 1; LIGGGHTS 3.8
/// normal_model_hertz.h). No contact history.
#include <string_view>

#include "dem/contact/kernels.hpp"

namespace ft4dem::dem {

struct NormalHertz {
  static constexpr std::string_view slot = "normal";
  static constexpr std::string_view name = "hertz";
  static constexpr std::string_view summary =
      "Hertz spring 4/3 Y* sqrt(R* d) d with damping 2 sqrt(5/6) beta sqrt(S_n m*) v_n";
  static constexpr int history_size = 0;

  /// Limit the damped normal force at >= 0 ([simulation] clamp_normal_force; LIGGGHTS
  /// `limitForce`, off by default).
  bool clamp = false;

  FT4DEM_KERNEL kernels::NormalResult apply(const PairParams& p,
                                            const kernels::ContactState& c) const {
    return kernels::hertz_normal(p, c, clamp);
  }
};

}  // namespace ft4dem::dem
