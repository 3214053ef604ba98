// `ft4dem collect DIR`: gathers the points of a study (run as array jobs) into results.csv.
#include <iostream>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "doe/runner.hpp"

namespace ft4dem::cli {

void add_collect_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "collect", "Gather a study folder's points (e.g. after `study --point` array jobs) into "
                 "DIR/results.csv");
  static std::string dir;
  cmd->add_option("dir", dir, "study output folder (with design.csv and points/)")->required();
  cmd->callback([] {
    const doe::StudyOutcome o = doe::collect_results(dir);
    std::cout << dir << "/results.csv: " << o.total << " points: " << o.ok << " ok, " << o.failed
              << " failed, " << o.pending << " not run or still running\n";
  });
}

}  // namespace ft4dem::cli
