#pragma once
/// Cohesion slot `none`: no cohesion (an empty type that compiles away).
#include <string_view>

#include "dem/contact/kernels.hpp"

namespace ft4dem::dem {

struct CohesionNone {
  static constexpr std::string_view slot = "cohesion";
  static constexpr std::string_view name = "none";
  static constexpr std::string_view summary = "no cohesion";
  static constexpr int history_size = 0;

  bool reduces_caps() const { return false; }
  FT4DEM_KERNEL double apply(const PairParams&, const kernels::ContactState&) const { return 0.0; }
};

}  // namespace ft4dem::dem
