// The report of a calibration folder (`ft4dem calibrate --out DIR`): what was calibrated, the
// estimates and intervals with their identification and diagnostics, the posterior's corner
// plot, the convergence of the estimates and intervals against the simulations, the
// surrogates' leave-one-out parity, and the simulations. It reads DIR/calibration.json only.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "analysis/summary.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "report/gnuplot.hpp"
#include "report/html.hpp"
#include "report/report.hpp"
#include "report/sections.hpp"

namespace ft4dem::report {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* COMMON =
    "set border lw 1.2\n"
    "set tics out nomirror\n"
    "set grid lc rgb '#e0e0e0' lw 1\n"
    "set key noautotitle\n";

/// A number from JSON (NaN when absent or not a number).
double number(const json& j, const std::string& key) {
  if (!j.is_object()) return NAN;
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : NAN;
}

std::string text(const json& j, const std::string& key) {
  if (!j.is_object()) return "";
  const auto it = j.find(key);
  if (it == j.end()) return "";
  return it->is_string() ? it->get<std::string>() : it->dump();
}

const json& array(const json& j, const std::string& key) {
  static const json empty = json::array();
  if (!j.is_object()) return empty;
  const auto it = j.find(key);
  return it != j.end() && it->is_array() ? *it : empty;
}

const json& object(const json& j, const std::string& key) {
  static const json empty = json::object();
  if (!j.is_object()) return empty;
  const auto it = j.find(key);
  return it != j.end() && it->is_object() ? *it : empty;
}

double at(const json& a, std::size_t i) { return a.is_array() && i < a.size() && a[i].is_number() ? a[i].get<double>() : NAN; }

bool dimensionless(const std::string& unit) { return unit.empty() || unit == "-" || unit == "1"; }

struct Parameter {
  std::string name, unit;
  double low = 0, high = 1;
  bool log = false;
  std::string axis() const {
    const std::string n = term_gnuplot(name);
    return dimensionless(unit) ? n : n + ", " + unit;
  }
  std::string range() const {
    // Built by appending: GCC 12 gives a false -Wrestrict on "[" + std::string&&.
    std::string r = "[";
    r += num(low);
    r += ':';
    r += num(high);
    r += ']';
    return r;
  }
};

struct Quantity {
  std::string key, unit;
  double value = NAN, sd = NAN;
};

std::string set_log(const Parameter& p, const char* axis) {
  return std::string(p.log ? "set logscale " : "unset logscale ") + axis + "\n";
}

/// Tic marks of a parameter's axis in a small panel (corner, convergence): about four on a
/// linear range, at steps of 1, 2 or 5 x 10^k, so that the labels do not run into each other; on
/// a log range gnuplot's own, one per decade.
std::string set_tics(const Parameter& p, const char* axis) {
  const std::string a(axis);
  if (p.log || !(p.high > p.low)) return "set " + a + "tics autofreq\n";
  const double raw = (p.high - p.low) / 4.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10.0 * mag;
  for (double m : {1.0, 2.0, 5.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  return "set " + a + "tics " + num(step) + "\n";
}

/// The posterior's corner plot: each parameter's marginal histogram on the diagonal, each pair's
/// draws below it, with the simulations (open circles), the best estimate (cross) and, when the
/// calibration was given one, the known truth (green diamond).
Figure corner_figure(const std::vector<Parameter>& ps, const json& samples, const json& sims, const json& map,
                     const json& truth) {
  const std::size_t d = ps.size();
  Figure f;
  f.id = "calibration-corner";
  f.title = "Posterior corner plot";
  f.width = d == 1 ? 520 : static_cast<int>(std::min<std::size_t>(4, d) * 240 + 80);
  f.height = d == 1 ? 380 : f.width;
  std::ostringstream s;
  s << COMMON << "set multiplot layout " << d << "," << d << " margins 0.14,0.97,0.12,0.97 spacing 0.10,0.06\n";
  // Draws, thinned to at most 3000 points, and histograms of all of them.
  const std::size_t n = samples.size();
  const std::size_t step = std::max<std::size_t>(1, n / 3000);
  std::ostringstream draws;
  for (std::size_t i = 0; i < n; i += step) {
    for (std::size_t j = 0; j < d; ++j) draws << (j ? " " : "") << num(at(samples[i], j));
    draws << "\n";
  }
  f.data["draws.dat"] = draws.str();
  std::ostringstream runs;
  for (const auto& sim : sims) {
    const json& par = object(sim, "parameters");
    for (std::size_t j = 0; j < d; ++j) runs << (j ? " " : "") << num(number(par, ps[j].name));
    runs << "\n";
  }
  f.data["runs.dat"] = runs.str();
  std::ostringstream best;
  for (std::size_t j = 0; j < d; ++j) best << (j ? " " : "") << num(at(map, j));
  f.data["best.dat"] = best.str() + "\n";
  const bool has_truth = truth.is_array() && truth.size() == d;
  if (has_truth) {
    std::ostringstream t;
    for (std::size_t j = 0; j < d; ++j) t << (j ? " " : "") << num(at(truth, j));
    f.data["truth.dat"] = t.str() + "\n";
  }
  for (std::size_t r = 0; r < d; ++r)
    for (std::size_t c = 0; c < d; ++c) {
      if (c > r) {
        s << "set multiplot next\n";
        continue;
      }
      s << "unset xlabel\nunset ylabel\nunset logscale\n";
      // A column shares its x axis: its tic labels and name only under the bottom row; a row
      // its y axis: tic labels only in the first column.
      s << "set xlabel " << (r + 1 == d ? quoted(ps[c].axis()) : "''") << "\n"
        << "set format x " << (r + 1 == d ? "'% h'" : "''") << "\n"
        << "set format y " << (c == 0 ? "'% h'" : "''") << "\n" << set_tics(ps[c], "x");
      if (c == r) {
        // Histogram in the prior's scale (log10 bins for a log parameter).
        const int bins = 30;
        std::vector<double> count(bins, 0);
        const auto& p = ps[r];
        const double a = p.log ? std::log10(p.low) : p.low, b = p.log ? std::log10(p.high) : p.high;
        double total = 0;
        for (std::size_t i = 0; i < n; ++i) {
          double x = at(samples[i], r);
          if (!std::isfinite(x) || (p.log && x <= 0)) continue;
          x = p.log ? std::log10(x) : x;
          const int k = std::clamp(static_cast<int>((x - a) / (b - a) * bins), 0, bins - 1);
          count[static_cast<std::size_t>(k)] += 1;
          total += 1;
        }
        std::ostringstream h;
        for (int k = 0; k < bins; ++k) {
          const double lo = a + (b - a) * k / bins, hi = a + (b - a) * (k + 1) / bins;
          const double x0 = p.log ? std::pow(10.0, lo) : lo, x1 = p.log ? std::pow(10.0, hi) : hi;
          h << num(x0) << " " << num(x1) << " " << num(total > 0 ? count[static_cast<std::size_t>(k)] / total : 0) << "\n";
        }
        const std::string file = "hist" + std::to_string(r) + ".dat";
        f.data[file] = h.str();
        s << set_log(p, "x") << "set ytics autofreq\nset xrange " << p.range()
          << "\nset yrange [0:*]\nset ylabel "
          << (c == 0 ? "'share of draws'" : "''") << "\n"
          << "set style fill solid 0.5 border lc rgb '#0072B2'\n"
          << "plot '" << file << "' using (($1+$2)/2):3:($1):($2):(0):3 with boxxyerror lc rgb '#0072B2', "
          << "'best.dat' using " << r + 1 << ":(0) with points pt 2 ps 1.6 lw 2 lc rgb '#D55E00'"
          << (has_truth ? ", 'truth.dat' using " + std::to_string(r + 1) + ":(0) with points pt 12 ps 1.8 lw 2 lc rgb '#009E73'"
                        : std::string())
          << "\n";
      } else {
        s << set_log(ps[c], "x") << set_log(ps[r], "y") << set_tics(ps[r], "y") << "set xrange " << ps[c].range() << "\nset yrange "
          << ps[r].range() << "\n"
          << "set ylabel " << (c == 0 ? quoted(ps[r].axis()) : "''") << "\n"
          << "plot 'draws.dat' using " << c + 1 << ":" << r + 1 << " with dots lc rgb '#0072B2', "
          << "'runs.dat' using " << c + 1 << ":" << r + 1 << " with points pt 6 ps 0.8 lc rgb '#000000', "
          << "'best.dat' using " << c + 1 << ":" << r + 1 << " with points pt 2 ps 1.6 lw 2 lc rgb '#D55E00'"
          << (has_truth ? ", 'truth.dat' using " + std::to_string(c + 1) + ":" + std::to_string(r + 1) +
                              " with points pt 12 ps 1.8 lw 2 lc rgb '#009E73'"
                        : std::string())
          << "\n";
      }
    }
  s << "unset multiplot\n";
  f.script = s.str();
  return f;
}

/// Each parameter's median and 95% interval after each round, against the simulations used.
Figure convergence_figure(const std::vector<Parameter>& ps, const json& rounds) {
  const std::size_t d = ps.size();
  Figure f;
  f.id = "calibration-convergence";
  f.title = "Convergence of the estimates and intervals";
  f.width = 640;
  f.height = static_cast<int>(60 + 200 * d);
  std::ostringstream s;
  s << COMMON << "set multiplot layout " << d << ",1 margins 0.14,0.97,0.14,0.97 spacing 0,0.05\n";
  double nmax = 1, nmin = 1e300;
  for (const auto& r : rounds) {
    nmax = std::max(nmax, number(r, "simulations"));
    nmin = std::min(nmin, number(r, "simulations"));
  }
  if (!(nmin <= nmax)) nmin = 0;
  for (std::size_t j = 0; j < d; ++j) {
    std::ostringstream dat;
    for (const auto& r : rounds) {
      const json& e = array(r, "estimates");
      if (j >= e.size()) continue;
      dat << num(number(r, "simulations")) << " " << num(number(e[j], "median")) << " " << num(number(e[j], "lo95"))
          << " " << num(number(e[j], "hi95")) << " " << num(number(e[j], "map")) << "\n";
    }
    const std::string file = "conv" + std::to_string(j) + ".dat";
    f.data[file] = dat.str();
    s << "unset logscale\n" << set_log(ps[j], "y") << set_tics(ps[j], "y") << "set yrange " << ps[j].range() << "\n"
      << "set xrange [" << num(nmin - 1) << ":" << num(nmax + 1) << "]\n"
      << "set ylabel " << quoted(ps[j].axis()) << "\n"
      << "set xlabel " << (j + 1 == d ? "'simulations used'" : "''") << "\n"
      << "set format x " << (j + 1 == d ? "'% h'" : "''") << "\n"
      << (j == 0 ? "set key top right font ',9'\n" : "unset key\n")
      << "plot '" << file << "' using 1:2:3:4 with yerrorlines pt 7 ps 0.8 lc rgb '#0072B2' title 'median, 95% interval', "
      << "'" << file << "' using 1:5 with points pt 2 ps 1.2 lc rgb '#D55E00' title 'best (MAP)'\n";
  }
  s << "unset multiplot\n";
  f.script = s.str();
  return f;
}

/// Each surrogate's leave-one-out prediction (with its 95% band) against the simulation, and
/// the measurement (dashed lines).
Figure parity_figure_calibration(const std::vector<Quantity>& qs, const json& surrogates) {
  const std::size_t m = std::max<std::size_t>(1, surrogates.size());
  Figure f;
  f.id = "calibration-parity";
  f.title = "Surrogates: leave-one-out prediction against the simulations";
  f.width = static_cast<int>(std::min<std::size_t>(3, m) * 380 + 40);
  f.height = 420;
  std::ostringstream s;
  s << COMMON << "set multiplot layout 1," << m << " margins 0.08,0.98,0.14,0.90 spacing 0.08,0\nset size ratio -1\n";
  for (std::size_t q = 0; q < surrogates.size(); ++q) {
    const json& loo = object(surrogates[q], "loo");
    const json& obs = array(loo, "observed");
    const json& pred = array(loo, "predicted");
    const json& sd = array(loo, "sd");
    double lo = INFINITY, hi = -INFINITY;
    std::ostringstream dat;
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const double o = at(obs, i), p = at(pred, i), e = at(sd, i);
      dat << num(o) << " " << num(p) << " " << num(1.96 * e) << "\n";
      if (std::isfinite(o) && std::isfinite(p)) lo = std::min({lo, o, p}), hi = std::max({hi, o, p});
    }
    const Quantity qu = q < qs.size() ? qs[q] : Quantity{};
    if (std::isfinite(qu.value)) lo = std::min(lo, qu.value), hi = std::max(hi, qu.value);
    if (!(hi > lo)) lo = 0, hi = 1;
    const double pad = 0.08 * (hi - lo);
    const std::string file = "loo" + std::to_string(q) + ".dat";
    f.data[file] = dat.str();
    const std::string unit = dimensionless(qu.unit) ? "" : ", " + qu.unit;
    s << "set xrange [" << num(lo - pad) << ":" << num(hi + pad) << "]\nset yrange [" << num(lo - pad) << ":"
      << num(hi + pad) << "]\n"
      << "set xlabel " << quoted("simulated" + unit) << "\nset ylabel " << quoted("surrogate, left out" + unit) << "\n"
      << "set title " << quoted(text(surrogates[q], "key") + " (" + text(surrogates[q], "kind") + ")") << " noenhanced\n"
      << "unset arrow\n";
    if (std::isfinite(qu.value))
      s << "set arrow from " << num(qu.value) << ",graph 0 to " << num(qu.value)
        << ",graph 1 nohead dt 2 lc rgb '#D55E00'\n"
        << "set arrow from graph 0," << num(qu.value) << " to graph 1," << num(qu.value)
        << " nohead dt 2 lc rgb '#D55E00'\n";
    s << "plot x with lines dt 2 lc rgb '#777777', '" << file
      << "' using 1:2:3 with yerrorbars pt 7 ps 0.6 lc rgb '#0072B2'\n";
  }
  s << "unset multiplot\n";
  f.script = s.str();
  return f;
}

std::string g(double v, int digits = 5) { return std::isfinite(v) ? fmt_g(v, digits) : "—"; }

}  // namespace

ReportOutcome calibration_report(const std::string& dir, const std::string& out_dir, Gnuplot& gp) {
  ReportOutcome out;
  out.kind = FolderKind::calibration;
  std::vector<std::string> problems;
  const fs::path path = fs::path(dir) / "calibration.json";
  json c;
  {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    try {
      c = json::parse(ss.str());
    } catch (const std::exception& e) {
      throw InputError(path.string() + ": cannot be read as JSON (" + e.what() +
                       "); it is written by `ft4dem calibrate` (run it again to rewrite it)");
    }
  }
  if (!c.is_object()) throw InputError(path.string() + ": not a calibration.json (no JSON object)");
  std::vector<Parameter> ps;
  for (const auto& p : array(c, "parameters")) {
    Parameter x;
    x.name = text(p, "name");
    x.unit = text(p, "unit");
    x.low = number(p, "low");
    x.high = number(p, "high");
    x.log = text(p, "prior").find("log") != std::string::npos && x.low > 0;
    if (!(x.high > x.low)) x.low = 0, x.high = 1;
    ps.push_back(x);
  }
  std::vector<Quantity> qs;
  for (const auto& m : array(c, "measurements"))
    qs.push_back({text(m, "key"), text(m, "unit"), number(m, "value"), number(m, "sd")});
  const json& post = object(c, "posterior");
  const json& sims = array(c, "simulations");
  const json& rounds = array(c, "rounds");
  const bool finished = c.value("finished", false) == true;
  if (!finished) {
    out.completeness = Completeness::running;
    problems.push_back("the calibration is not finished (" + text(c, "stop_reason") +
                       "): run the same `ft4dem calibrate` command again, then report again");
  }
  int ok = 0, failed = 0;
  for (const auto& sm : sims) {
    ok += text(sm, "status") == "ok";
    failed += text(sm, "status") == "failed";
  }
  if (failed > 0)
    problems.push_back(std::to_string(failed) + " of " + std::to_string(sims.size()) +
                       " simulations failed and are not in the surrogates (errors in the table of simulations)");

  HtmlPage page("ft4dem calibration report: " + fs::path(dir).filename().string());
  page.subtitle("<p class=\"subtitle\">Calibration folder <code>" + escape(dir) + "</code> — ft4dem " +
                escape(VERSION) + " (calibration.json of ft4dem " + escape(text(c, "ft4dem_version")) +
                "); figures by gnuplot.</p>\n");
  FigureSink sink(gp);

  page.section("calibration", "What was calibrated");
  std::string pnames, mnames;
  for (const auto& p : ps) pnames += (pnames.empty() ? "" : ", ") + p.name;
  for (const auto& q : qs) mnames += (mnames.empty() ? "" : ", ") + q.key;
  std::string facts = "<dl class=\"facts\">\n";
  auto fact = [&](const std::string& k, const std::string& v) { facts += "<dt>" + escape(k) + "</dt><dd>" + v + "</dd>\n"; };
  fact("input", "<code>" + escape(text(c, "input")) + "</code>" +
                    (text(c, "description").empty() ? "" : ": " + escape(text(c, "description"))));
  fact("base run", "<code>" + escape(text(c, "base")) + "</code>");
  fact("simulations", std::to_string(sims.size()) + " (" + std::to_string(ok) + " ok, " + std::to_string(failed) +
                          " failed) in " + std::to_string(rounds.size()) + " round(s)");
  fact("stopped", escape(text(c, "stop_reason")));
  fact("likelihood", escape(text(object(c, "likelihood"), "variance")) + "; correlation of the measurements: " +
                         escape(text(object(c, "likelihood"), "correlation")));
  fact("posterior", escape(text(post, "draws")) + " MCMC draws");
  facts += "</dl>\n";
  page.raw(facts);
  {
    analysis::SummaryTable t;
    t.title = "Parameters (uniform prior on the box)";
    t.header = {"parameter", "key", "unit", "low", "high", "prior"};
    for (const auto& p : array(c, "parameters"))
      t.rows.push_back({text(p, "name"), text(p, "key"), text(p, "unit"), g(number(p, "low")), g(number(p, "high")),
                        text(p, "prior")});
    page.raw(table_html(t, {}, true));
    analysis::SummaryTable m;
    m.title = "Measurements";
    m.header = {"key", "quantity", "value", "sd", "model discrepancy sd", "unit"};
    for (const auto& x : array(c, "measurements"))
      m.rows.push_back({text(x, "key"), text(x, "quantity"), g(number(x, "value")), g(number(x, "sd")),
                        g(number(x, "discrepancy_sd")), text(x, "unit")});
    page.raw(table_html(m));
  }

  page.section("estimates", "Estimates and intervals");
  for (const auto& w : array(post, "warnings"))
    page.callout("warning", escape(w.is_string() ? w.get<std::string>() : w.dump()));
  const json& ridge = object(post, "ridge");
  if (ridge.value("found", false) == true)
    page.callout("note", "<strong>A ridge:</strong> " + escape(text(ridge, "text")) +
                             " The best estimate is one point on it; the corner plot shows the ridge and "
                             "<code>ridge_*.toml</code> in the folder are run configurations along it.");
  const json& truth = object(post, "truth");
  if (!truth.empty()) {
    const json& tv = array(truth, "values");
    std::string where;
    for (std::size_t j = 0; j < ps.size() && j < tv.size(); ++j)
      where += (j ? ", " : "") + escape(ps[j].name) + " = " + g(at(tv, j));
    const bool inside = text(truth, "in_hpd95") == "true";
    std::string line = std::string("<strong>The truth</strong> given in the calibration file (") + where + ") lies <strong>" +
                       (inside ? "inside" : "outside") + "</strong> the 95% region (posterior log density " +
                       g(number(truth, "log_density"), 4) + ", the region's threshold " +
                       g(number(post, "hpd95_log_density"), 4) + ")";
    if (std::isfinite(number(truth, "ridge_distance_u")))
      line += "; its distance from the ridge's centre line is " + g(number(truth, "ridge_distance_u"), 3) +
              " of the box's side (unit cube)";
    page.callout(inside ? "note" : "warning", line + ". The corner plot marks it (green diamond).");
  }
  {
    analysis::SummaryTable t;
    t.title = "Posterior";
    t.header = {"parameter", "best (MAP)", "median", "95% interval", "width / prior width", "identification", "R-hat",
                "ESS"};
    for (const auto& e : array(post, "estimates"))
      t.rows.push_back({text(e, "name"), g(number(e, "map")), g(number(e, "median")),
                        "[" + g(number(e, "lo95")) + ", " + g(number(e, "hi95")) + "]", g(number(e, "width_ratio"), 3),
                        text(e, "identification"), g(number(e, "rhat"), 4), g(number(e, "ess_bulk"), 4)});
    page.raw(table_html(t, {}, true));
    const json& mf = object(post, "misfit_at_map");
    analysis::SummaryTable m;
    m.title = "At the best estimate";
    m.header = {"measurement", "measured", "surrogate", "misfit / measurement sd", "unit"};
    for (std::size_t q = 0; q < qs.size(); ++q)
      m.rows.push_back({qs[q].key, g(qs[q].value), g(at(array(mf, "predicted"), q)),
                        g(at(array(mf, "z_measurement"), q), 3), qs[q].unit});
    page.raw(table_html(m));
  }
  if (ps.empty() || array(post, "samples").empty()) {
    page.paragraph("No posterior draws in calibration.json: no corner plot.");
  } else {
    Figure f = corner_figure(ps, array(post, "samples"), sims, array(post, "map"), array(truth, "values"));
    f.caption = "The posterior: on the diagonal each parameter's marginal (share of the MCMC draws per bin), below "
                "it each pair's draws (blue dots), the simulations (open circles) and the best estimate (cross)" +
                std::string(truth.empty() ? "" : ", the known truth given in the calibration file (green diamond)") +
                ". Axes span the prior box; a band across a panel is a ridge the measurements do not resolve.";
    page.raw(sink.html(f));
  }

  page.section("convergence", "Convergence against simulations");
  if (rounds.empty() || ps.empty()) {
    page.paragraph("No rounds recorded.");
  } else {
    Figure f = convergence_figure(ps, rounds);
    f.caption = "After each round: each parameter's posterior median with its 95% interval and the best estimate, "
                "against the simulations the round's surrogates were fitted to; the axes span the prior box. The "
                "calibration stops when the intervals and medians stop moving (docs/calibration.md).";
    page.raw(sink.html(f));
    analysis::SummaryTable t;
    t.title = "Rounds";
    t.header = {"round", "simulations", "new points", "largest move (prior widths)", "rounds stable", "ridge"};
    for (const auto& r : rounds) {
      std::string np;
      for (const auto& x : array(r, "new_points")) np += (np.empty() ? "" : " ") + x.dump();
      t.rows.push_back({text(r, "round"), text(r, "simulations"), np, g(number(r, "change"), 3),
                        text(r, "stable_rounds"), text(r, "ridge")});
    }
    page.raw(table_html(t));
  }

  page.section("surrogates", "Surrogates");
  {
    analysis::SummaryTable t;
    t.title = "Leave-one-out cross-validation";
    t.header = {"measurement", "unit", "surrogate", "RMSE", "Q²", "within 95% band", "nugget sd (bed-to-bed)", "fit"};
    for (const auto& s : array(c, "surrogates")) {
      const json& l = object(s, "loo");
      t.rows.push_back({text(s, "key"), text(s, "unit"), text(s, "kind"), g(number(l, "rmse"), 4), g(number(l, "q2"), 3),
                        g(100 * number(l, "coverage95"), 3) + "%",
                        text(s, "kind") == "gp" ? g(number(s, "noise_sd"), 4) : g(number(s, "residual_sd"), 4),
                        text(s, "fit")});
    }
    page.raw(table_html(t));
  }
  if (!array(c, "surrogates").empty()) {
    Figure f = parity_figure_calibration(qs, array(c, "surrogates"));
    f.caption = "Each simulation's value against the surrogate fitted without it (leave-one-out), with its 95% band; "
                "the dashed grey line is equality, the dashed orange lines the measurement.";
    page.raw(sink.html(f));
  }
  if (c.contains("eq14_comparison")) {
    const json& e = object(c, "eq14_comparison");
    analysis::SummaryTable t;
    t.title = "The Eq. 14 surrogate on the same simulations, for comparison";
    t.header = {"parameter", "median", "95% interval", "identification"};
    for (const auto& x : array(object(e, "posterior"), "estimates"))
      t.rows.push_back({text(x, "name"), g(number(x, "median")),
                        "[" + g(number(x, "lo95")) + ", " + g(number(x, "hi95")) + "]", text(x, "identification")});
    page.raw(table_html(t, {}, true));
  }

  page.section("simulations", "Simulations");
  {
    analysis::SummaryTable t;
    t.title = "Every simulation the calibration used";
    t.header = {"id", "round", "origin", "seed"};
    for (const auto& p : ps) t.header.push_back(p.name);
    for (const auto& q : qs) t.header.push_back(q.key);
    t.header.push_back("status");
    t.header.push_back("error");
    std::vector<std::string> classes;
    for (const auto& sm : sims) {
      std::vector<std::string> row = {text(sm, "id"), text(sm, "round"), text(sm, "origin"), text(sm, "seed")};
      for (const auto& p : ps) row.push_back(g(number(object(sm, "parameters"), p.name)));
      for (const auto& q : qs) row.push_back(g(number(object(sm, "results"), q.key)));
      row.push_back(text(sm, "status"));
      row.push_back(text(sm, "error"));
      classes.push_back(text(sm, "status") == "ok" ? "" : text(sm, "status") == "failed" ? "failed" : "pending");
      t.rows.push_back(row);
    }
    page.raw(table_html(t, classes));
  }
  for (const auto& n : array(c, "notes")) page.callout("note", escape(n.is_string() ? n.get<std::string>() : n.dump()));

  out.figures = sink.drawn;
  out.figures_failed = sink.failed;
  if (sink.failed) problems.push_back(std::to_string(sink.failed) + " figure(s) not drawn: " + sink.first_error);
  if (!problems.empty() && out.completeness == Completeness::complete) out.completeness = Completeness::partial;
  out.problems = problems;
  out.path = write_page(page, problems, out_dir);
  return out;
}

}  // namespace ft4dem::report
