// Placeholder until the issue that builds `ft4dem run` lands: it says so instead of pretending.
#include <iostream>

#include "cli/commands.hpp"
#include "core/error.hpp"

namespace ft4dem::cli {

void add_run_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("run", "(not built yet)");
  cmd->allow_extras();
  cmd->callback([] { throw InputError("'ft4dem run' is not built yet"); });
}

}  // namespace ft4dem::cli
