#pragma once
/// The compressibility test's piston step: a vented piston (a disc of the vessel's diameter less
/// twice `piston_gap`, or the user's STL) placed `clearance` above the bed's top sphere and
/// driven under stress control (dem::LoadControl along -z) to one normal stress; the step holds
/// it until the bed stops creeping (its strain rate over the window below creep_rate, with the
/// window's mean stress within stress_tolerance of the set point) or hold_time_max, and records
/// the bed height, so compressibility = 100 (h0 - h) / h0 with h0 the split height.
/// Consecutive set points share one piston; each is one PistonStep.
#include <memory>

#include "dem/geometry/triangle_mesh.hpp"
#include "ft4/blade_traverse.hpp"
#include "ft4/step.hpp"

namespace ft4dem::ft4 {

/// The piston wall and the walls that came before it (the blade of the conditioning).
struct PistonGroup {
  dem::TriangleMesh mesh;  ///< the user's STL in the piston frame; empty for the disc
  double zmin = 0.0;       ///< m: the mesh's lowest point (its face) in the piston frame
  std::shared_ptr<const BladeGroup> blade;  ///< re-added before the piston on resume; may be null
  /// The vessel's cross-section, m^2: normal stress = axial force / area.
  static double area(const Ft4Config& c) { return M_PI * 0.25 * c.vessel_diameter * c.vessel_diameter; }
  /// Adds the piston, its face `clearance` above state.bed.top, pressing with `force` N.
  void add_piston(const Ft4Config& c, dem::Simulation& sim, const RunState& state,
                  double force) const;
  /// Height of the piston's face above the vessel base, m.
  double face_height(const dem::Simulation& sim) const;
};

/// A wall that presses down on the bed under load control (dem::LoadControl along -z): a disc
/// of `disc_radius` facing down when `mesh` is empty, else the mesh (its lowest point, `zmin`
/// in its frame, is the face); the face starts at `face_z`. Shared by the piston and the shear
/// head.
struct PressingWall {
  std::string name;
  int material = 0;
  const dem::TriangleMesh* mesh = nullptr;  ///< null or empty: the disc
  double zmin = 0.0, disc_radius = 0.0, face_z = 0.0;  ///< m
  double force = 0.0, max_speed = 0.0, band = 0.1, integral_time = 0.0;
  double grid_cell = 1e-4;  ///< m, the mesh grid's cell
};
dem::Wall pressing_wall(const PressingWall& p);

/// The piston mesh of a configuration: the user's STL (compressibility.piston_stl), or empty.
dem::TriangleMesh piston_mesh(const Ft4Config& c);

class PistonStep final : public Step {
 public:
  /// `index`: the set point (compressibility.stresses[index]); the first places the piston.
  PistonStep(const Ft4Config& c, int index, std::shared_ptr<const PistonGroup> group);
  std::string name() const override;
  double planned_time() const override;
  void start(RunContext& ctx) override;
  void restore(RunContext& ctx) override;
  bool advance(RunContext& ctx) override;
  double fraction(const RunContext& ctx) const override;
  std::string label(const RunContext& ctx) const override;
  void save(std::ostream& os) const override;
  void load(std::istream& is) override;
  StepRecord result() const override;

 private:
  double set_stress() const { return config_.compression.stresses[index_]; }
  double target_force() const { return set_stress() * PistonGroup::area(config_); }
  /// The criterion on the samples so far; sets stress_, height_ from the last window.
  bool held(double hold) ;

  const Ft4Config& config_;
  int index_;
  std::shared_ptr<const PistonGroup> group_;
  // The step's state (checkpointed).
  double t_begin_ = 0.0;         ///< s
  double h0_ = 0.0;              ///< m, the bed's height before the piston
  double z_prev_ = 0.0;          ///< m, the face at the last step (for the work)
  double work_ = 0.0;            ///< J done on the bed by the piston in this step
  double peak_ = 0.0;            ///< Pa, the largest 1 ms mean normal stress in this step
  double acc_f_ = 0.0;           ///< N summed over the current trace interval
  long acc_n_ = 0;
  double sample_f_ = 0.0;        ///< N summed over the current 1 ms sample
  long sample_n_ = 0;
  std::vector<double> samples_z_, samples_s_;  ///< per 1 ms: face height (m), mean stress (Pa)
  bool converged_ = false;
  double stress_ = 0.0, height_ = 0.0;  ///< Pa, m: means over the last window
  double mean_overlap_ = 0.0;    ///< m: mean particle-particle overlap at the end
  long contacts_ = 0;            ///< particle-particle contacts at the end
  double hold_time_ = 0.0;       ///< s the step took
  double creep_ = 0.0;           ///< 1/s: the face's speed over the last window / h0
  double surface_ = 0.0;         ///< m: the face where the bed began to carry it (0: not yet)
};

}  // namespace ft4dem::ft4
