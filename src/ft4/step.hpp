#pragma once
/// The steps of a run. A run is a list of steps — the bed's settling (bed_prep.hpp), then the
/// programme: blade traverses (blade_traverse.hpp), and later piston and shear steps — each one
/// type behind the small interface `Step`. The run loop (run.cpp) starts each step, advances it
/// from one checkpoint boundary to the next, checkpoints every step the same way (the shared
/// RunState, then each step's own state) and builds the summary from the steps' records.
#include <functional>
#include <iosfwd>
#include <string>

#include "core/vec3.hpp"
#include "dem/simulation.hpp"
#include "ft4/config.hpp"

namespace ft4dem::ft4 {

/// The bed a programme tests: after the settling and split, or as loaded.
struct BedInfo {
  double height = 0.0;  ///< m: the split height, or the top of the highest sphere if lower
  double mass = 0.0;    ///< kg
  double top = 0.0;     ///< m: the top of the highest sphere
};

/// The state a run shares with its steps; saved first in a checkpoint.
struct RunState {
  int phase = 0;                 ///< index of the current step; the number of steps = done
  double step_begin = 0.0;       ///< s: the planned start of the current step
  long particles_inserted = 0;
  BedInfo bed;
  double test_start = 0.0;       ///< s: when the programme (the first step after the bed) began
  double blade_start = 0.0;      ///< s: when the blade's current run of traverses began
  Vec3 blade_origin0{};          ///< m: the blade's origin at t = 0 of its motion
  double next_trace = 0.0;       ///< s: when the next trace row is due
  double next_vtk = 0.0;         ///< s
  long vtk_count = 0;
  std::uint64_t trace_bytes = 0;
  double wall_time = 0.0;        ///< s spent before this process (resumed runs)
};

/// What a step reads and writes while it runs.
struct RunContext {
  const Ft4Config& config;
  dem::Simulation& sim;
  RunState& state;
  std::ostream& trace;                 ///< trace.csv, opened for appending
  std::function<void()> write_vtk;     ///< writes a VTK snapshot when one is due
};

/// What a piston step measured (piston.hpp).
struct PistonRecord {
  double set_stress = 0.0;        ///< Pa
  double stress = 0.0;            ///< Pa: the mean normal stress over the last window
  double peak_stress = 0.0;       ///< Pa: the largest 1 ms mean in the step
  double height = 0.0;            ///< m: the face's mean height over the last window
  double reference_height = 0.0;  ///< m: h0, the bed's height before the piston (the split)
  double hold_time = 0.0;         ///< s the step took
  double mean_overlap = 0.0;      ///< m: mean particle-particle overlap at the end
  long contacts = 0;              ///< particle-particle contacts at the end
  double surface_height = 0.0;    ///< m: the face where the stress first reached 10% of the
                                  ///< first set point (first piston step; 0 otherwise)
  double creep_rate = 0.0;        ///< 1/s: the bed's strain rate over the last window
};

/// What a shear step measured (shear.hpp).
struct ShearRecord {
  std::string kind;            ///< "preshear" or "shear"
  double set_stress = 0.0;     ///< Pa, the normal stress asked for
  double sigma = 0.0;          ///< Pa, the mean normal stress over the result's window
  double tau = 0.0;            ///< Pa: steady (pre-shear, wall friction) or failure (peak)
  double peak_tau = 0.0;       ///< Pa, the largest window mean while turning
  double rotation = 0.0;       ///< rad turned
  double height = 0.0;         ///< m, the head's lowest point at the end
  bool steady = false;         ///< the shear stress settled (two windows within tolerance)
  bool failed = false;         ///< the shear stress fell from a peak (a shear point)
};

/// What a step measured, for summary.json.
struct StepRecord {
  std::string name;
  std::string kind;                ///< "settle", "split", "blade_traverse", "piston", "shear"
  std::string record;              ///< the summary key of its energy: "BFE", "SE" or ""
  double energy = 0.0;             ///< J, Eq. 13 from the sampled F and T (traverses); the
                                   ///< piston's work on the bed (piston steps)
  double work_check = 0.0;         ///< J, the integral of (F v + T w) dt over every time step
  double distance = 0.0;           ///< m of blade travel
  double energy_torque = 0.0;      ///< J, the torque term T/(R tan a) of Eq. 13 in `energy`
  bool converged = true;           ///< settle: the kinetic energy fell below the threshold in
                                   ///< time; piston: the set point was held by the criterion
  PistonRecord piston;             ///< piston steps
  ShearRecord shear;               ///< shear steps
};

class Step {
 public:
  virtual ~Step() = default;
  virtual std::string name() const = 0;
  /// Simulated time the step is planned to take, s (progress and ETA; a step that ends on a
  /// criterion gives its limit).
  virtual double planned_time() const = 0;
  /// Begins the step at ctx.state.step_begin: resets what it measures, adds or places its walls.
  virtual void start(RunContext& ctx) = 0;
  /// Re-creates the walls of a step that a checkpoint holds as started, before the
  /// checkpoint's simulation state is read (which carries their contact history).
  virtual void restore(RunContext& ctx) = 0;
  /// Advances the simulation to the next point where the run may save a checkpoint; true when
  /// the step is over (then ctx.state.step_begin is set to when the next step begins).
  virtual bool advance(RunContext& ctx) = 0;
  /// Fraction of the planned time done, and the progress bar's label.
  virtual double fraction(const RunContext& ctx) const = 0;
  virtual std::string label(const RunContext& ctx) const { (void)ctx; return name(); }
  /// The step's own part of a checkpoint.
  virtual void save(std::ostream& os) const = 0;
  virtual void load(std::istream& is) = 0;
  virtual StepRecord result() const = 0;
};

}  // namespace ft4dem::ft4
