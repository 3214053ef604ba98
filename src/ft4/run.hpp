#pragma once
/// One virtual FT4 run: the bed (bed_prep.hpp), the programme's steps (step.hpp) driven and
/// checkpointed by one loop, outputs and the summary built from the steps' records.
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "dem/state_file.hpp"
#include "ft4/blade_traverse.hpp"
#include "ft4/config.hpp"
#include "ft4/step.hpp"
#include "ft4/summary.hpp"

namespace ft4dem::ft4 {

struct RunOptions {
  int threads = 0;        ///< OpenMP threads, 0 = automatic (see dem::SimulationOptions)
  bool progress = true;   ///< progress bar with ETA on stderr
  bool resume = true;     ///< continue from DIR/checkpoint.bin when it matches the configuration
  bool keep_checkpoint = false;  ///< leave the finished run's last checkpoint in DIR (the
                                 ///< fuzz seeds, tests/fuzz/write_state_seeds.cpp)
};

/// The steps of a configuration, in order: the settling when the run prepares its bed, then one
/// blade traverse per [[protocol.stages]] entry (`blade`: the blade mesh, blade frame).
/// `first_test` is set to the index of the programme's first step.
std::vector<std::unique_ptr<Step>> make_steps(const Ft4Config& config,
                                              const dem::TriangleMesh& blade, int& first_test);

/// Reads the run part of a checkpoint's payload (after its header: the configuration's hash,
/// the RunState, each step's own state) into `st` and `steps`; false when it is of another
/// configuration (`hash`) or law. A truncated or inconsistent payload is an InputError. The
/// simulation's state follows it in the stream. (Public for the fuzz target of checkpoints.)
bool read_checkpoint(std::istream& f, const dem::StateHeader& header, const std::string& hash,
                     const dem::LawSpec& law, RunState& st,
                     std::vector<std::unique_ptr<Step>>& steps);

/// Runs the test of `config`, writing summary.json, trace.csv, config.resolved.toml and VTK
/// snapshots into out_dir. Throws InputError (bad input) or SimulationError (instability).
RunSummary run_ft4(const Ft4Config& config, const std::string& out_dir, const RunOptions& options);

}  // namespace ft4dem::ft4
