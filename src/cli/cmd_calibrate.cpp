// `ft4dem calibrate CALIBRATION.toml --out DIR`: finds the parameters that reproduce measured
// summary.json quantities: an initial design, then rounds of surrogate -> posterior -> next
// batch through the study runner (as `study`: --jobs, mpirun, Slurm array tasks with --point).
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "calibrate/calibration.hpp"
#include "calibrate/input.hpp"
#include "cli/commands.hpp"
#include "core/error.hpp"
#include "doe/runner.hpp"
#include "ft4/config.hpp"
#include "ft4/indices.hpp"

namespace ft4dem::cli {

namespace {

struct CalibrateArgs {
  std::string file, out_dir, surrogate = "gp";
  doe::RunnerOptions runner;
  bool prepare = false;
  bool quiet = false;
};

/// Point ids as a Slurm --array list: "11-15" or "3,5,7-9".
std::string array_list(const std::vector<int>& ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    s += (s.empty() ? "" : ",") + std::to_string(ids[i]) + (j > i ? "-" + std::to_string(ids[j]) : "");
    i = j + 1;
  }
  return s;
}

/// A measurement that is one of the FT4 programme's indices needs a base configuration whose
/// programme forms it: refused before anything runs, with the programme's reason.
void check_programme_measurements(const calibrate::CalibrationInput& in) {
  std::optional<std::map<std::string, std::string>> unformed;
  for (const auto& m : in.measurements) {
    const calibrate::SummaryField* f = calibrate::summary_field(m.key);
    if (!f || !*f->programme_index) continue;
    if (!unformed) unformed = ft4::indices_not_formed(ft4::read_ft4_config(in.base));
    const auto it = unformed->find(f->programme_index);
    if (it != unformed->end())
      throw InputError(m.where + ": \"" + m.key + "\" is an index that the base configuration " +
                       in.base + " cannot form: " + it->second);
  }
}

/// --point I: one recorded point, as a Slurm array task.
void run_one_point(const calibrate::CalibrationInput& in, const CalibrateArgs& a, const doe::MpiSession& mpi) {
  const auto points = calibrate::recorded_points(in, a.out_dir);
  if (points.empty())
    throw InputError(a.out_dir + " has no calibration points yet (no rounds.json): run `ft4dem calibrate " +
                     a.file + " --out " + a.out_dir + " --prepare` first; it prepares the next round's points "
                     "and prints their ids for the array");
  const doe::StudyOutcome o = doe::run_points(calibrate::point_set(in, points), a.out_dir, a.runner, mpi);
  if (o.failed > 0 || o.pending > 0)
    throw SimulationError("point " + std::to_string(a.runner.point) + " did not finish (see its log.txt in " +
                          a.out_dir + "/points/); run the same command again to retry it");
}

void run(const CalibrateArgs& a) {
  const doe::MpiSession mpi;
  const calibrate::CalibrationInput in = calibrate::read_calibration(a.file);
  check_programme_measurements(in);
  doe::RunnerOptions ro = a.runner;
  ro.progress = !a.quiet;
  ro.prepare_only = a.prepare;
  if (a.prepare && mpi.size() > 1)
    throw InputError("--prepare runs nothing: start it without mpirun");
  if (a.surrogate == "eq14" && (a.prepare || ro.point))
    throw InputError("--surrogate eq14 runs no simulation: it takes neither --prepare nor --point");
  if (ro.point) {
    CalibrateArgs b = a;
    b.runner = ro;
    run_one_point(in, b, mpi);
    return;
  }
  calibrate::RunnerSimulator sim(in, a.out_dir, ro, mpi);
  if (mpi.rank() != 0) {
    sim.serve();
    return;
  }
  calibrate::DriverOptions opt;
  opt.surrogate = a.surrogate == "eq14" ? calibrate::SurrogateKind::eq14 : calibrate::SurrogateKind::gp;
  opt.out_dir = a.out_dir;
  opt.progress = !a.quiet;
  calibrate::CalibrationResult res;
  try {
    res = calibrate::run_calibration(in, sim, opt);
    sim.finish();
  } catch (const std::exception& e) {
    if (mpi.size() > 1) {
      std::cerr << "ft4dem calibrate (rank 0): error: " << e.what() << "\n";
      mpi.abort(dynamic_cast<const InputError*>(&e) ? 2 : dynamic_cast<const SimulationError*>(&e) ? 3 : 1);
    }
    throw;
  }
  if (!res.finished) {
    // --prepare: the round's points are ready; stdout holds only their ids (for a script).
    std::cout << array_list(sim.pending()) << "\n";
    if (!a.quiet)
      std::cerr << "calibrate: " << res.stop_reason << ": " << sim.pending().size() << " point"
                << (sim.pending().size() == 1 ? "" : "s") << " in " << a.out_dir << "/points/; run them as "
                << "array tasks (`ft4dem calibrate " << a.file << " --out " << a.out_dir
                << " --point I`, e.g. sbatch --array=" << array_list(sim.pending())
                << " examples/slurm_calibrate.sbatch " << a.file << " " << a.out_dir
                << "), then run this command again\n";
    return;
  }
  if (a.prepare) std::cout << "\n";  // nothing left to run: an empty list ends a script's loop
  std::ostream& os = a.prepare ? std::cerr : std::cout;
  if (!a.quiet || !a.prepare) os << calibrate::summary_text(in, res);
  if (!a.quiet)
    std::cerr << "calibrate: wrote " << a.out_dir << "/calibration.json, calibration.txt and best.toml (run it: "
              << "ft4dem run " << a.out_dir << "/best.toml --out DIR)\n";
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto args = std::make_shared<CalibrateArgs>();
  auto* cmd = app.add_subcommand(
      "calibrate",
      "Find the parameters that reproduce measured FT4 quantities (summary.json keys): an initial "
      "design, then rounds of Gaussian-process surrogate, posterior (MCMC) and the next batch of "
      "simulations, until the posterior stops moving or the budget is spent; writes "
      "DIR/calibration.json and DIR/best.toml. Resumable; runs points as `study` does (--jobs, mpirun, "
      "Slurm array tasks with --prepare and --point)");
  cmd->add_option("calibration", args->file,
                  "calibration file (TOML: base, [[parameters]], [[measurements]], [budget]; docs/calibration.md)")
      ->required();
  cmd->add_option("--out", args->out_dir, "output folder")->required();
  cmd->add_option("--jobs,-j", args->runner.jobs, "simulations at once (per MPI rank); threads are divided")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--threads", args->runner.threads,
                  "threads for all simulations of this process together (default: its CPUs)")
      ->check(CLI::Range(0, 4096));
  cmd->add_option("--surrogate", args->surrogate,
                  "gp (Gaussian processes, sequential design) or eq14 (the reduced Eq. 14 model of `analyze` "
                  "fitted to finished runs: [design] reuse or an earlier calibration in DIR; runs nothing)")
      ->check(CLI::IsMember({"gp", "eq14"}))
      ->capture_default_str();
  cmd->add_flag("--prepare", args->prepare,
                "run nothing: fit what has finished, write the next points' folders and print their ids "
                "(an empty line when the calibration is done), for Slurm array tasks");
  cmd->add_option("--point", args->runner.point,
                  "run only this recorded point (a Slurm array task; then run the command again)")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--quiet", args->quiet, "no progress on stderr");
  cmd->callback([args] { run(*args); });
}

}  // namespace ft4dem::cli
