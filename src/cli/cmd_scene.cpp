// `ft4dem scene FILE.toml --out DIR`: a general DEM scene, for verification.
#include <iostream>

#include "cli/commands.hpp"
#include "dem/scene.hpp"

namespace ft4dem::cli {

void add_scene_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "scene", "Run a general DEM scene (spheres, walls, meshes) described in TOML; writes "
               "particles.csv, contacts.csv and bodies.csv");
  static std::string file, out;
  static int threads = 0;
  static bool quiet = false;
  cmd->add_option("file", file, "scene TOML file (see examples/scenes/)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", out, "output folder")->required();
  cmd->add_option("--threads", threads, "OpenMP threads (0 = automatic: one per 500 particles, at most the cores the load average leaves free)")->check(CLI::Range(0, 4096));
  cmd->add_flag("--quiet", quiet, "no progress on stderr");
  cmd->callback([] {
    dem::SceneRun run;
    dem::Simulation sim = dem::load_scene(file, run, threads);
    std::cerr << "scene: " << sim.particles().size() << " particles, " << sim.walls().size()
              << " walls, time step " << sim.time_step() << " s\n";
    dem::run_scene(sim, run, out, !quiet);
    std::cerr << "scene: wrote " << out << "/particles.csv, contacts.csv, bodies.csv\n";
  });
}

}  // namespace ft4dem::cli
