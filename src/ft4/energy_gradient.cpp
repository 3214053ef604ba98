#include "ft4/energy_gradient.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "core/error.hpp"
#include "core/trace_phase.hpp"

namespace ft4dem::ft4 {

namespace {

struct Row {
  std::string stage;
  double h = 0.0, e = 0.0;
};

std::vector<Row> read_rows(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw InputError(path + ": cannot open the trace");
  std::vector<Row> rows;
  std::string line;
  long n = 0;
  bool header = false;
  while (std::getline(f, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      if (line != "t,phase,blade_height,F,T,E")
        throw InputError(path + ":" + std::to_string(n) +
                         ": expected the header t,phase,blade_height,F,T,E");
      header = true;
      continue;
    }
    std::stringstream ss(line);
    std::string cell[6];
    int k = 0;
    for (; k < 6 && std::getline(ss, cell[k], ','); ++k) {
    }
    try {
      if (k != 6) throw std::invalid_argument("columns");
      // The piston's and the shear head's phases are no traverse: no gradient.
      if (is_traverse_phase(cell[1]))
        rows.push_back({cell[1], std::stod(cell[2]), std::stod(cell[5])});
    } catch (const std::exception&) {
      throw InputError(path + ":" + std::to_string(n) + ": expected 6 columns t,phase,blade_height,"
                       "F,T,E with numbers in blade_height and E");
    }
  }
  return rows;
}

}  // namespace

std::vector<GradientPoint> energy_gradient(const std::string& path, double bin) {
  const std::vector<Row> rows = read_rows(path);
  std::vector<GradientPoint> out;
  std::size_t a = 0;
  double h_prev_end = NAN;  // the blade height where the previous stroke ended
  while (a < rows.size()) {
    std::size_t b = a;
    while (b < rows.size() && rows[b].stage == rows[a].stage) ++b;
    // Intervals [a, b): the first starts where the previous stroke ended (the blade moves on
    // continuously), or, for the first stroke, one interval's travel before its first row.
    double h0 = h_prev_end;
    if (std::isnan(h0)) h0 = b - a > 1 ? 2.0 * rows[a].h - rows[a + 1].h : rows[a].h;
    std::map<long, std::pair<double, double>> bins;  // bin -> (energy, travel)
    std::vector<long> order;
    double e0 = 0.0;
    for (std::size_t k = a; k < b; ++k) {
      const double dh = std::fabs(rows[k].h - h0), de = rows[k].e - e0;
      const long i = static_cast<long>(std::floor(0.5 * (rows[k].h + h0) / bin));
      if (!bins.count(i)) order.push_back(i);
      bins[i].first += de;
      bins[i].second += dh;
      h0 = rows[k].h;
      e0 = rows[k].e;
    }
    for (long i : order) {
      const auto& [e, dh] = bins[i];
      if (dh > 0.0) out.push_back({rows[a].stage, (i + 0.5) * bin, e / dh});
    }
    h_prev_end = rows[b - 1].h;
    a = b;
  }
  return out;
}

std::string energy_gradient_csv(const std::vector<GradientPoint>& points, double bin) {
  std::ostringstream o;
  o.precision(10);
  o << "# ft4dem energy gradient, from trace.csv. units: blade_height m (the centre of a "
    << bin * 1000.0 << " mm bin of the height of the blade's lowest point above the vessel "
    << "base); energy_gradient J/m (= mJ/mm, the FT4's unit): the stroke's Eq. 13 energy gained "
    << "in the bin over the blade travel in it\nstage,blade_height,energy_gradient\n";
  for (const auto& p : points) o << p.stage << ',' << p.height << ',' << p.gradient << '\n';
  return o.str();
}

}  // namespace ft4dem::ft4
