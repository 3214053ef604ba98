// Placeholder until the issue that builds `ft4dem scene` lands: it says so instead of pretending.
#include <iostream>

#include "cli/commands.hpp"
#include "core/error.hpp"

namespace ft4dem::cli {

void add_scene_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("scene", "(not built yet)");
  cmd->allow_extras();
  cmd->callback([] { throw InputError("'ft4dem scene' is not built yet"); });
}

}  // namespace ft4dem::cli
