// `ft4dem run CONFIG.toml --out DIR`: one virtual FT4 test.
#include <cstdio>
#include <iostream>

#include "cli/commands.hpp"
#include "ft4/run.hpp"

namespace ft4dem::cli {

void add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "run", "Run one virtual FT4 test (bed preparation, BFE down stroke, SE up stroke); writes "
             "summary.json, trace.csv, VTK snapshots and the resolved configuration");
  static std::string file, out;
  static int threads = 0;
  static bool quiet = false, fresh = false;
  cmd->add_option("config", file, "run configuration TOML (see examples/ft4_default.toml)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", out, "output folder")->required();
  cmd->add_option("--threads", threads, "OpenMP threads (0 = automatic: one per 500 particles, at most the cores the load average leaves free)")->check(CLI::Range(0, 4096));
  cmd->add_flag("--quiet", quiet, "no progress bar");
  cmd->add_flag("--fresh", fresh, "ignore a checkpoint in the output folder and start again");
  cmd->callback([] {
    const ft4::Ft4Config config = ft4::read_ft4_config(file);
    ft4::RunOptions opt;
    opt.threads = threads;
    opt.progress = !quiet;
    opt.resume = !fresh;
    const ft4::RunSummary s = ft4::run_ft4(config, out, opt);
    std::printf("BFE = %.4f J, SE = %.4f J, bed %.1f g of %ld particles, %ld steps of %.3g s, "
                "%.0f s wall\nwrote %s/summary.json, trace.csv, config.resolved.toml\n",
                s.bfe, s.se, s.bed_mass * 1000.0, s.particles, s.steps, s.time_step, s.wall_time,
                out.c_str());
  });
}

}  // namespace ft4dem::cli
