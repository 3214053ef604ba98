#pragma once
/// The study runner: carries every point of a design through `ft4dem run`, each as a child
/// process in DIR/points/NNN/, on local cores (--jobs), over MPI ranks, or one point at a time
/// (Slurm arrays). Resumable: a point is done when its summary.json says status ok.
#include <string>
#include <vector>

#include "doe/study.hpp"

namespace ft4dem::doe {

enum class PointStatus { pending, ok, failed };

/// What a point's run left behind (summary.json, or the runner's result.json on failure).
struct PointResult {
  PointStatus status = PointStatus::pending;
  double bfe_j = 0;
  double se_j = 0;
  double bed_mass_kg = 0;
  long particles = 0;
  double wall_time_s = 0;
  std::string error;
};

/// Reads a point folder: ok when summary.json parses with status "ok"; failed when the
/// runner recorded a failure in result.json; pending otherwise.
PointResult read_point_result(const std::string& point_dir);

/// results.csv text, shaped like the paper's Table 3: a units comment line, then point, one
/// column per factor (natural units), BFE, SE, bed_mass, status, error.
std::string results_csv(const DesignTable& design, const std::vector<PointResult>& results);

struct StudyOutcome {
  int total = 0;
  int ok = 0;
  int failed = 0;
  int pending = 0;
};

struct RunnerOptions {
  int jobs = 1;        ///< points at once in this process
  int threads = 0;     ///< threads for this process in all; 0 = the CPUs it may use
  int point = 0;       ///< run only this point id (Slurm array task); 0 = every point
  bool progress = true;
};

/// The program each point runs: FT4DEM_STUDY_RUNNER when set (tests), else this executable.
std::string point_runner();

/// Runs the study into `out_dir` (design.csv, design.txt, points/NNN/, results.csv).
/// Points already done are skipped; failed and unfinished ones are run again. Under mpirun
/// (built with MPI, more than one rank) rank 0 hands points to ranks as they free up.
StudyOutcome run_study(const Study& study, const std::string& out_dir, const RunnerOptions& opt);

/// Rebuilds `out_dir`/results.csv from design.csv and the point folders (after array jobs).
StudyOutcome collect_results(const std::string& out_dir);

/// Writes the rows of an existing results.csv that a selected design took (by source_point),
/// renumbered as the selection's points; false when `source_csv` does not exist.
bool select_results(const std::string& source_csv, const std::vector<DesignPoint>& selection,
                    const std::string& out_csv);

/// Threads for each of `jobs` points when the process may use `threads` in all (0 = CPUs).
int threads_per_point(int threads, int jobs);
/// CPUs this process may run on (its affinity mask).
int available_cpus();

}  // namespace ft4dem::doe
