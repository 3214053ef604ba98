#pragma once
/// The FT4's stability and variable flow rate indices (docs/ft4.md, "The stability and variable
/// flow rate method"), formed from the energies of a run's own traverses.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ft4/config.hpp"
#include "ft4/summary.hpp"

namespace ft4dem::ft4 {

/// One test of a programme: its down traverse (the test's energy) and its up traverse.
struct TestEnergy {
  int test = 0;                 ///< 1, 2, ... in programme order
  std::string series;           ///< "stability" (tests 1..n at the reference tip speed) or "flow_rate"
  double tip_speed = 0.0;       ///< m/s
  double down = 0.0, up = 0.0;  ///< J, Eq. 13
  std::string down_stage, up_stage;
};

struct ProgrammeIndices {
  std::vector<TestEnergy> tests;
  std::optional<double> bfe;    ///< J: E7, the down energy of test 7
  std::optional<double> si;     ///< E7 / E1
  std::optional<double> fri;    ///< E(10 mm/s) / E(100 mm/s) of the flow rate series (E11 / E8)
  std::optional<double> se;     ///< J: (U6 + U7) / 2, the mean up energy of tests 6 and 7
  std::optional<double> se_per_mass;  ///< mJ/g: se per split mass
  double cbd = 0.0;             ///< kg/m3: split mass / split volume
  std::map<std::string, std::string> not_formed;  ///< index -> why this programme cannot form it
};

/// The indices of a stability_vfr programme from its stage results (in the order of
/// c.stages) and the split bed's mass (kg) and volume (m3).
ProgrammeIndices stability_vfr_indices(const Ft4Config& c, const std::vector<StageResult>& stages,
                                       double bed_mass, double bed_volume);

/// The indices a configuration's programme cannot form whatever its energies (index -> why):
/// every one of them when c is no stability_vfr programme. What `ft4dem calibrate` checks before
/// it runs anything, when a measurement is one of them.
std::map<std::string, std::string> indices_not_formed(const Ft4Config& c);

}  // namespace ft4dem::ft4
