#pragma once
/// Bed preparation: the vessel, the fill, the settling (a Step of the run), the split, and
/// beds loaded from or saved to files. Tables of particles from and for other codes are in
/// bed.hpp; this file turns any of them into the bed that a programme tests.
#include <memory>
#include <string>

#include "dem/simulation.hpp"
#include "ft4/config.hpp"
#include "ft4/step.hpp"

namespace ft4dem::ft4 {

/// The number of spheres a prepared bed inserts (bed.count, or enough for bed.target_height).
long particles_for(const Ft4Config& c);
/// The same before rounding, as a double (so that an absurd target height gives a count that is
/// refused for its memory, not one that overflows a long).
double particle_estimate(const Ft4Config& c);

/// The height the fill's insertion lattice reaches with `count` spheres, m.
double fill_top_for(const Ft4Config& c, long count);

/// A simulation with the configuration's materials, interactions, gravity and the vessel (a
/// flat disc base at z = 0 and an inner cylinder, extended upwards to hold a fill reaching
/// fill_top).
dem::Simulation make_vessel_simulation(const Ft4Config& c, double fill_top, int threads);

/// Inserts `count` spheres without overlap on a jittered lattice, bottom up, in a seeded random
/// order within each layer, with small random velocities (docs/ft4.md, "What a run does").
void fill_bed(const Ft4Config& c, dem::Simulation& sim, long count);

/// The split of the FT4's split vessel: removes the spheres whose centre lies above
/// bed.split_height, when the configuration splits (Ft4Config::splits).
void split_bed(const Ft4Config& c, dem::Simulation& sim);

/// The bed as it stands: mass, top, height (the split height when split, capped by the top).
BedInfo measure_bed(const Ft4Config& c, const dem::Simulation& sim);

/// Writes the bed to bed.save: a .csv particle table, else a binary state file (kind bed).
void save_bed(const Ft4Config& c, dem::Simulation& sim, const BedInfo& bed);

/// Whether bed.load names a particle table (CSV or LIGGGHTS dump) rather than a binary bed.
bool loads_table(const Ft4Config& c);

/// Loads bed.load into `sim` (a table, checked, split when asked and given its time step; or a
/// binary bed with its state and time step). Sets `inserted` to the spheres read.
BedInfo load_bed(const Ft4Config& c, dem::Simulation& sim, long& inserted);

/// A prepared bed as run_ft4 tests it, for benchmarks and profiles that start from a settled
/// bed: the vessel of `config` built as run_ft4 builds it and the bed of `bed_file` (a binary
/// bed saved by a run of the same configuration, or a particle table), no blade. Returns the
/// simulation; `bed_top` is the highest sphere top (m). Throws InputError for a file that does
/// not fit.
dem::Simulation load_prepared_bed(const Ft4Config& config, const std::string& bed_file,
                                  int threads, double& bed_top);

/// Settling under gravity until the kinetic energy falls below 1/2 M v^2 (v = bed.settle_speed),
/// checked every 1 ms after settle_time_min, or until settle_time_max; then the split, the bed's
/// measurement into RunState::bed, and bed.save.
class SettleStep final : public Step {
 public:
  std::string name() const override { return "settle"; }
  double planned_time() const override;
  void start(RunContext& ctx) override;
  void restore(RunContext&) override {}
  bool advance(RunContext& ctx) override;
  double fraction(const RunContext& ctx) const override;
  std::string label(const RunContext& ctx) const override;
  void save(std::ostream& os) const override;
  void load(std::istream& is) override;
  StepRecord result() const override;

  /// `split`: split (and save) the bed when it has settled; false when a later SplitStep does.
  explicit SettleStep(const Ft4Config& c, bool split = true) : config_(c), split_(split) {}

 private:
  const Ft4Config& config_;
  bool split_;
  double settle_start_ = 0.0;  ///< s
  bool settled_ = true;
  double threshold_ = -1.0;    ///< J; < 0 until computed from the bed's mass
  double last_ke_ = 0.0;       ///< J, for the progress bar
};

/// The split as a step of its own, after the conditioning (the compressibility test on a
/// prepared bed, as the instrument does it): split_bed, the bed's measurement into
/// RunState::bed, bed.save. It takes no simulated time.
struct BladeGroup;
class SplitStep final : public Step {
 public:
  /// `blade`: the walls before it (re-added on resume); may be null.
  SplitStep(const Ft4Config& c, std::shared_ptr<const BladeGroup> blade)
      : config_(c), blade_(std::move(blade)) {}
  std::string name() const override { return "split"; }
  double planned_time() const override { return 0.0; }
  void start(RunContext& ctx) override;
  void restore(RunContext& ctx) override;
  bool advance(RunContext& ctx) override;
  double fraction(const RunContext&) const override { return 1.0; }
  void save(std::ostream&) const override {}
  void load(std::istream&) override {}
  StepRecord result() const override;

 private:
  const Ft4Config& config_;
  std::shared_ptr<const BladeGroup> blade_;
};

}  // namespace ft4dem::ft4
