#pragma once
// The bad inputs of docs/errors.md: for each, the files it writes in its scratch folder ({d}),
// the command line (after the binary), the exit code and words the message must contain.
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "../ft4/tiny_config.hpp"

namespace cli_catalogue {

/// A run configuration (the tests' tiny bed) whose bed is loaded from `load` when given.
inline std::string run_toml(const std::string& load = "") {
  std::string t = ft4test::tiny_config();
  if (!load.empty()) t.replace(t.find("count = 420\n"), 12, "load = \"" + load + "\"\n");
  return t;
}

/// The first bytes of a state file (dem/state_file.hpp): magic, layout version, kind.
inline std::string state_start(char version, char kind) {
  return std::string("FT4DEMSF") + std::string{version, 0, 0, 0, kind, 0, 0, 0};
}

struct Case {
  std::string id;                                          ///< the name in docs/errors.md
  std::vector<std::pair<std::string, std::string>> files;  ///< written into {d} first
  std::vector<std::string> args;                           ///< after the binary; {d}, {src}
  int code = 2;
  std::vector<std::string> message;                        ///< each must appear in the output
  std::vector<std::string> env = {};
  bool toml_syntax = false;                                ///< a real TOML syntax error
};

/// Test names and failure messages show the case's id, not its bytes.
inline void PrintTo(const Case& c, std::ostream* os) { *os << c.id; }

/// A calibration file of two parameters and two measurements on the demo base, with parts
/// replaced: the second parameter's low/high, the measurements, the budget.
inline std::string calibration(const std::string& mu_r_range = "low = 0.05\nhigh = 0.45\n",
                               const std::string& measurements =
                                   "[[measurements]]\nkey = \"BFE_mJ_per_g\"\nvalue = 5.0\nsd = 0.3\n"
                                   "[[measurements]]\nkey = \"SE_mJ_per_g\"\nvalue = 2.0\nsd = 0.1\n",
                               const std::string& budget = "total = 20\ninitial = 10\nbatch = 2\n") {
  return "base = \"{src}/examples/calibrate_demo_base.toml\"\n"
         "[[parameters]]\nname = \"mu_s\"\nkey = \"interactions[0].friction\"\nlow = 0.05\nhigh = 0.5\n"
         "[[parameters]]\nname = \"mu_r\"\nkey = \"interactions[0].rolling_friction\"\n" +
         mu_r_range + measurements + "[budget]\n" + budget;
}

inline std::vector<Case> cases() {
  return {
      {"cli_unknown_command", {}, {"frobnicate"}, 2,
       {"unknown command \"frobnicate\"", "run", "study"}},
      {"cli_threads_out_of_range", {{"run.toml", ""}},
       {"run", "{d}/run.toml", "--out", "{d}/out", "--threads", "-1"}, 2,
       {"--threads: Value -1 not in range 0 to 4096"}},
      {"study_file_missing", {}, {"study", "{d}/nothing.toml", "--out", "{d}/out"}, 2,
       {"{d}/nothing.toml: configuration file not found"}},
      {"design_file_missing", {}, {"design", "{d}/nothing.toml", "--out", "{d}/out"}, 2,
       {"{d}/nothing.toml: configuration file not found"}},
      {"run_config_missing", {}, {"run", "{d}/nothing.toml", "--out", "{d}/out"}, 2,
       {"File does not exist: {d}/nothing.toml"}},
      {"config_is_a_folder", {{"folder.toml/x", ""}}, {"study", "{d}/folder.toml", "--out", "{d}/out"}, 2,
       {"folder.toml: is a folder, not a configuration file"}},
      {"toml_syntax_error", {{"bad.toml", "base = \"x.toml\"\n[design\n"}},
       {"study", "{d}/bad.toml", "--out", "{d}/out"}, 2, {"bad.toml:2: TOML syntax error"}, {}, true},
      {"calibrate_not_a_summary_field",
       {{"cal.toml", calibration("low = 0.05\nhigh = 0.45\n",
                                 "[[measurements]]\nkey = \"BFE\"\nvalue = 5.0\nsd = 0.3\n")}},
       {"calibrate", "{d}/cal.toml", "--out", "{d}/out"}, 2,
       {"cal.toml:", "measurements[0].key", "\"BFE\" is not a measurable summary.json field", "BFE_mJ_per_g"}},
      {"calibrate_low_not_below_high", {{"cal.toml", calibration("low = 0.45\nhigh = 0.05\n")}},
       {"calibrate", "{d}/cal.toml", "--out", "{d}/out"}, 2,
       {"cal.toml:", "high", "factor mu_r: low (0.45) must be less than high (0.05)"}},
      {"calibrate_budget_below_initial",
       {{"cal.toml", calibration("low = 0.05\nhigh = 0.45\n",
                                 "[[measurements]]\nkey = \"BFE_mJ_per_g\"\nvalue = 5.0\nsd = 0.3\n",
                                 "total = 6\ninitial = 10\n")}},
       {"calibrate", "{d}/cal.toml", "--out", "{d}/out"}, 2,
       {"cal.toml:", "budget.total", "the budget (total = 6) is smaller than the initial design (initial = 10)"}},
      {"calibrate_same_quantity_twice",
       {{"cal.toml", calibration("low = 0.05\nhigh = 0.45\n",
                                 "[[measurements]]\nkey = \"BFE_mJ_per_g\"\nvalue = 5.0\nsd = 0.3\n"
                                 "[[measurements]]\nkey = \"BFE_J\"\nvalue = 0.5\nsd = 0.03\n")}},
       {"calibrate", "{d}/cal.toml", "--out", "{d}/out"}, 2,
       {"cal.toml:", "measurements[1].key",
        "\"BFE_J\" and \"BFE_mJ_per_g\" are the same measurement (BFE) in other units"}},
      {"calibrate_unknown_key",
       {{"cal.toml", calibration("low = 0.05\nhigh = 0.45\n",
                                 "[[measurements]]\nkey = \"BFE_mJ_per_g\"\nvalue = 5.0\nsd = 0.3\n",
                                 "total = 20\ninitial = 10\nbatches = 2\n")}},
       {"calibrate", "{d}/cal.toml", "--out", "{d}/out"}, 2, {"cal.toml:", "budget.batches", "unknown key in [budget]"}},
      {"calibrate_truth_outside_box",
       {{"cal.toml", calibration() + "[truth]\nmu_s = 0.3\nmu_r = 0.9\n"}},
       {"calibrate", "{d}/cal.toml", "--out", "{d}/out"}, 2,
       {"cal.toml:", "truth.mu_r", "0.9 is outside the box of parameter mu_r: its known value lies in [0.05, 0.45]"}},
      {"calibrate_unknown_surrogate", {{"cal.toml", calibration()}},
       {"calibrate", "{d}/cal.toml", "--out", "{d}/out", "--surrogate", "kriging"}, 2,
       {"--surrogate", "kriging", "gp", "eq14"}},
      {"calibrate_eq14_without_runs", {{"cal.toml", calibration()}},
       {"calibrate", "{d}/cal.toml", "--out", "{d}/out", "--surrogate", "eq14"}, 2,
       {"0 finished simulations", "--surrogate eq14 runs no simulation", "[design] reuse"}},
      {"calibrate_index_not_formed",
       {{"cal.toml", calibration("low = 0.05\nhigh = 0.45\n",
                                 "[[measurements]]\nkey = \"programme.SI\"\nvalue = 0.93\nsd = 0.05\n")}},
       {"calibrate", "{d}/cal.toml", "--out", "{d}/out"}, 2,
       {"cal.toml:", "measurements[0].key", "\"programme.SI\" is an index that the base configuration",
        "cannot form", "method = \"stages\"", "stability_vfr"}},
      {"calibrate_point_before_prepare", {{"cal.toml", calibration()}},
       {"calibrate", "{d}/cal.toml", "--out", "{d}/out", "--point", "3"}, 2,
       {"has no calibration points yet", "--prepare"}},
      {"checkpoint_foreign", {{"run.toml", run_toml()}, {"out/checkpoint.bin", "some other file\n"}},
       {"run", "{d}/run.toml", "--out", "{d}/out", "--quiet"}, 2,
       {"{d}/out/checkpoint.bin: not an ft4dem checkpoint", "run again with --fresh"}},
      {"checkpoint_truncated",
       {{"run.toml", run_toml()}, {"out/checkpoint.bin", state_start(9, 1) + std::string(3, '\0')}},
       {"run", "{d}/run.toml", "--out", "{d}/out", "--quiet"}, 2,
       {"{d}/out/checkpoint.bin: truncated in its header", "run again with --fresh"}},
      {"checkpoint_old_layout",
       {{"run.toml", run_toml()}, {"out/checkpoint.bin", state_start(8, 1) + std::string(64, '\0')}},
       {"run", "{d}/run.toml", "--out", "{d}/out", "--quiet"}, 2,
       {"{d}/out/checkpoint.bin: checkpoint of layout version 8; this ft4dem reads version 9",
        "run again with --fresh"}},
      {"checkpoint_is_a_bed",
       {{"run.toml", run_toml()}, {"out/checkpoint.bin", state_start(9, 2) + std::string(64, '\0')}},
       {"run", "{d}/run.toml", "--out", "{d}/out", "--quiet"}, 2,
       {"{d}/out/checkpoint.bin: is a bed file, not a checkpoint"}},
      {"bed_file_foreign", {{"run.toml", run_toml("bed.state")}, {"bed.state", "not a bed\n"}},
       {"run", "{d}/run.toml", "--out", "{d}/out", "--quiet"}, 2,
       {"{d}/bed.state: not an ft4dem bed file", "load it as a CSV particle table"}},
      {"run_too_many_spheres",
       {{"run.toml", [] {
          std::string t = run_toml();
          t.replace(t.find("count = 420\n"), 12, "count = 1000000000\n");
          return t;
        }()}},
       {"run", "{d}/run.toml", "--out", "{d}/out", "--quiet"}, 2,
       {"{d}/run.toml:", "bed.count: 1000000000 spheres need about 4.5 TB of memory",
        "bytes each); this machine has", "available (MemAvailable, /proc/meminfo)"}},
      {"scene_too_many_spheres",
       {{"scene.toml", [] {
          std::string t = ft4test::slurp(std::string(FT4DEM_SOURCE_DIR) + "/examples/scenes/box_fill.toml");
          t.replace(t.find("count = 300\n"), 12, "count = 1000000000\n");
          return t;
        }()}},
       {"scene", "{d}/scene.toml", "--out", "{d}/out"}, 2,
       {"{d}/scene.toml:", "fill[0].count: 1000000000 spheres need about 4.5 TB of memory"}},
  };
}

}  // namespace cli_catalogue
