#pragma once
/// Cohesion slot `sjkr2`: simplified JKR, F = k A attractive while in contact, A = 2 pi delta
/// (2R*) between particles and 2 pi delta R at a wall (Eqs. 4-5; LIGGGHTS 3.8
/// cohesion_model_sjkr2.h). No contact history.
#include <string_view>

#include "dem/contact/kernels.hpp"

namespace ft4dem::dem {

struct CohesionSjkr2 {
  static constexpr std::string_view slot = "cohesion";
  static constexpr std::string_view name = "sjkr2";
  static constexpr std::string_view summary =
      "F = -k A, A = 2 pi d (2R*) between particles, 2 pi d R at walls";
  static constexpr int history_size = 0;

  /// The cohesion force reduces the normal force that caps friction and EPSD
  /// ([simulation] tangential_reduce; LIGGGHTS' code, cohesion_model_sjkr2.h:101, off by
  /// default — its documentation describes the switch the other way round).
  bool tangential_reduce = false;

  bool reduces_caps() const { return tangential_reduce; }
  /// Signed normal force on i, N (negative: attractive).
  FT4DEM_KERNEL double apply(const PairParams& p, const kernels::ContactState& c) const {
    return kernels::cohesion_sjkr(p, c);
  }
};

}  // namespace ft4dem::dem
