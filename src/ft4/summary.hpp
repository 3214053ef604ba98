#pragma once
/// The run's summary, built from what its steps recorded, and summary.json.
#include <string>
#include <vector>

#include "ft4/config.hpp"
#include "ft4/step.hpp"

namespace ft4dem::ft4 {

struct StageResult {
  std::string name;
  std::string record;        ///< "BFE", "SE" or ""
  double energy = 0.0;       ///< J, Eq. 13 from the sampled F and T
  double work_check = 0.0;   ///< J, the integral of (F v + T w) dt over every step
  double distance = 0.0;     ///< m of blade travel
  double energy_torque = 0.0;  ///< J, the torque term T/(R tan a) of Eq. 13 in `energy`
};

struct RunSummary {
  double bfe = 0.0, se = 0.0;           ///< J
  double bed_mass = 0.0;                ///< kg
  double bed_height = 0.0;              ///< m
  long particles = 0;
  long particles_inserted = 0;
  double time_step = 0.0;               ///< s
  long steps = 0;
  double wall_time = 0.0;               ///< s
  bool settled = true;                  ///< kinetic energy fell below the threshold in time
  int threads = 0;
  long blade_triangles = 0;
  std::vector<StageResult> stages;      ///< the blade traverses, in order
  std::vector<StepRecord> pistons;      ///< the compressibility test's set points, in order
  std::vector<StepRecord> shears;       ///< the shear cell's or wall friction's points, in order
};

/// The summary of the steps' records: the traverses as stages, BFE and SE from the traverses
/// that record them (the last of each), `settled` from the settling step. The other fields
/// (bed, particles, steps, times) are the caller's.
RunSummary summarize(const std::vector<StepRecord>& records);

/// summary.json's text (units in its "units" key; docs/ft4.md).
std::string summary_json(const Ft4Config& c, const std::string& config_hash, const RunSummary& s);

}  // namespace ft4dem::ft4
