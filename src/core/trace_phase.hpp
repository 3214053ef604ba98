#pragma once
/// The `phase` column of trace.csv: which rows are a blade traverse. ft4/run.cpp's steps write
/// it (a traverse's phase is its stage's name, [[protocol.stages]] name); the energy gradient
/// and the report read it. The piston's phases (compressibility) and the shear head's (shear
/// cell, wall friction) begin with these prefixes, which a stage's name may therefore not.
#include <array>
#include <string_view>

namespace ft4dem {

inline constexpr std::string_view kPistonPhase = "piston_";      ///< + the stress, "piston_1000Pa"
inline constexpr std::string_view kPreshearPhase = "preshear_";  ///< + the cycle, "preshear_1"
inline constexpr std::string_view kShearPhase = "shear_";        ///< + the stress, "shear_3000Pa"
inline constexpr std::array<std::string_view, 3> kNonTraversePhases = {kPistonPhase, kPreshearPhase,
                                                                       kShearPhase};

/// Whether a trace row of this phase is a blade traverse (not the piston's or the shear head's).
inline bool is_traverse_phase(std::string_view phase) {
  for (std::string_view p : kNonTraversePhases)
    if (phase.substr(0, p.size()) == p) return false;
  return true;
}

}  // namespace ft4dem
