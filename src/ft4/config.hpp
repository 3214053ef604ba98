#pragma once
/// The configuration of one virtual FT4 run (`ft4dem run CONFIG.toml`): materials and
/// interactions (Table 1), vessel, bed, blade, test protocol and output. Every key is checked;
/// unknown keys are errors; resolved() gives the configuration with every default filled in.
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "dem/material.hpp"
#include "dem/simulation.hpp"
#include "ft4/blade.hpp"

namespace ft4dem::ft4 {

struct InteractionEntry {
  std::string a, b;
  dem::Interaction params;
};

/// One stroke of the blade: constant tip speed along a helix.
struct Stage {
  std::string name;             ///< e.g. "test_down"
  int direction = -1;           ///< -1 down, +1 up
  double helix_angle_deg = 5.0; ///< > 0 anticlockwise seen from above, < 0 clockwise
  double tip_speed = 0.1;       ///< m/s along the helix at the blade tip
  double duration = 4.5;        ///< s
  std::string record;           ///< "BFE", "SE" or "" (the summary key of this stroke's energy)
  int test = 0;                 ///< the programme's test this stroke belongs to (1, 2, ...; 0 none)
};

/// The compressibility test (protocol.method = "compressibility", the [compressibility] table):
/// after conditioning and the split, a vented piston replaces the blade and is driven under
/// stress control (dem::LoadControl) to each normal stress in turn, holding each until the bed
/// stops creeping; the bed height at each gives the compressibility (docs/ft4.md).
struct CompressionParams {
  std::vector<double> stresses{500.0, 1000.0, 2000.0, 4000.0, 6000.0,
                               8000.0, 10000.0, 12000.0, 15000.0};  ///< Pa, increasing
  std::string piston_stl;            ///< "" = a flat disc (the vented piston's face)
  double piston_stl_scale = 1.0;
  double piston_gap = 0.0005;        ///< m: disc radius = vessel radius - gap
  std::string piston_material;       ///< "" = the blade's material
  double clearance = 0.001;          ///< m above the bed's top sphere at the start
  double max_speed = 0.005;          ///< m/s: the controller's approach speed
  double band = 0.1;                 ///< of the set force: the speed falls linearly within it
  double integral_time = 0.0;        ///< s: the controller's integral term (0 = none)
  double hold_time_min = 0.1;        ///< s at each set point before the criterion is checked
  double hold_time_max = 2.0;        ///< s: a set point not held by then is reported unconverged
  double window = 0.05;              ///< s over which the criterion averages
  double creep_rate = 1e-3;          ///< 1/s: the bed's strain rate over the window below this
  double stress_tolerance = 0.02;    ///< the window's mean stress within this of the set point
};

/// The rotational shear cell (method "shear_cell") and the wall-friction test ("wall_friction"),
/// the [shear] table (shear.hpp).
struct ShearParams {
  double preshear_stress = 9000.0;   ///< Pa
  std::vector<double> shear_stresses{7000.0, 6000.0, 5000.0, 4000.0, 3000.0};  ///< Pa, decreasing
  std::string head_stl;              ///< "" = generated: vaned head (shear cell), flat disc (wall)
  double head_stl_scale = 1.0;
  double head_diameter = 0.048;      ///< m
  int vanes = 18;
  double vane_height = 0.002;        ///< m
  double vane_thickness = 0.001;     ///< m
  std::string head_material;         ///< "" = the blade's (the wall coupon, for wall friction)
  double clearance = 0.001;          ///< m above the top sphere at the start
  double spin = 0.5;                 ///< rad/s while shearing (tip speed = spin * radius)
  double max_speed = 0.005;          ///< m/s, the normal-load controller (dem::LoadControl)
  double band = 0.1;
  double load_time = 0.1;            ///< s at the normal stress before turning (at least)
  double load_time_max = 1.0;        ///< s: turning starts by then in any case
  double preshear_rotation_min = 0.3;  ///< rad a pre-shear turns before it may be steady
  double rotation_min = 0.05;        ///< rad a shear point turns before a failure is accepted
  double rotation_max = 1.0;         ///< rad: a point ends by then
  double window = 0.1;               ///< s: the moving window of the shear stress
  double steady_tolerance = 0.03;    ///< two consecutive windows' means within this: steady
  double failure_drop = 0.05;        ///< shear: failure when tau falls this far below its peak
  double stress_tolerance = 0.02;    ///< of the set normal stress, to begin turning
};

struct Ft4Config {
  std::string file;  ///< where it was read from (for messages and relative paths)
  // [simulation]
  double time_step = 0.0;            ///< s; 0 = time_step_fraction of the Rayleigh time
  double time_step_fraction = 0.1;
  Vec3 gravity{0.0, 0.0, -9.81};
  dem::SimulationOptions sim;        ///< law switches, skin, overlap limit
  // [materials], [[interactions]]
  std::vector<dem::Material> materials;
  std::vector<InteractionEntry> interactions;
  // [vessel]
  double vessel_diameter = 0.05;     ///< m (inside)
  double vessel_height = 0.09;       ///< m
  std::string vessel_material = "vessel";
  // [bed]
  std::string bed_material = "particle";
  double diameter_min = 0.004, diameter_max = 0.004;  ///< m; equal for one size
  long count = 1700;                 ///< spheres inserted (0: from target_height)
  double target_height = 0.0;        ///< m; > 0: insert enough to reach it after settling
  double solid_fraction_estimate = 0.58;  ///< used with target_height
  long seed = 1;
  double settle_speed = 0.005;       ///< m/s: settled when kinetic energy < 1/2 M v^2
  double settle_time_min = 0.1;      ///< s
  double settle_time_max = 1.5;      ///< s
  bool split = true;                 ///< a loaded bed is split only when `split` is given
  bool split_given = false;          ///< `split` appears in the configuration
  double split_height = 0.05;        ///< m, the bed height after the split
  std::string bed_save;              ///< path to save the prepared bed ("" none): .csv = table
  std::string bed_load;              ///< a bed to test instead of preparing one ("" prepare):
                                     ///< .csv or LIGGGHTS dump = particle table, else binary
  double bed_load_max_overlap = 0.05;  ///< of the radius: how far a loaded sphere may overlap
  /// Whether the run splits its bed: a prepared bed by default, a loaded one only when asked.
  bool splits() const { return bed_load.empty() ? split : split_given && split; }
  // [blade]
  std::string blade_material = "blade";
  std::string blade_stl;             ///< "" = generated from blade parameters
  double blade_stl_scale = 1.0;
  Vec3 blade_stl_translate{};
  Vec3 blade_stl_rotate_axis{0.0, 0.0, 1.0};
  double blade_stl_rotate_angle = 0.0;  ///< rad
  BladeParams blade;
  std::string blade_resolution = "coarse";  ///< "coarse" (~1k triangles) or "fine" (~10k)
  double blade_clearance = 0.001;    ///< m between the blade's lowest point and the bed top
  // [protocol]
  std::vector<Stage> stages;
  /// "" (method = "stages": the [[protocol.stages]] listed, or the single test),
  /// "stability_vfr": the FT4's stability and variable flow rate method, its stages generated, or
  /// "compressibility": a conditioning cycle, the split and the piston's set points.
  std::string protocol_method;
  double tip_speed = 0.1;            ///< m/s: the default stages' and the method's reference speed
  double helix_angle_deg = 5.0;      ///< deg
  double stroke_duration = 4.5;      ///< s of one stroke at tip_speed
  bool conditioning = false;         ///< a conditioning cycle before each test
  int stability_tests = 7;           ///< stability_vfr: repeat tests at tip_speed (1..7)
  std::vector<double> flow_rate_tip_speeds{0.1, 0.07, 0.04, 0.01};  ///< m/s, stability_vfr
  CompressionParams compression;     ///< method = "compressibility"
  ShearParams shear;                 ///< method = "shear_cell" or "wall_friction"
  /// method = "compressibility" on a prepared bed with conditioning: the settled bed is split
  /// after the conditioning cycle (as the instrument does), not right after the settling.
  bool split_after_conditioning() const {
    return (protocol_method == "compressibility" || shears()) && conditioning && bed_load.empty() &&
           splits();
  }
  bool shears() const { return protocol_method == "shear_cell" || protocol_method == "wall_friction"; }
  // [output]
  double trace_interval = 1e-3;      ///< s
  double vtk_interval = 0.5;         ///< s of simulated time; 0 = no VTK
  double checkpoint_interval = 60.0; ///< s of wall time; 0 = no checkpoints

  /// Folder that relative paths (blade.stl, bed.load, bed.save) are relative to: the top-level
  /// key `base_dir` when given (the study runner sets it to the base configuration's folder, as
  /// point configurations live elsewhere), else the folder of this file.
  std::string base_dir;

  int material_index(const std::string& name) const;
  /// A path of the configuration, resolved against base_dir (absolute paths unchanged).
  std::string resolve_path(const std::string& path) const;
  double blade_radius() const { return 0.5 * blade.diameter; }
  const std::string& head_material() const {
    return shear.head_material.empty() ? blade_material : shear.head_material;
  }
  const std::string& piston_material() const {
    return compression.piston_material.empty() ? blade_material : compression.piston_material;
  }
};

/// Reads and checks a run configuration.
Ft4Config read_ft4_config(const std::string& path);
/// Reads from an already parsed TOML table (the study runner overrides values in the tree).
Ft4Config read_ft4_config(const toml::table& doc, const std::string& path);

/// The stages of the stability and variable flow rate method (protocol.method =
/// "stability_vfr"): before each test a conditioning cycle (down and up at -helix, tip_speed,
/// stroke_duration) when `conditioning`; tests 1..stability_tests at tip_speed, then one test at
/// each of flow_rate_tip_speeds; a test is a down stroke at +helix and an up stroke at -helix over
/// the same travel (duration stroke_duration * tip_speed / v). The last stability test's down
/// stroke records "BFE", the up strokes of the last two record "SE" (their mean is SE_J).
std::vector<Stage> stability_vfr_stages(const Ft4Config& c);

/// The configuration as TOML with every default filled in (units in comments).
std::string resolved_toml(const Ft4Config& c);

}  // namespace ft4dem::ft4
