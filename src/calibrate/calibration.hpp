#pragma once
/// The calibration driver: an initial space-filling design (or a reused study's points), then
/// rounds of fit -> posterior -> next batch, until the posterior stops moving or the budget is
/// spent. Simulations run through a Simulator: the study runner in the command (child
/// processes `ft4dem run`, resumable, MPI, Slurm), an in-process function in tests. With an
/// output folder the driver keeps DIR/rounds.json (every point it asked for, written before
/// they run) so that a killed calibration resumes, redoing nothing, and ends with the same
/// posterior; and writes DIR/calibration.json and a best-estimate run configuration.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "calibrate/acquisition.hpp"
#include "calibrate/eq14.hpp"
#include "calibrate/estimates.hpp"
#include "calibrate/input.hpp"
#include "doe/runner.hpp"

namespace ft4dem::calibrate {

/// Version of the calibration.json layout (docs/calibration.md).
inline constexpr int CALIBRATION_SCHEMA_VERSION = 1;

/// One simulation the calibration uses.
struct SimPoint {
  int id = 0;           ///< own points 1, 2, ... (points/NNN); 0 for a reused one
  int round = 0;        ///< 0 = initial design
  std::string origin;   ///< initial | sequential | reused
  std::vector<double> natural;
  long seed = 0;
  std::string folder;   ///< its run folder
  doe::PointStatus status = doe::PointStatus::pending;
  std::vector<double> values;  ///< per measurement, in the input's order
  std::string error;
  double wall_time_s = 0;
};

class Simulator {
 public:
  virtual ~Simulator() = default;
  /// Brings the points to ok or failed and fills their values; a point that failed in this
  /// process is not run again. False when the points were only prepared (nothing run).
  virtual bool run(std::vector<SimPoint>& points) = 0;
  /// Simulations that run at once (the default batch).
  virtual int concurrency() const { return 1; }
};

/// The study runner as the calibration's Simulator (the command's): each batch runs as a
/// study's points in DIR/points/NNN/ (child processes `ft4dem run`, --jobs at once, over MPI
/// ranks; a point already done is not run again). Under mpirun rank 0 runs the driver and
/// sends each batch to the other ranks, which call serve() and run it with rank 0.
class RunnerSimulator : public Simulator {
 public:
  RunnerSimulator(const CalibrationInput& input, std::string out_dir, doe::RunnerOptions options,
                  const doe::MpiSession& mpi);
  /// With options.prepare_only: writes the folders of the points not run yet and runs nothing;
  /// false when some are not run yet (pending() lists them).
  bool run(std::vector<SimPoint>& points) override;
  int concurrency() const override;
  /// Ranks other than 0: run the batches rank 0 sends until it sends none.
  void serve();
  /// Rank 0: tells the other ranks that no batch follows (a collective call).
  void finish();
  /// After a prepare-only run: the own points not run yet.
  const std::vector<int>& pending() const { return pending_; }

 private:
  const CalibrationInput& input_;
  std::string out_;
  doe::RunnerOptions opt_;
  const doe::MpiSession& mpi_;
  std::vector<int> failed_here_;  ///< failed in this process: not run again
  std::vector<int> pending_;
  bool finished_ = false;
};

enum class SurrogateKind { gp, eq14 };

struct DriverOptions {
  SurrogateKind surrogate = SurrogateKind::gp;
  std::string out_dir;        ///< empty: keep nothing on disk (tests)
  bool progress = false;      ///< one line per round on stderr
  bool compare_eq14 = true;   ///< also fit Eq. 14 to the final data and report its posterior
  AcquisitionOptions acquisition;
};

/// A surrogate of one measured quantity, fitted on one round's data.
struct SurrogateFit {
  std::string key;
  std::string kind;  ///< gp | eq14
  LooResult loo;
  GpHyper hyper;     ///< gp
  std::vector<double> mean_coefficients;
  double log_marginal_likelihood = 0;
  std::string note;
  std::vector<std::string> eq14_terms;  ///< eq14: the reduced model's terms
  double eq14_residual_sd = 0;
};

struct RoundRecord {
  int round = 0;
  std::vector<int> new_points;  ///< own point ids run in this round
  int simulations = 0;          ///< data after it (ok runs, reused included)
  std::vector<ParameterEstimate> estimates;
  double change = -1;           ///< largest move of an interval end or median, prior widths; -1 first round
  int stable = 0;               ///< rounds in a row with change below the rule's
  std::vector<double> loo_rmse; ///< per measurement
  bool ridge = false;
  double surrogate_share_before = 0, surrogate_share_after = 0;  ///< of the batch proposed after it
};

/// Where the known parameter values of [truth] lie in the final posterior.
struct TruthCheck {
  bool given = false;
  Eigen::VectorXd u;               ///< unit cube
  double log_density = 0;          ///< the final posterior's, at the truth
  bool in_hpd95 = false;           ///< log_density >= the 95% region's threshold
  double ridge_distance_u = -1;    ///< from the ridge's centre line (unit cube); -1 without a ridge
};

struct CalibrationResult {
  std::vector<SimPoint> points;  ///< reused first, then own in id order
  std::vector<std::string> reuse_notes;
  std::vector<RoundRecord> rounds;
  std::vector<SurrogateFit> surrogates;
  CorrelationEstimate correlation;   ///< of the first two quantities' LOO residuals
  Eigen::MatrixXd correlation_matrix;
  PosteriorSummary summary;
  ChainDraws draws;
  /// The final posterior's log density on the unit cube (for checks such as in_hpd95).
  std::function<double(const Eigen::VectorXd&)> log_density;
  TruthCheck truth;  ///< with [truth] in the input
  std::string stop_reason;
  bool finished = false;   ///< false: points prepared but not run (plan mode)
  bool has_eq14 = false;
  std::vector<SurrogateFit> eq14_surrogates;
  PosteriorSummary eq14_summary;
  std::vector<std::string> notes;
};

/// Runs (or resumes) a calibration.
CalibrationResult run_calibration(const CalibrationInput& input, Simulator& simulator,
                                  const DriverOptions& options);

/// The own points recorded in DIR/rounds.json (empty when there is none); InputError when the
/// folder holds a calibration of other simulations (base, parameter keys or seeds).
std::vector<SimPoint> recorded_points(const CalibrationInput& input, const std::string& out_dir);

/// The points a calibration folder's run folders would hold, for the study runner.
doe::PointSet point_set(const CalibrationInput& input, const std::vector<SimPoint>& points);

/// The calibration.json document (docs/calibration.md).
nlohmann::ordered_json to_json(const CalibrationInput& input, const CalibrationResult& result);

/// The text the command prints: estimates, intervals, identification, ridge, warnings.
std::string summary_text(const CalibrationInput& input, const CalibrationResult& result);

/// One line on where the [truth] lies in the final posterior (empty without [truth]).
std::string truth_text(const CalibrationInput& input, const CalibrationResult& result);

/// The base configuration with the parameters set to `natural` (a run configuration).
std::string run_configuration(const CalibrationInput& input, const std::vector<double>& natural,
                              const std::string& header);

}  // namespace ft4dem::calibrate
