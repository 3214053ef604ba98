#include "report/report.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#include "analysis/analyze.hpp"
#include "analysis/summary.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "io/vtk.hpp"
#include "report/figures.hpp"
#include "report/gnuplot.hpp"
#include "report/html.hpp"
#include "report/run_data.hpp"
#include "report/sections.hpp"

namespace ft4dem::report {
namespace fs = std::filesystem;
namespace {

using analysis::CsvTable;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

std::string fixed(double v, int d) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", d, v);
  return b;
}

bool csv_has_bfe(const fs::path& p) {
  try {
    return CsvTable::read(p.string()).has("BFE");
  } catch (const std::exception&) {
    return false;
  }
}

std::string now_text() {
  const auto t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char b[64];
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M", std::localtime(&t));
  return b;
}

/// Analysis options for a table whose factor columns are `names` (the paper's five by default).
analysis::AnalyzeOptions options_for(const std::vector<std::string>& names,
                                     const std::map<std::string, std::string>& units) {
  analysis::AnalyzeOptions o;
  if (names.empty()) return o;
  std::vector<analysis::FactorEncoding> chosen;
  const auto paper = analysis::paper_factors("paper");
  for (const auto& n : names) {
    bool found = false;
    for (const auto& f : paper)
      if (f.name == n) chosen.push_back(f), found = true;
    if (!found) {
      const auto u = units.find(n);
      chosen.push_back({n, n, u != units.end() ? u->second : "1", false, false, 0, 0});
    }
  }
  o.factors = chosen;
  return o;
}

/// Factors entered as log10 by the analysis but not named by the paper: none by default; a
/// factor whose levels span two decades or more gets a log scale in the effect plots.
void mark_log_levels(std::vector<FactorInfo>& fs) {
  for (auto& f : fs)
    if (!f.log && f.low > 0 && f.high / f.low >= 100) {
      f.log = true;
      f.centre = std::sqrt(f.low * f.high);
    }
}

std::string facts_html(const std::vector<std::pair<std::string, std::string>>& facts) {
  std::string o = "<dl class=\"facts\">\n";
  for (const auto& [k, v] : facts) o += "<dt>" + escape(k) + "</dt><dd>" + v + "</dd>\n";
  return o + "</dl>\n";
}

std::string levels_table(const std::vector<FactorInfo>& fs) {
  analysis::SummaryTable t;
  t.title = "Factors and levels";
  t.header = {"factor", "unit", "low (−1)", "centre (0)", "high (+1)", "scale"};
  for (const auto& f : fs)
    t.rows.push_back({f.name, f.unit, fmt_g(f.low), fmt_g(f.centre, 4), fmt_g(f.high), f.log ? "log" : "linear"});
  return table_html(t, {}, true);
}

void problems_box(HtmlPage& page, const std::vector<std::string>& problems) {
  if (problems.empty()) return;
  std::string h = "<strong>This report is partial.</strong><ul>\n";
  for (const auto& p : problems) h += "<li>" + escape(p) + "</li>\n";
  page.callout("warning", h + "</ul>");
}

/// The page's head lines: source, when, version.
std::string subtitle(const std::string& what, const std::string& dir) {
  return "<p class=\"subtitle\">" + escape(what) + " <code>" + escape(dir) + "</code> — made " + now_text() +
         " by ft4dem " + escape(VERSION) + "; figures by gnuplot; Wilkinson et al. (2017), Comput. Chem. "
         "Eng. 97, 161-174, §3.3-4.</p>\n";
}

struct Run {
  std::string label;
  RunFolder folder;
};

std::vector<TraceSeries> traces_of(const std::vector<Run>& runs, std::vector<std::string>& problems) {
  std::vector<TraceSeries> out;
  for (const auto& r : runs) {
    const fs::path p = fs::path(r.folder.dir) / "trace.csv";
    try {
      out.push_back({r.label, read_trace(p.string())});
    } catch (const InputError& e) {
      problems.push_back(std::string("trace of ") + r.label + " not shown: " + e.what());
    }
  }
  return out;
}

std::string summary_table_html(const nlohmann::json& s) {
  analysis::SummaryTable t;
  t.title = "Run summary (summary.json)";
  t.header = {"quantity", "value", "unit"};
  const nlohmann::json units = s.value("units", nlohmann::json::object());
  const std::vector<std::pair<std::string, std::string>> keys = {
      {"status", ""}, {"BFE_J", "J"}, {"SE_J", "J"}, {"BFE_mJ_per_g", "mJ/g"}, {"SE_mJ_per_g", "mJ/g"},
      {"bed_mass_kg", "kg"}, {"bed_height_m", "m"}, {"bulk_density_kg_per_m3", "kg/m3"},
      {"particles", ""}, {"particles_inserted", ""}, {"settled", ""}, {"time_step_s", "s"}, {"steps", ""},
      {"wall_time_s", "s"}, {"threads", ""}, {"blade_triangles", ""}, {"ft4dem_version", ""}, {"config", ""}};
  for (const auto& [k, unit] : keys) {
    if (!s.contains(k)) continue;
    const auto& v = s[k];
    std::string text = v.is_number_float() ? fmt_g(v.get<double>()) : v.is_string() ? v.get<std::string>() : v.dump();
    t.rows.push_back({k, text, unit});
  }
  std::string html = table_html(t);
  if (s.contains("stages") && s["stages"].is_array()) {
    analysis::SummaryTable st;
    st.title = "Strokes";
    st.header = {"stage", "record", "energy (J)", "work check ∫(Fv+Tω)dt (J)", "distance (m)"};
    for (const auto& x : s["stages"])
      st.rows.push_back({x.value("name", ""), x.value("record", ""), fmt_g(x.value("energy_J", NAN)),
                         fmt_g(x.value("work_check_J", NAN)), fmt_g(x.value("distance_m", NAN))});
    html += table_html(st);
  }
  if (s.contains("programme") && s["programme"].is_object()) {
    const auto& p = s["programme"];
    analysis::SummaryTable it;
    it.title = "Stability and variable flow rate method (summary.json programme)";
    it.header = {"index", "value", "unit", "definition"};
    const nlohmann::json defs = p.value("definitions", nlohmann::json::object());
    const nlohmann::json why = p.value("not_formed", nlohmann::json::object());
    for (const auto& [k, unit] : std::vector<std::pair<std::string, std::string>>{
             {"BFE_J", "J"}, {"SI", "1"}, {"FRI", "1"}, {"SE_J", "J"}, {"SE_mJ_per_g", "mJ/g"},
             {"CBD_kg_per_m3", "kg/m3"}}) {
      const std::string name = k.substr(0, k.find('_'));
      const std::string value = p.contains(k) && p[k].is_number()
                                    ? fmt_g(p[k].get<double>())
                                    : "not formed: " + why.value(name, std::string("?"));
      it.rows.push_back({k, value, unit, defs.value(k, "")});
    }
    html += table_html(it);
    analysis::SummaryTable tt;
    tt.title = "Tests";
    tt.header = {"test", "series", "tip speed (m/s)", "down energy (J)", "up energy (J)"};
    for (const auto& x : p.value("tests", nlohmann::json::array()))
      tt.rows.push_back({x.value("test", nlohmann::json()).dump(), x.value("series", ""),
                         fmt_g(x.value("tip_speed_m_per_s", NAN)), fmt_g(x.value("down_J", NAN)),
                         fmt_g(x.value("up_J", NAN))});
    html += table_html(tt);
  }
  return html;
}

/// Vessel diameter from config.resolved.toml (or config.toml); 0.05 m when unknown.
double vessel_diameter(const std::string& run_dir) {
  for (const char* name : {"config.resolved.toml", "config.toml"}) {
    const std::string text = read_text(fs::path(run_dir) / name);
    std::istringstream in(text);
    bool in_vessel = false;
    for (std::string line; std::getline(in, line);) {
      line = trim(line);
      if (!line.empty() && line[0] == '[') in_vessel = line == "[vessel]";
      else if (in_vessel && line.rfind("diameter", 0) == 0) {
        const auto eq = line.find('=');
        if (eq != std::string::npos) {
          try {
            return std::stod(line.substr(eq + 1));
          } catch (const std::exception&) {
          }
        }
      }
    }
  }
  return 0.05;
}

// ---------------------------------------------------------------------------- single run

ReportOutcome run_report(const std::string& dir, const std::string& out_dir, Gnuplot& gp) {
  ReportOutcome out;
  out.kind = FolderKind::run;
  const RunFolder rf = read_run_folder(dir);
  std::vector<std::string> problems;
  if (!rf.has_summary) {
    out.completeness = Completeness::running;
    problems.push_back(rf.has_checkpoint
                           ? "the run is not finished (checkpoint.bin present: running, or cut off — run the same "
                             "`ft4dem run` command again to resume); the summary is missing, traces so far are shown"
                           : "no summary.json: the run is not finished or failed (see its log)");
  } else if (rf.status != "ok") {
    out.completeness = Completeness::partial;
    problems.push_back("summary.json status is '" + rf.status + "'");
  }
  HtmlPage page("ft4dem run report");
  page.subtitle(subtitle("Run folder", dir));
  FigureSink sink(gp);
  page.section("summary", "Summary");
  if (rf.has_summary) page.raw(summary_table_html(rf.summary));
  else page.paragraph("No summary yet.");
  page.section("traces", "Force, torque and energy (Fig. 3)");
  std::vector<std::string> tp;
  const auto traces = rf.has_trace ? traces_of({{"this run", rf}}, tp) : std::vector<TraceSeries>{};
  for (const auto& p : tp) problems.push_back(p);
  if (!traces.empty()) {
    Figure f = trace_figure("trace", traces);
    f.caption = "Axial force, torque and flow energy (Eq. 13, cumulative within each stroke) on the blade against "
                "time since the start of the test; the dashed line marks the change from the down to the up stroke.";
    page.raw(sink.html(f));
  } else {
    page.paragraph("No trace.csv in this folder.");
  }
  page.section("gradient", "Energy gradient");
  {
    // energy_gradient.csv: stage,blade_height,energy_gradient (m, J/m = mJ/mm).
    std::vector<GradientCurve> curves;
    std::istringstream in(read_text(fs::path(dir) / "energy_gradient.csv"));
    for (std::string line; std::getline(in, line);) {
      if (line.empty() || line[0] == '#' || line.rfind("stage,", 0) == 0) continue;
      const auto a = line.find(','), b = line.rfind(',');
      if (a == std::string::npos || b == a) continue;
      try {
        const double h = std::stod(line.substr(a + 1, b - a - 1)), g = std::stod(line.substr(b + 1));
        const std::string stage = line.substr(0, a);
        if (curves.empty() || curves.back().stage != stage) curves.push_back({stage, {}, {}});
        curves.back().height.push_back(h);
        curves.back().gradient.push_back(g);
      } catch (const std::exception&) {
        problems.push_back("energy_gradient.csv: unreadable row \"" + line + "\"");
      }
    }
    if (!curves.empty()) {
      Figure f = energy_gradient_figure("gradient", curves);
      f.caption = "The energy per unit of blade travel (Eq. 13 energy gained in each 1 mm of blade height over "
                  "the travel in it; energy_gradient.csv) against the height of the blade's lowest point, one "
                  "curve per stroke, as the FT4 reports it.";
      page.raw(sink.html(f));
    } else {
      page.paragraph("No energy_gradient.csv in this folder (runs before it was written have none).");
    }
  }
  if (rf.has_summary && rf.summary.contains("compressibility") &&
      rf.summary["compressibility"].is_object()) {
    const auto& c = rf.summary["compressibility"];
    page.section("compressibility", "Compressibility");
    analysis::SummaryTable t;
    t.title = "Compressibility test (summary.json compressibility; split height " +
              fmt_g(c.value("reference_height_m", NAN)) + " m, surface found at " +
              fmt_g(c.value("surface_height_m", NAN)) + " m)";
    t.header = {"set stress (Pa)", "normal stress (Pa)", "overshoot (%)", "height (m)",
                "compressibility (%)", "from the surface (%)", "hold (s)", "held",
                "mean overlap / d"};
    CompressibilityCurve curve;
    for (const auto& x : c.value("points", nlohmann::json::array())) {
      t.rows.push_back({fmt_g(x.value("set_stress_Pa", NAN)), fmt_g(x.value("normal_stress_Pa", NAN)),
                        fmt_g(x.value("overshoot_percent", NAN), 3), fmt_g(x.value("height_m", NAN)),
                        fmt_g(x.value("compressibility_percent", NAN), 4),
                        fmt_g(x.value("compressibility_from_surface_percent", NAN), 4),
                        fmt_g(x.value("hold_time_s", NAN), 3),
                        x.value("converged", false) ? "yes" : "no (still creeping)",
                        fmt_g(x.value("mean_overlap_per_diameter", NAN), 3)});
      curve.stress.push_back(x.value("normal_stress_Pa", NAN));
      curve.from_split.push_back(x.value("compressibility_percent", NAN));
      curve.from_surface.push_back(x.value("compressibility_from_surface_percent", NAN));
    }
    page.raw(table_html(t));
    if (!curve.stress.empty()) {
      Figure f = compressibility_figure("compressibility", curve);
      f.caption = "Compressibility of the bed under the stress-controlled piston at each normal stress (the "
                  "piston's force over the vessel's cross-section), from the split height (the instrument's "
                  "definition) and from the surface where the piston first met the bed.";
      page.raw(sink.html(f));
    }
  }
  for (const char* key : {"shear_cell", "wall_friction"}) {
    if (!rf.has_summary || !rf.summary.contains(key) || !rf.summary[key].is_object()) continue;
    const auto& c = rf.summary[key];
    const bool cell = std::string(key) == "shear_cell";
    page.section(key, cell ? "Shear cell" : "Wall friction");
    analysis::SummaryTable t;
    t.title = std::string(cell ? "Shear cell" : "Wall friction") + " points (summary.json " + key + ")";
    t.header = {"point", "kind", "normal stress (Pa)", "shear stress (Pa)", "rotation (rad)",
                cell ? "failed" : "wall friction angle (deg)", "inertial number"};
    LocusPlot plot;
    plot.title = cell ? "Yield locus" : "Wall yield locus";
    bool first = true;
    for (const auto& x : c.value("points", nlohmann::json::array())) {
      const std::string kind = x.value("kind", "");
      t.rows.push_back({x.value("name", ""), kind, fmt_g(x.value("normal_stress_Pa", NAN)),
                        fmt_g(x.value("shear_stress_Pa", NAN)), fmt_g(x.value("rotation_rad", NAN), 3),
                        cell ? (x.value("failed", false) ? "yes" : "no")
                             : fmt_g(x.value("wall_friction_angle_deg", NAN), 4),
                        fmt_g(x.value("inertial_number", NAN), 3)});
      const bool fitted = cell ? kind == "shear" : !first;
      (fitted ? plot.sigma : plot.pre_sigma).push_back(x.value("normal_stress_Pa", NAN));
      (fitted ? plot.tau : plot.pre_tau).push_back(x.value("shear_stress_Pa", NAN));
      first = false;
    }
    page.raw(table_html(t));
    const auto l = c.value(cell ? "yield_locus" : "wall_yield_locus", nlohmann::json::object());
    analysis::SummaryTable lt;
    lt.title = cell ? "Yield locus and Mohr circles" : "Wall yield locus";
    lt.header = {"quantity", "value"};
    for (const auto& [k, v] : l.items())
      if (k != "definitions") lt.rows.push_back({k, v.is_number() ? fmt_g(v.get<double>()) : v.dump()});
    page.raw(table_html(lt));
    plot.intercept = l.value(cell ? "cohesion_Pa" : "adhesion_Pa", 0.0);
    plot.slope = l.value("slope", 0.0);
    Figure f = locus_figure(std::string(key) + "_locus", plot);
    f.caption = cell ? "Failure shear stress of each shear point and the pre-shear points against the normal "
                       "stress, with the least-squares yield locus."
                     : "Steady shear stress of the disc at each normal stress (the first, the pre-shear, "
                       "apart), with the wall yield locus.";
    page.raw(sink.html(f));
  }
  page.section("bed", "The bed");
  if (const auto pv = last_vtk(dir, "particles")) {
    try {
      const VtkPoints particles = read_vtk(*pv);
      std::optional<VtkPoints> blade;
      const std::string bname = fs::path(*pv).filename().string().replace(0, 9, "blade");
      const fs::path bpath = fs::path(*pv).parent_path() / bname;
      if (fs::exists(bpath)) blade = read_vtk(bpath.string());
      Figure f = bed_figure("bed", particles, blade ? &*blade : nullptr, vessel_diameter(dir));
      f.caption = escape(std::to_string(particles.points.size())) + " particles at t = " + fmt_g(particles.time, 4) +
                  " s (" + escape(fs::path(*pv).filename().string()) + "), coloured by height" +
                  (blade ? ", with the blade" : "") + "; the grey circle is the vessel wall at the base.";
      page.raw(sink.html(f));
    } catch (const InputError& e) {
      problems.push_back(std::string("bed picture not drawn: ") + e.what());
    }
  } else {
    page.paragraph("No particle snapshots (vtk/particles_*.vtk) in this folder.");
  }
  if (fs::exists(fs::path(dir) / "config.resolved.toml"))
    page.raw("<details><summary>The configuration it ran with (config.resolved.toml)</summary><pre>" +
             escape(read_text(fs::path(dir) / "config.resolved.toml")) + "</pre></details>\n");
  out.figures = sink.drawn;
  out.figures_failed = sink.failed;
  if (sink.failed) problems.push_back(std::to_string(sink.failed) + " figure(s) not drawn: " + sink.first_error);
  out.problems = problems;
  if (!problems.empty() && out.completeness == Completeness::complete) out.completeness = Completeness::partial;
  out.path = write_page(page, problems, out_dir);
  return out;
}

// ---------------------------------------------------------------- analysis (study, table)

/// Runs the analysis; on bad input returns nullopt with the message in problems.
std::optional<analysis::AnalysisResults> try_analyze(const CsvTable& table, const analysis::AnalyzeOptions& o,
                                                     std::vector<std::string>& problems) {
  try {
    return analysis::analyze(table, o);
  } catch (const InputError& e) {
    problems.push_back(std::string("the analysis could not run: ") + e.what());
    return std::nullopt;
  }
}

void analysis_sections(HtmlPage& page, FigureSink& sink, const AnalysisView& view, int first_section,
                       const std::vector<Alias>& aliases, const std::string& traces_html) {
  (void)first_section;
  page.section("models", "Fitted models (Tables 4-5)");
  add_models(page, view);
  page.section("figures", "Figures");
  page.subsection("Force, torque and energy against time (Fig. 3)");
  page.raw(traces_html);
  add_analysis_figures(page, sink, view);
  page.section("findings", "Which parameters drive BFE and SE");
  add_findings(page, view, aliases);
}

ReportOutcome table_report(const std::string& dir, const std::string& table_path, const std::string& out_dir,
                           Gnuplot& gp) {
  ReportOutcome out;
  out.kind = FolderKind::table;
  std::vector<std::string> problems;
  const CsvTable table = CsvTable::read(table_path);
  const auto units = read_units_line(table_path);
  analysis::AnalyzeOptions o;
  o.designs = analysis::design_names(table, o);
  auto factors = factor_infos(table, o.factors, units);
  mark_log_levels(factors);
  HtmlPage page("ft4dem report: " + fs::path(table_path).filename().string());
  page.subtitle(subtitle("Results table", table_path));
  FigureSink sink(gp);
  const auto res = try_analyze(table, o, problems);
  page.section("what", "What was run");
  std::vector<std::pair<std::string, std::string>> facts = {
      {"source", "<code>" + escape(table_path) + "</code>"},
      {"runs", std::to_string(table.rows())},
      {"columns", escape([&] {
         std::string s;
         for (const auto& h : table.header()) s += (s.empty() ? "" : ", ") + h;
         return s;
       }())}};
  if (res)
    for (const auto& d : res->designs) {
      std::string rows;
      for (long r : d.rows) {
        if (!rows.empty()) rows += ' ';
        rows += std::to_string(r);
      }
      facts.push_back({"design " + d.name, std::to_string(d.rows.size()) + " runs (rows " + escape(rows) + ")"});
    }
  facts.push_back({"simulations", "none in this folder: a results table only (no traces, no run settings)"});
  page.raw(facts_html(facts));
  page.raw(levels_table(factors));
  page.section("results", "Results (Table 3)");
  page.raw(results_table_html(table, factors, o.responses, units));
  if (res) {
    AnalysisView view{table, *res, factors, {}, {}};
    view.caveats.push_back("The designs are row selections of the table (its <code>designs</code> column); "
                           "see docs/analysis.md for the selection and the paper's errata.");
    const auto aliases = find_aliases(table, *res, factors);
    analysis_sections(page, sink, view, 3, aliases,
                      "<p>Not available: a results table has no force or torque traces (they are in each run's "
                      "<code>trace.csv</code>; report a study folder to see them).</p>\n");
  } else {
    out.completeness = Completeness::partial;
  }
  out.figures = sink.drawn;
  out.figures_failed = sink.failed;
  if (sink.failed) problems.push_back(std::to_string(sink.failed) + " figure(s) not drawn: " + sink.first_error);
  if (!problems.empty() && out.completeness == Completeness::complete) out.completeness = Completeness::partial;
  out.problems = problems;
  out.path = write_page(page, problems, out_dir);
  (void)dir;
  return out;
}

}  // namespace

std::string write_page(const HtmlPage& page, const std::vector<std::string>& problems, const std::string& out_dir) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir + ": cannot create the output folder: " + ec.message());
  std::string html = page.str();
  if (!problems.empty()) {
    HtmlPage box("");
    problems_box(box, problems);
    const std::string b = box.str();
    const auto a = b.find("<div class=\"callout");
    const auto e = b.find("</div>", a);
    auto at = html.find("<nav class=\"toc\">");
    if (at == std::string::npos) at = html.find("</h1>") + 6;
    if (a != std::string::npos) html.insert(at, b.substr(a, e + 6 - a) + "\n");
  }
  const std::string path = (fs::path(out_dir) / "report.html").string();
  io::write_file_atomic(path, html);
  return path;
}

Detected detect(const std::string& dir) {
  const fs::path d(dir);
  std::error_code ec;
  if (!fs::exists(d, ec)) throw InputError(dir + ": no such folder");
  if (!fs::is_directory(d, ec)) {
    if (d.extension() == ".csv") return {FolderKind::table, d.string()};
    throw InputError(dir + ": not a folder (give a study folder, a run folder or a folder with a results table)");
  }
  if (fs::exists(d / "calibration.json", ec)) return {FolderKind::calibration, ""};
  if (fs::exists(d / "design.csv", ec)) return {FolderKind::study, ""};
  if (fs::exists(d / "summary.json", ec) || fs::exists(d / "trace.csv", ec) || fs::exists(d / "checkpoint.bin", ec))
    return {FolderKind::run, ""};
  if (fs::exists(d / "results.csv", ec)) return {FolderKind::table, (d / "results.csv").string()};
  std::vector<fs::path> tables;
  for (const auto& e : fs::directory_iterator(d, ec))
    if (e.path().extension() == ".csv" && csv_has_bfe(e.path())) tables.push_back(e.path());
  std::sort(tables.begin(), tables.end());
  if (tables.size() == 1) return {FolderKind::table, tables.front().string()};
  if (tables.size() > 1) {
    std::string names;
    for (const auto& t : tables) names += (names.empty() ? "" : ", ") + t.filename().string();
    throw InputError(dir + ": holds several results tables (" + names + "); give one of them: ft4dem report " +
                     (d / tables.front().filename()).string());
  }
  throw InputError(dir +
                   ": not a calibration folder (no calibration.json), not a study folder (no design.csv), not a run folder (no summary.json, trace.csv or "
                   "checkpoint.bin) and holds no results table (results.csv or a *.csv with a BFE column). "
                   "Give the --out folder of `ft4dem study`, `ft4dem calibrate`, `ft4dem run`, or a folder with a results table");
}

ReportOutcome study_report(const std::string& dir, const std::string& out_dir, Gnuplot& gp, std::size_t n_traces);

ReportOutcome make_report(const std::string& dir, const ReportOptions& options) {
  const Detected what = detect(dir);
  const std::string out_dir = options.out_dir.empty()
                                  ? (fs::is_directory(dir) ? dir : fs::path(dir).parent_path().string())
                                  : options.out_dir;
  Gnuplot gp(options.gnuplot);
  switch (what.kind) {
    case FolderKind::run: return run_report(dir, out_dir, gp);
    case FolderKind::table: return table_report(dir, what.table, out_dir, gp);
    case FolderKind::study: return study_report(dir, out_dir, gp, options.trace_points);
    case FolderKind::calibration: return calibration_report(dir, out_dir, gp);
  }
  return {};
}

}  // namespace ft4dem::report

namespace ft4dem::report {

ReportOutcome study_report(const std::string& dir, const std::string& out_dir, Gnuplot& gp, std::size_t n_traces) {
  ReportOutcome out;
  out.kind = FolderKind::study;
  std::vector<std::string> problems;
  const fs::path d(dir);
  const CsvTable design = CsvTable::read((d / "design.csv").string());
  auto units = read_units_line((d / "design.csv").string());
  std::vector<std::string> factor_names;
  for (const auto& h : design.header())
    if (h.size() > 6 && h.compare(h.size() - 6, 6, "_coded") == 0) factor_names.push_back(h.substr(0, h.size() - 6));
  const std::string design_txt = read_text(d / "design.txt");
  std::optional<CsvTable> results;
  if (fs::exists(d / "results.csv")) {
    results = CsvTable::read((d / "results.csv").string());
    for (const auto& [k, v] : read_units_line((d / "results.csv").string())) units[k] = v;
  } else {
    problems.push_back("no results.csv yet: no point has finished, or the study ran as array tasks (--point): run "
                       "`ft4dem collect " + dir + "` first");
  }
  // Points and their state.
  struct Point { std::string id; RunFolder run; std::string status, error; double bfe = NAN; bool centre = false; };
  std::vector<Point> points;
  const auto pc = design.column("point");
  for (std::size_t r = 0; r < design.rows(); ++r) {
    Point p;
    p.id = trim(design.cell(r, pc));
    if (design.has("center")) p.centre = trim(design.cell(r, design.column("center"))) == "1";
    char name[32];
    std::snprintf(name, sizeof name, "%03d", std::atoi(p.id.c_str()));
    p.run = read_run_folder((d / "points" / name).string());
    p.status = p.run.status == "ok" ? "ok" : p.run.has_checkpoint ? "running" : "pending";
    if (results && results->has("point") && results->has("status"))
      for (std::size_t k = 0; k < results->rows(); ++k)
        if (trim(results->cell(k, results->column("point"))) == p.id) {
          const std::string st = trim(results->cell(k, results->column("status")));
          if (!(st == "pending" && p.status == "running")) p.status = st;
          if (results->has("error")) p.error = results->cell(k, results->column("error"));
          if (results->has("BFE")) analysis::parse_double(results->cell(k, results->column("BFE")), p.bfe);
        }
    // A failed run keeps its checkpoint; only an unfinished one is "running".
    if (p.run.has_checkpoint && p.status == "pending") p.status = "running";
    points.push_back(p);
  }
  int ok = 0, failed = 0, pending = 0, running = 0;
  std::vector<std::string> unfinished, with_ckpt;
  for (const auto& p : points) {
    ok += p.status == "ok";
    running += p.status == "running";
    pending += p.status == "pending";
    failed += p.status != "ok" && p.status != "running" && p.status != "pending";
    if (p.status == "running") with_ckpt.push_back(p.id);
    if (p.status == "running" || p.status == "pending") unfinished.push_back(p.id);
  }
  const int n = static_cast<int>(points.size());
  if (!unfinished.empty()) {
    out.completeness = Completeness::running;
    std::string ids;
    for (const auto& i : unfinished) ids += (ids.empty() ? "" : ", ") + i;
    std::string ck;
    for (const auto& i : with_ckpt) ck += (ck.empty() ? "" : ", ") + i;
    problems.push_back("the study is still running or was cut off: " + std::to_string(unfinished.size()) + " of " +
                       std::to_string(n) + " points not finished (" + ids + ")" +
                       (ck.empty() ? "" : "; points " + ck + " have a checkpoint.bin (in progress or interrupted)") +
                       ". This report covers the " + std::to_string(ok) +
                       " finished points; run the same `ft4dem study` command again to finish, then report again");
  }
  if (ok == 0 && failed > 0 && failed == n) {
    out.completeness = Completeness::all_failed;
    std::string first;
    for (const auto& p : points)
      if (!p.error.empty()) { first = p.error; break; }
    problems.push_back("every point of the study failed (" + std::to_string(n) + " of " + std::to_string(n) +
                       "): there is nothing to analyse; the errors are in the results table below and each point's "
                       "log.txt" + (first.empty() ? "" : " (point " + points.front().id + ": " + first.substr(0, 300) + ")"));
  } else if (failed > 0) {
    problems.push_back(std::to_string(failed) + " of " + std::to_string(n) +
                       " points failed and are left out of the analysis (marked in the results table)");
  }
  HtmlPage page("ft4dem study report: " + fs::path(dir).filename().string());
  page.subtitle(subtitle("Study folder", dir));
  FigureSink sink(gp);
  // Analysis first (its problems belong at the top).
  analysis::AnalyzeOptions o = options_for(factor_names, units);
  o.designs = {"full"};
  std::optional<analysis::AnalysisResults> res;
  if (results && ok >= 2) res = try_analyze(*results, o, problems);
  else if (results && out.completeness == Completeness::complete)
    problems.push_back("fewer than two points finished: no analysis");
  std::vector<FactorInfo> factors;
  if (results) factors = factor_infos(*results, o.factors, units);
  if (factors.empty() || ok == 0) {
    // Levels from the design (coded -1/0/+1 and natural) when there are no usable results.
    factors.clear();
    for (const auto& name : factor_names) {
      FactorInfo f;
      f.name = name;
      const auto u = units.find(name);
      f.unit = u != units.end() ? u->second : "-";
      const auto cc = design.column(name + "_coded"), cn = design.column(name);
      for (std::size_t r = 0; r < design.rows(); ++r) {
        double c = 0, v = 0;
        analysis::parse_double(design.cell(r, cc), c);
        analysis::parse_double(design.cell(r, cn), v);
        if (c < -0.5) f.low = v;
        else if (c > 0.5) f.high = v;
        else f.centre = v;
      }
      for (const auto& e : o.factors)
        if (e.name == name) f.log = e.log10;
      factors.push_back(f);
    }
  }
  mark_log_levels(factors);

  // 1. What was run.
  page.section("what", "What was run");
  std::string description = design_txt.substr(0, design_txt.find('\n'));
  std::set<std::string> versions;
  double wall = 0, wall_max = 0, dt_min = INFINITY, dt_max = 0;
  long parts_min = -1, parts_max = -1, threads = 0;
  double mass_min = INFINITY, mass_max = 0;
  for (const auto& p : points) {
    if (!p.run.has_summary) continue;
    const auto& s = p.run.summary;
    if (s.contains("ft4dem_version")) versions.insert(s.value("ft4dem_version", ""));
    const double w = s.value("wall_time_s", 0.0);
    wall += w;
    wall_max = std::max(wall_max, w);
    const double dt = s.value("time_step_s", NAN);
    if (std::isfinite(dt)) dt_min = std::min(dt_min, dt), dt_max = std::max(dt_max, dt);
    const long np = s.value("particles", -1L);
    if (np >= 0) parts_min = parts_min < 0 ? np : std::min(parts_min, np), parts_max = std::max(parts_max, np);
    threads = std::max(threads, s.value("threads", 0L));
    const double m = s.value("bed_mass_kg", NAN);
    if (std::isfinite(m)) mass_min = std::min(mass_min, m), mass_max = std::max(mass_max, m);
  }
  int centres = 0;
  for (const auto& p : points) centres += p.centre;
  auto range = [](double a, double b, int digits) {
    return a == b ? fmt_g(a, digits) : fmt_g(a, digits) + " – " + fmt_g(b, digits);
  };
  std::vector<std::pair<std::string, std::string>> facts = {
      {"study", escape(description)},
      {"points", std::to_string(n) + " (" + std::to_string(n - centres) + " factorial + " + std::to_string(centres) +
                     " centre): " + std::to_string(ok) + " ok, " + std::to_string(failed) + " failed, " +
                     std::to_string(pending + running) + " not finished"}};
  if (parts_min >= 0) facts.push_back({"particles", std::to_string(parts_min) + (parts_max != parts_min ? " – " + std::to_string(parts_max) : "")});
  if (std::isfinite(mass_min)) facts.push_back({"bed mass", range(1e3 * mass_min, 1e3 * mass_max, 4) + " g"});
  if (dt_max > 0) facts.push_back({"time step", range(dt_min, dt_max, 3) + " s (a fraction of the Rayleigh time; it follows Y)"});
  if (wall > 0) facts.push_back({"wall time", fixed(wall, 0) + " s over all points (longest point " + fixed(wall_max, 0) +
                                                   " s, " + std::to_string(threads) + " thread(s) per point)"});
  std::string vs;
  for (const auto& v : versions) vs += (vs.empty() ? "" : ", ") + v;
  facts.push_back({"versions", "runs: ft4dem " + escape(vs.empty() ? "?" : vs) + "; report: ft4dem " + escape(VERSION)});
  page.raw(facts_html(facts));
  page.raw(levels_table(factors));
  page.raw("<details><summary>Design, defining relation and aliases (design.txt)</summary><pre>" + escape(design_txt) +
           "</pre></details>\n");
  // Fixed parameters: the first point's configuration with every default filled in.
  for (const auto& p : points) {
    const fs::path cfg = fs::path(p.run.dir) / (fs::exists(fs::path(p.run.dir) / "config.resolved.toml") ? "config.resolved.toml" : "config.toml");
    if (!fs::exists(cfg)) continue;
    std::string f;
    for (const auto& x : factor_names) f += (f.empty() ? "" : ", ") + x;
    page.raw("<details><summary>Fixed parameters: the configuration of point " + escape(p.id) + " (" +
             escape(cfg.filename().string()) + "; every point has the same except the factors " + escape(f) +
             " and the seed)</summary><pre>" + escape(read_text(cfg)) + "</pre></details>\n");
    break;
  }
  // 2. Results.
  page.section("results", "Results (Table 3)");
  if (results) page.raw(results_table_html(*results, factors, o.responses, units));
  else page.paragraph("No results.csv yet.");
  // Fig. 3 traces of selected points: highest and lowest BFE, a centre point, the median.
  std::vector<const Point*> done;
  for (const auto& p : points)
    if (p.status == "ok" && p.run.has_trace) done.push_back(&p);
  std::sort(done.begin(), done.end(), [](const Point* a, const Point* b) { return a->bfe > b->bfe; });
  std::vector<const Point*> chosen;
  auto pick = [&](const Point* p) {
    if (p && chosen.size() < n_traces && std::find(chosen.begin(), chosen.end(), p) == chosen.end()) chosen.push_back(p);
  };
  if (!done.empty()) {
    pick(done.front());
    pick(done.back());
    for (const auto* p : done)
      if (p->centre) { pick(p); break; }
    pick(done[done.size() / 2]);
    for (const auto* p : done) pick(p);
  }
  std::vector<Run> trace_runs;
  for (const auto* p : chosen)
    trace_runs.push_back({"point " + p->id + (std::isnan(p->bfe) ? "" : " (BFE " + fmt_g(p->bfe, 3) + " J)"), p->run});
  std::string traces_html;
  {
    std::vector<std::string> tp;
    const auto traces = traces_of(trace_runs, tp);
    for (const auto& x : tp) problems.push_back(x);
    if (!traces.empty()) {
      Figure f = trace_figure("traces", traces);
      f.caption = "Blade force, torque and flow energy (Eq. 13, cumulative within each stroke) against time for the "
                  "points with the highest and lowest BFE, a centre point and the median; down stroke (BFE) then up "
                  "stroke (SE), the dashed line marks the change.";
      traces_html = sink.html(f);
    } else {
      traces_html = "<p>No finished point with a trace.csv.</p>\n";
    }
  }
  if (res) {
    AnalysisView view{*results, *res, factors, {{"full", "this study"}}, {}};
    if (failed > 0) view.caveats.push_back(std::to_string(failed) + " failed point(s) are not in the analysis.");
    if (design_txt.find("Resolution") != std::string::npos) {
      const auto a = design_txt.find("Resolution");
      view.caveats.push_back("Design: " + escape(trim(design_txt.substr(a, design_txt.find('\n', a) - a))) +
                             " (the full alias structure is in “What was run”).");
    }
    analysis_sections(page, sink, view, 3, find_aliases(*results, *res, factors), traces_html);
  } else {
    page.section("figures", "Figures");
    page.subsection("Force, torque and energy against time (Fig. 3)");
    page.raw(traces_html);
    page.paragraph("No models, effect plots, norms, parity plots, PCA or findings: the analysis needs finished points.");
  }
  out.figures = sink.drawn;
  out.figures_failed = sink.failed;
  if (sink.failed) problems.push_back(std::to_string(sink.failed) + " figure(s) not drawn: " + sink.first_error);
  if (!problems.empty() && out.completeness == Completeness::complete) out.completeness = Completeness::partial;
  out.problems = problems;
  out.path = write_page(page, problems, out_dir);
  return out;
}

}  // namespace ft4dem::report
