#pragma once
/// The calibration file (TOML, read strictly: unknown keys are errors): the base run
/// configuration, the parameters (the study's factor syntax), the measurements (summary.json
/// keys with value and sd), the budget, and the options of the design, surrogate, likelihood,
/// MCMC and stopping rule. docs/calibration.md lists every key.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibrate/gp.hpp"
#include "calibrate/mcmc.hpp"
#include "calibrate/parameters.hpp"
#include "calibrate/posterior.hpp"

namespace ft4dem::calibrate {

/// A summary.json field that can be a measurement: its key, the quantity it measures (two keys
/// of one quantity are the same measurement in other units) and its unit. A dotted key
/// ("programme.SI") names a field inside an object of summary.json.
struct SummaryField {
  const char* key;
  const char* quantity;
  const char* unit;
  const char* programme_index = "";  ///< the FT4 programme's index it is (ft4/indices.hpp), or ""
};
/// The measurable fields of `ft4dem run`'s summary.json (src/ft4/summary.cpp writes them; the
/// programme's indices only where the run is a stability_vfr programme that forms them).
const std::vector<SummaryField>& summary_fields();
/// The field of a measurement's key (nullptr if it is none).
const SummaryField* summary_field(const std::string& key);

/// The number a measurement's key names in a parsed summary.json, following a dotted key into
/// its object; nullopt, with why it has none in `why` (for a programme's index that it could
/// not form, the programme's own reason from its "not_formed"), when it holds no finite number.
std::optional<double> summary_value(const nlohmann::json& summary, const std::string& key,
                                    std::string& why);

enum class InitialDesign { sobol, lhs };
enum class CorrelationMode { runs, none, fixed };

struct Budget {
  int total = 0;    ///< simulations in all, reused ones included
  int initial = 0;  ///< of them in the initial design, reused ones included
  int batch = 0;    ///< per sequential round; 0 = as many as run at once (--jobs x MPI ranks)
};

struct StopRule {
  /// Stop when, for `rounds` rounds in a row, no 95% interval end and no median moved by more
  /// than this fraction of its prior width.
  double interval_change = 0.05;
  int rounds = 2;
};

struct CalibrationInput {
  std::string file;         ///< as given
  std::string description;
  std::string base;         ///< the base run configuration, resolved against the file's folder
  std::string base_where;   ///< file:line of the base key
  ParameterSpace space;
  std::vector<Measurement> measurements;
  Budget budget;
  InitialDesign initial_design = InitialDesign::sobol;
  long seed = 1;             ///< bed seed of point 1; also seeds the design's sampler and MCMC
  bool seeds_differ = true;  ///< point p runs with bed seed `seed + p - 1` (else all `seed`)
  std::string reuse;         ///< a study or calibration folder whose finished points are data
  GpOptions gp;
  bool include_nugget = true;
  CorrelationMode correlation = CorrelationMode::runs;
  double correlation_value = 0;  ///< with CorrelationMode::fixed
  McmcOptions mcmc;
  StopRule stop;
  /// [truth]: known values of the parameters (natural units, in the parameters' order) when the
  /// measurements are themselves a simulation at them (a check of the calibration): the result
  /// says whether they lie in the 95% region and how far from a ridge's centre line. Empty when
  /// not given; it changes nothing that is run or fitted.
  std::vector<double> truth;
  /// Hash of what the simulations depend on (base file, parameter keys, seeds): a folder
  /// calibrated with another is refused.
  std::uint64_t simulation_hash = 0;
  /// Hash of everything else but budget.total: when it changed, the rounds run so far are
  /// kept and later rounds follow the new input.
  std::uint64_t plan_hash = 0;
};

/// Reads and checks a calibration file; InputError naming the file, line and key.
CalibrationInput read_calibration(const std::string& path);

/// FNV-1a 64-bit hash (stable across platforms).
std::uint64_t fnv1a(const std::string& text, std::uint64_t h = 1469598103934665603ULL);

}  // namespace ft4dem::calibrate
