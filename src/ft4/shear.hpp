#pragma once
/// The rotational shear cell (protocol.method = "shear_cell") and the wall-friction test
/// ("wall_friction"): a head — a vaned shear head, a flat disc of the wall's material, or the
/// user's STL — held at a normal stress by load control (dem::LoadControl along -z) and turned
/// about the vessel axis by its spin, the shear stress from its torque, tau = 3 T / (2 pi R^3)
/// (a uniform stress over a disc of radius R). One ShearStep is one point of the sequence:
/// bring the head to its normal stress without turning, then turn it until the shear stress is
/// steady (pre-shear, and every wall-friction point) or has passed its peak (a shear point of
/// the shear cell: the failure stress). The yield locus, its Mohr circles and the wall friction
/// angles are formed from the points (shear_analysis).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dem/geometry/triangle_mesh.hpp"
#include "ft4/blade_traverse.hpp"
#include "ft4/step.hpp"

namespace ft4dem::ft4 {

/// A vaned shear head in its own frame: a disc plate of `diameter` whose lower face is at
/// z = vane_height, with `vanes` radial vanes (from 0.2 of the radius to the rim) of
/// `vane_height` and `vane_thickness` below it; the vanes' lower edges at z = 0.
dem::TriangleMesh make_shear_head(double diameter, int vanes, double vane_height,
                                  double vane_thickness);

/// The head of a configuration: the user's STL, the vaned head (shear cell) or empty (a flat
/// disc: wall friction).
dem::TriangleMesh shear_head_mesh(const Ft4Config& c);

struct ShearGroup {
  dem::TriangleMesh mesh;  ///< empty: the flat disc
  double zmin = 0.0;       ///< m: the mesh's lowest point in the head frame
  std::shared_ptr<const BladeGroup> blade;  ///< walls before it (conditioning); may be null
  double radius(const Ft4Config& c) const;  ///< m: the head's radius (tau's R)
  double area(const Ft4Config& c) const;    ///< m^2: pi R^2, normal stress = force / area
  void add_head(const Ft4Config& c, dem::Simulation& sim, const RunState& st, double force) const;
};

class ShearStep final : public Step {
 public:
  enum class Kind { preshear, shear };
  /// `index`: this point's place in the sequence (0 places the head).
  ShearStep(const Ft4Config& c, int index, Kind kind, double stress,
            std::shared_ptr<const ShearGroup> group);
  std::string name() const override;
  double planned_time() const override;
  void start(RunContext& ctx) override;
  void restore(RunContext& ctx) override;
  bool advance(RunContext& ctx) override;
  double fraction(const RunContext& ctx) const override;
  void save(std::ostream& os) const override;
  void load(std::istream& is) override;
  StepRecord result() const override;

 private:
  const Ft4Config& config_;
  int index_;
  Kind kind_;
  double stress_set_;
  std::shared_ptr<const ShearGroup> group_;
  // State (checkpointed).
  double t_begin_ = 0.0;       ///< s
  double t_spin_ = -1.0;       ///< s: when the head began to turn (< 0: not yet)
  double acc_f_ = 0.0, acc_t_ = 0.0;  ///< N, N m over the current trace interval
  long acc_n_ = 0;
  double sample_f_ = 0.0, sample_t_ = 0.0;
  long sample_n_ = 0;
  std::vector<double> sigma_, tau_;  ///< Pa per 1 ms sample (since the head began to turn)
  std::vector<double> load_sigma_;   ///< Pa per 1 ms sample while it was brought to its stress
  double peak_ = 0.0;          ///< Pa: the largest window mean of tau
  double result_tau_ = 0.0, result_sigma_ = 0.0, rotation_ = 0.0, height_ = 0.0;
  bool steady_ = false, failed_ = false;
};

/// The yield locus of a shear cell run (ASTM D7891 as the FT4 reports it): a straight line
/// tau = c + sigma tan(phi) fitted by least squares to the shear points' failure stresses, the
/// unconfined yield strength (the Mohr circle through the origin tangent to it) and the major
/// principal stress (the circle through the pre-shear point tangent to it), FFC = MPS / UYS.
struct YieldLocus {
  int points = 0;
  double cohesion = 0.0;           ///< Pa, the intercept c
  double cohesion_ci95 = 0.0;      ///< Pa, half-width of its 95% interval (t, n - 2 dof)
  double slope = 0.0;              ///< tan(phi)
  double phi_deg = 0.0;            ///< angle of internal friction (the locus's slope)
  double preshear_sigma = 0.0, preshear_tau = 0.0;  ///< Pa, the mean over the pre-shears
  double uys = 0.0;                ///< Pa, unconfined yield strength sigma_c
  double mps = 0.0;                ///< Pa, major principal stress sigma_1
  bool mps_through_tangent = false;  ///< the pre-shear point lay above the locus: sigma_1 from
                                     ///< the circle tangent at it to a line of the locus's slope
  std::optional<double> ffc;       ///< MPS / UYS (none when UYS <= 0: free flowing)
  double r2 = 0.0;
};
YieldLocus yield_locus(const std::vector<StepRecord>& shear_records);

}  // namespace ft4dem::ft4
