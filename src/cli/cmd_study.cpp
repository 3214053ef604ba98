// `ft4dem study STUDY.toml --out DIR`: runs every point of a design through `ft4dem run`.
#include <iostream>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "doe/runner.hpp"
#include "doe/study.hpp"

namespace ft4dem::cli {

void add_study_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "study",
      "Run every point of a study's design (DIR/points/NNN/) and write DIR/results.csv; "
      "resumable: run it again to finish or retry. Under mpirun, rank 0 hands points to ranks");
  static std::string study_file, out_dir;
  static doe::RunnerOptions opt;
  static bool quiet = false;
  cmd->add_option("study", study_file, "study file (TOML: base, [design], [[factors]])")
      ->required();
  cmd->add_option("--out", out_dir, "output folder")->required();
  cmd->add_option("--jobs,-j", opt.jobs, "points at once (per MPI rank); threads are divided")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--threads", opt.threads,
                  "threads for all points of this process together (default: its CPUs)")
      ->check(CLI::Range(0, 4096));
  cmd->add_option("--point", opt.point,
                  "run only this point (1-based; for Slurm array jobs, then `ft4dem collect`)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--quiet", quiet, "no progress on stderr");
  cmd->callback([] {
    opt.progress = !quiet;
    const doe::Study study = doe::read_study(study_file);
    const doe::StudyOutcome o = doe::run_study(study, out_dir, opt);
    if (o.total == 0) return;  // an MPI rank other than 0
    if (!quiet)
      std::cerr << "study: " << o.total << " point" << (o.total == 1 ? "" : "s") << ": " << o.ok
                << " ok, " << o.failed << " failed"
                << (opt.point ? "" : "; results in " + out_dir + "/results.csv") << "\n";
    if (o.failed > 0 || o.pending > 0)
      throw SimulationError(std::to_string(o.failed + o.pending) + " of " +
                            std::to_string(o.total) +
                            " points did not finish (errors in results.csv and each point's "
                            "log.txt); run the same command again to retry them");
  });
}

}  // namespace ft4dem::cli
