#include "report/run_data.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "analysis/csv_table.hpp"
#include "core/error.hpp"
#include "core/trace_phase.hpp"

namespace ft4dem::report {
namespace fs = std::filesystem;

Trace read_trace(const std::string& path) {
  const auto table = analysis::CsvTable::read(path);
  const auto ct = table.column("t"), cp = table.column("phase"), ch = table.column("blade_height"),
             cf = table.column("F"), cT = table.column("T"), ce = table.column("E");
  Trace tr;
  for (std::size_t r = 0; r < table.rows(); ++r) {
    // The piston's and the shear head's rows are no blade trace (the report shows them apart).
    if (!is_traverse_phase(table.cell(r, cp))) continue;
    tr.t.push_back(table.number(r, ct));
    tr.phase.push_back(table.cell(r, cp));
    tr.blade_height.push_back(table.number(r, ch));
    tr.force.push_back(table.number(r, cf));
    tr.torque.push_back(table.number(r, cT));
    tr.energy.push_back(table.number(r, ce));
  }
  return tr;
}

VtkPoints read_vtk(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read");
  VtkPoints v;
  std::string word;
  auto fail = [&](const std::string& why) { throw InputError(path + ": not a legacy VTK file the report can read: " + why); };
  std::size_t n_points = 0;
  while (in >> word) {
    if (word == "FIELD") {
      std::string name;
      int arrays = 0;
      in >> name >> arrays;
      for (int a = 0; a < arrays; ++a) {
        std::string aname, type;
        std::size_t comps = 0, tuples = 0;
        in >> aname >> comps >> tuples >> type;
        // Point arrays may come as a FIELD block too (radius 1 N double).
        if (aname == "radius") v.radius.assign(comps * tuples, 0.0);
        for (std::size_t i = 0; i < comps * tuples; ++i) {
          double x = 0;
          in >> x;
          if (aname == "TIME" && i == 0) v.time = x;
          if (aname == "radius") v.radius[i] = x;
          if (aname == "radius") v.radius.push_back(x);  // POINT_DATA as a FIELD block
        }
      }
    } else if (word == "POINTS") {
      std::string type;
      in >> n_points >> type;
      if (!in) fail("bad POINTS line");
      v.points.resize(n_points);
      for (auto& p : v.points) in >> p[0] >> p[1] >> p[2];
      if (!in) fail("truncated POINTS");
    } else if (word == "POLYGONS") {
      std::size_t n = 0, size = 0;
      in >> n >> size;
      for (std::size_t i = 0; i < n; ++i) {
        int k = 0;
        in >> k;
        std::vector<int> ids(static_cast<std::size_t>(std::max(k, 0)));
        for (auto& id : ids) in >> id;
        if (k == 3) v.triangles.push_back({ids[0], ids[1], ids[2]});
      }
      if (!in) fail("truncated POLYGONS");
    } else if (word == "SCALARS") {
      std::string name, type;
      in >> name >> type;
      std::string rest;
      std::getline(in, rest);  // optional component count
      std::string lookup;
      in >> lookup;
      if (lookup == "LOOKUP_TABLE") in >> lookup;
      else fail("SCALARS without LOOKUP_TABLE");
      std::vector<double> values(n_points);
      for (auto& x : values) in >> x;
      if (!in) fail("truncated SCALARS " + name);
      if (name == "radius") v.radius = std::move(values);
    }
  }
  if (v.points.empty()) fail("no POINTS");
  return v;
}

std::optional<std::string> last_vtk(const std::string& run_dir, const std::string& prefix) {
  const fs::path dir = fs::path(run_dir) / "vtk";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return std::nullopt;
  std::string best;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix + "_", 0) == 0 && e.path().extension() == ".vtk" && name > best) best = name;
  }
  if (best.empty()) return std::nullopt;
  return (dir / best).string();
}

RunFolder read_run_folder(const std::string& dir) {
  RunFolder r;
  r.dir = dir;
  const fs::path d(dir);
  std::error_code ec;
  r.has_checkpoint = fs::exists(d / "checkpoint.bin", ec);
  r.has_trace = fs::exists(d / "trace.csv", ec);
  const fs::path summary = d / "summary.json";
  if (fs::exists(summary, ec)) {
    std::ifstream in(summary);
    try {
      r.summary = nlohmann::json::parse(in);
    } catch (const std::exception& e) {
      throw InputError(summary.string() + ": not valid JSON: " + e.what());
    }
    if (!r.summary.is_object()) throw InputError(summary.string() + ": not a JSON object");
    r.has_summary = true;
    r.status = r.summary.value("status", std::string("unknown"));
  } else {
    r.status = r.has_checkpoint || r.has_trace ? "running" : "missing";
  }
  return r;
}

}  // namespace ft4dem::report
