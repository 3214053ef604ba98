#pragma once
/// What the report reads from a run folder (`ft4dem run CONFIG --out DIR`): summary.json,
/// trace.csv and the last VTK snapshots. Readers only; the run's writers are in src/ft4, src/io.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ft4dem::report {

/// trace.csv: t,phase,blade_height,F,T,E (SI units), one row per trace interval.
struct Trace {
  std::vector<double> t, blade_height, force, torque, energy;
  std::vector<std::string> phase;
  bool empty() const { return t.empty(); }
};

/// Reads a trace; InputError naming file and line for a malformed row.
Trace read_trace(const std::string& path);

/// Points of a legacy ASCII VTK POLYDATA file, with the "radius" point data when present.
struct VtkPoints {
  std::vector<std::array<double, 3>> points;
  std::vector<double> radius;
  std::vector<std::array<int, 3>> triangles;  ///< POLYGONS with 3 vertices
  double time = 0;                            ///< FIELD TIME when present
};

/// Reads a legacy ASCII VTK file written by io::write_vtk_particles or write_vtk_mesh.
VtkPoints read_vtk(const std::string& path);

/// The highest-numbered DIR/vtk/<prefix>_NNNNN.vtk, if any.
std::optional<std::string> last_vtk(const std::string& run_dir, const std::string& prefix);

/// A run folder's state.
struct RunFolder {
  std::string dir;
  bool has_summary = false;
  nlohmann::json summary;       ///< summary.json
  bool has_checkpoint = false;  ///< checkpoint.bin: unfinished (running or cut off)
  bool has_trace = false;
  std::string status;           ///< summary.json "status", "running" or "missing"
};

/// Reads what exists of a run folder; a bad summary.json is an InputError.
RunFolder read_run_folder(const std::string& dir);

}  // namespace ft4dem::report
