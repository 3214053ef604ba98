// `ft4dem design STUDY.toml --out DIR [--from DIR]`: writes the design and prints its aliases.
#include <filesystem>
#include <iostream>

#include "cli/commands.hpp"
#include "core/error.hpp"
#include "doe/runner.hpp"
#include "doe/study.hpp"
#include "io/config.hpp"

namespace ft4dem::cli {

namespace fs = std::filesystem;

void add_design_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "design", "Write a study's design of simulations (DIR/design.csv) and print its defining "
                "relation, resolution and alias structure");
  static std::string study_file, out_dir, from;
  cmd->add_option("study", study_file, "study file (TOML: base, [design], [[factors]])")
      ->required();
  cmd->add_option("--out", out_dir, "output folder for design.csv and design.txt")->required();
  cmd->add_option("--from", from,
                  "choose the points from an existing design (a folder with design.csv, or the "
                  "file): the fraction's rows of a full design; its results.csv rows are copied "
                  "too");
  cmd->callback([] {
    const doe::Study study = doe::read_study(study_file);
    if (fs::exists(study.base)) {
      doe::check_factor_keys(io::parse_toml_file(study.base), study);
    } else {
      std::cerr << "ft4dem design: note: base configuration " << study.base
                << " not found; factor keys not checked (ft4dem study will check them)\n";
    }
    std::vector<doe::DesignPoint> points;
    std::string source_dir;
    if (!from.empty()) {
      const std::string csv = fs::is_directory(from) ? from + "/design.csv" : from;
      source_dir = fs::path(csv).parent_path().string();
      if (source_dir.empty()) source_dir = ".";
      points = doe::select_points(study, doe::read_design_csv(csv));
    } else {
      points = study.points();
    }
    fs::create_directories(out_dir);
    std::string description = study.describe();
    if (!from.empty()) description += "Points chosen from " + from + " (source_point)\n";
    doe::write_file_atomic(out_dir + "/design.csv",
                           doe::design_csv(doe::design_table(study, points), description));
    doe::write_file_atomic(out_dir + "/design.txt", description);
    std::cout << description;
    if (!from.empty()) {
      std::cout << "Points (source point):";
      for (const auto& p : points) std::cout << " " << p.id << "(" << p.source << ")";
      std::cout << "\n";
      if (doe::select_results(source_dir + "/results.csv", points, out_dir + "/results.csv"))
        std::cout << "Results of those points: " << out_dir << "/results.csv\n";
    }
    std::cout << "Wrote " << out_dir << "/design.csv (" << points.size() << " points)\n";
  });
}

}  // namespace ft4dem::cli
