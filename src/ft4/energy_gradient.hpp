#pragma once
/// The energy gradient of each stroke, as the FT4 shows it: the stroke's energy per unit of
/// blade travel against blade height, derived from trace.csv.
#include <string>
#include <vector>

namespace ft4dem::ft4 {

struct GradientPoint {
  std::string stage;
  double height = 0.0;    ///< m: the centre of a bin of the blade's (lowest point's) height
  double gradient = 0.0;  ///< J/m (= mJ/mm): Eq. 13 energy over the blade travel in the bin
};

/// The gradient of every stroke of a trace (the rows of trace.csv, in order), in bins of `bin`
/// m of blade height, each the energy gained in the bin over the travel in it (the trace
/// intervals whose midpoint lies in the bin), bins in the order the blade passes them. Throws
/// InputError naming the file and line of a malformed row.
std::vector<GradientPoint> energy_gradient(const std::string& trace_csv_path, double bin = 0.001);

/// energy_gradient.csv's text (units in its header).
std::string energy_gradient_csv(const std::vector<GradientPoint>& points, double bin);

}  // namespace ft4dem::ft4
