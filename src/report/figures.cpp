#include "report/figures.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "report/html.hpp"

namespace ft4dem::report {
namespace {

// Colours that stay distinct in print and for most colour-blind readers (Okabe-Ito + black).
const std::vector<std::string> COLOURS = {"#000000", "#D55E00", "#0072B2", "#009E73",
                                          "#CC79A7", "#E69F00", "#56B4E9", "#F0E442"};
const std::string& colour(std::size_t i) { return COLOURS[i % COLOURS.size()]; }

constexpr const char* COMMON =
    "set border lw 1.2\n"
    "set tics out nomirror\n"
    "set grid lc rgb '#e0e0e0' lw 1\n"
    "set key noautotitle\n";

bool dimensionless(const std::string& unit) { return unit.empty() || unit == "-" || unit == "1"; }

/// "J/m3" -> "J m^{-3}", "N m" as is.
std::string unit_gnuplot(const std::string& unit) {
  if (unit == "J/m3" || unit == "J m^-3") return "J m^{-3}";
  if (unit == "kg/m3") return "kg m^{-3}";
  return unit;
}

std::string response_axis(const std::string& response, const std::string& unit, const std::string& what = "") {
  std::string s = response + (what.empty() ? "" : " " + what);
  if (!dimensionless(unit)) s += ", " + unit_gnuplot(unit);
  return s;
}

/// A short tick label for a level value: 0.275, 2e+07 -> "2×10^{7}".
std::string level_label(double v) {
  char b[32];
  const double a = std::fabs(v);
  if (a != 0 && (a >= 1e4 || a < 1e-3)) {
    const int e = static_cast<int>(std::floor(std::log10(a)));
    const double m = v / std::pow(10.0, e);
    if (std::fabs(m - std::round(m)) < 1e-9) {
      if (std::fabs(std::round(m) - 1) < 1e-9) std::snprintf(b, sizeof b, "10^{%d}", e);
      else std::snprintf(b, sizeof b, "%.0f×10^{%d}", m, e);
    } else {
      std::snprintf(b, sizeof b, "%.2g×10^{%d}", m, e);
    }
    return b;
  }
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

/// A gnuplot double-quoted string for data files (enhanced text allowed).
std::string dq(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

}  // namespace

double FactorInfo::coded(double x) const {
  if (log && x > 0 && low > 0 && high > low)
    return 2 * (std::log10(x) - 0.5 * (std::log10(low) + std::log10(high))) /
           (std::log10(high) - std::log10(low));
  if (high > low) return 2 * (x - 0.5 * (low + high)) / (high - low);
  return 0;
}

std::string FactorInfo::axis_label() const {
  const std::string n = term_gnuplot(name);
  return dimensionless(unit) ? n : n + ", " + unit_gnuplot(unit);
}

Figure trace_figure(const std::string& id, const std::vector<TraceSeries>& series) {
  Figure f;
  f.id = id;
  f.title = "Blade force, torque and flow energy against time";
  f.width = 760;
  f.height = 760;
  std::ostringstream s;
  s << COMMON << "set multiplot layout 3,1 margins 0.11,0.97,0.08,0.95 spacing 0,0.06\n";
  double t_change = NAN, t_end = 0;
  for (std::size_t k = 0; k < series.size(); ++k) {
    const auto& tr = series[k].trace;
    if (tr.empty()) continue;
    std::ostringstream d;
    const double t0 = tr.t.front();
    for (std::size_t i = 0; i < tr.t.size(); ++i) {
      if (i > 0 && tr.phase[i] != tr.phase[i - 1]) {
        if (std::isnan(t_change)) t_change = tr.t[i - 1] - t0;
        d << "\n";  // break the line between strokes
      }
      d << num(tr.t[i] - t0) << ' ' << num(tr.force[i]) << ' ' << num(tr.torque[i]) << ' '
        << num(tr.energy[i]) << '\n';
    }
    t_end = std::max(t_end, tr.t.back() - t0);
    f.data["s" + std::to_string(k) + ".dat"] = d.str();
  }
  if (!std::isnan(t_change))
    s << "set arrow 1 from first " << num(t_change) << ", graph 0 to first " << num(t_change)
      << ", graph 1 nohead dt 2 lc rgb '#777777'\n";
  s << "set xrange [0:" << num(t_end > 0 ? t_end : 1) << "]\n";
  const char* cols[3] = {"2", "3", "4"};
  const char* ylabel[3] = {"Axial force F, N", "Torque T, N m", "Flow energy E, J"};
  for (int p = 0; p < 3; ++p) {
    s << "set ylabel " << quoted(ylabel[p]) << "\n";
    s << (p == 2 ? "set xlabel 'Time since the start of the test, s'\n" : "unset xlabel\n");
    s << (p == 0 ? "set key top right horizontal font ',10' samplen 2\n" : "set key off\n");
    s << "plot ";
    bool first = true;
    for (std::size_t k = 0; k < series.size(); ++k) {
      if (series[k].trace.empty()) continue;
      s << (first ? "" : ", ") << "'s" << k << ".dat' using 1:" << cols[p] << " with lines lw 1.4 lc rgb '"
        << colour(k) << "' title " << quoted(series[k].label);
      first = false;
    }
    if (first) s << "NaN title 'no trace'";
    s << "\n";
  }
  s << "unset multiplot\n";
  f.script = s.str();
  return f;
}

Figure energy_gradient_figure(const std::string& id, const std::vector<GradientCurve>& curves) {
  Figure f;
  f.id = id;
  f.title = "Energy gradient against blade height";
  std::ostringstream s;
  s << COMMON << "set xlabel 'Blade height above the vessel base, mm'\n"
    << "set ylabel 'Energy gradient, mJ/mm'\n"
    << (curves.size() <= 8 ? "set key top right font ',10' samplen 2\n" : "set key off\n");
  s << "plot ";
  for (std::size_t k = 0; k < curves.size(); ++k) {
    std::ostringstream d;
    for (std::size_t i = 0; i < curves[k].height.size(); ++i)
      d << num(curves[k].height[i] * 1000.0) << ' ' << num(curves[k].gradient[i]) << '\n';
    std::string file = "g";  // built in steps: GCC 12 warns (-Wrestrict) on "g" + to_string
    file += std::to_string(k);
    file += ".dat";
    f.data[file] = d.str();
    s << (k ? ", " : "") << "'" << file << "' using 1:2 with linespoints pt 7 ps 0.4 lw 1.2 lc rgb '"
      << colour(k) << "' title " << quoted(curves[k].stage);
  }
  if (curves.empty()) s << "NaN title 'no energy gradient'";
  s << "\n";
  f.script = s.str();
  return f;
}

Figure compressibility_figure(const std::string& id, const CompressibilityCurve& c) {
  Figure f;
  f.id = id;
  f.title = "Compressibility against normal stress";
  std::ostringstream d;
  for (std::size_t i = 0; i < c.stress.size(); ++i)
    d << num(c.stress[i] / 1000.0) << ' ' << num(c.from_split[i]) << ' ' << num(c.from_surface[i])
      << '\n';
  f.data["cps.dat"] = d.str();
  std::ostringstream s;
  s << COMMON << "set xlabel 'Normal stress, kPa'\nset ylabel 'Compressibility, %'\n"
    << "set key top left font ',10' samplen 2\n"
    << "plot 'cps.dat' using 1:2 with linespoints pt 7 ps 0.6 lw 1.5 lc rgb '" << colour(0)
    << "' title '100 (h_{split} - h) / h_{split}', 'cps.dat' using 1:3 with linespoints pt 5 "
    << "ps 0.6 lw 1.5 lc rgb '" << colour(1) << "' title '100 (h_{surface} - h) / h_{surface}'\n";
  f.script = s.str();
  return f;
}

Figure locus_figure(const std::string& id, const LocusPlot& p) {
  Figure f;
  f.id = id;
  f.title = p.title;
  std::ostringstream d, e;
  double xmax = 0.0;
  for (std::size_t i = 0; i < p.sigma.size(); ++i) {
    d << num(p.sigma[i] / 1000.0) << ' ' << num(p.tau[i] / 1000.0) << '\n';
    xmax = std::max(xmax, p.sigma[i]);
  }
  for (std::size_t i = 0; i < p.pre_sigma.size(); ++i) {
    e << num(p.pre_sigma[i] / 1000.0) << ' ' << num(p.pre_tau[i] / 1000.0) << '\n';
    xmax = std::max(xmax, p.pre_sigma[i]);
  }
  f.data["points.dat"] = d.str().empty() ? "NaN NaN\n" : d.str();
  f.data["pre.dat"] = e.str().empty() ? "NaN NaN\n" : e.str();
  std::ostringstream s;
  s << COMMON << "set xlabel 'Normal stress, kPa'\nset ylabel 'Shear stress, kPa'\n"
    << "set xrange [0:" << num(1.1 * xmax / 1000.0) << "]\nset yrange [0:*]\n"
    << "set key top left font ',10' samplen 2\n"
    << "plot 'points.dat' using 1:2 with points pt 7 ps 0.8 lc rgb '" << colour(0)
    << "' title 'points', 'pre.dat' using 1:2 with points pt 5 ps 0.8 lc rgb '" << colour(1)
    << "' title 'pre-shear', " << num(p.intercept / 1000.0) << " + " << num(p.slope)
    << " * x with lines lw 1.5 lc rgb '" << colour(2) << "' title 'fitted locus'\n";
  f.script = s.str();
  return f;
}

Figure effect_figure(const std::string& id, const std::vector<FactorInfo>& factors, std::size_t fi,
                     const std::vector<std::string>& responses,
                     const std::vector<std::string>& units, const std::vector<EffectRun>& runs) {
  Figure f;
  f.id = id;
  const FactorInfo& fac = factors[fi];
  f.title = "Effect of " + fac.name + " on " + [&] {
    std::string r;
    for (const auto& x : responses) r += (r.empty() ? "" : " and ") + x;
    return r;
  }();
  f.width = 360 * static_cast<int>(std::max<std::size_t>(1, responses.size())) + 40;
  f.height = 400;
  std::ostringstream s;
  s << COMMON << "set multiplot layout 1," << responses.size() << "\n";
  s << "set xrange [-1.45:1.45]\nset offsets 0,0,graph 0.05,graph 0.05\n";
  s << "set xtics (" << dq(level_label(fac.low)) << " -1, " << dq(level_label(fac.centre)) << " 0, "
    << dq(level_label(fac.high)) << " 1)\n";
  s << "set xlabel " << dq(fac.axis_label() + " (low, centre, high)") << "\n";
  // Pairs: runs equal in every other factor (to 1e-9 in coded units).
  std::map<std::string, std::vector<std::size_t>> groups;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::string key;
    for (std::size_t j = 0; j < runs[i].coded.size(); ++j)
      if (j != fi) key += std::to_string(std::lround(runs[i].coded[j] * 1e6)) + ",";
    groups[key].push_back(i);
  }
  for (std::size_t r = 0; r < responses.size(); ++r) {
    std::ostringstream pts, pairs, means;
    std::map<long, std::pair<double, int>> level_sum;
    for (const auto& run : runs) {
      const double x = run.coded[fi], y = run.responses[r];
      if (std::isnan(y)) continue;
      pts << num(x) << ' ' << num(y) << ' ' << dq(run.label) << '\n';
      auto& ls = level_sum[std::lround(x * 1000)];
      ls.first += y;
      ls.second += 1;
    }
    for (const auto& [key, members] : groups) {
      if (members.size() < 2) continue;
      std::vector<std::size_t> m = members;
      std::sort(m.begin(), m.end(), [&](auto a, auto b) { return runs[a].coded[fi] < runs[b].coded[fi]; });
      if (runs[m.front()].coded[fi] == runs[m.back()].coded[fi]) continue;  // replicates
      for (auto i : m) pairs << num(runs[i].coded[fi]) << ' ' << num(runs[i].responses[r]) << '\n';
      pairs << "\n\n";
    }
    for (const auto& [lv, sum] : level_sum) means << num(lv / 1000.0) << ' ' << num(sum.first / sum.second) << '\n';
    const std::string tag = std::to_string(r);
    f.data["points" + tag + ".dat"] = pts.str();
    f.data["pairs" + tag + ".dat"] = pairs.str().empty() ? std::string("NaN NaN\n") : pairs.str();
    f.data["means" + tag + ".dat"] = means.str();
    s << "set ylabel " << dq(response_axis(responses[r], units[r])) << "\n";
    s << "set title " << dq(responses[r]) << "\n";
    s << (r == 0 ? "set key top left font ',9' samplen 2\n" : "set key off\n");
    s << "plot 'pairs" << tag << ".dat' using 1:2 with lines lw 0.8 lc rgb '#9ab6d6' title 'runs differing only in "
      << term_gnuplot(fac.name) << "', "
      << "'points" << tag << ".dat' using 1:2 with points pt 7 ps 0.7 lc rgb '#0072B2' title 'run', "
      << "'means" << tag << ".dat' using 1:2 with linespoints lw 2.5 pt 5 ps 1.1 lc rgb '#D55E00' title 'mean at level'\n";
  }
  s << "unset multiplot\n";
  f.script = s.str();
  return f;
}

Figure norms_figure(const std::string& id, const std::string& response,
                    const std::vector<std::string>& designs, const std::vector<std::string>& terms,
                    const std::vector<std::vector<double>>& norms) {
  Figure f;
  f.id = id;
  f.title = "Normalised Jacobian norms of the final " + response + " models";
  f.width = std::max(520, 70 * static_cast<int>(terms.size()) + 160);
  f.height = 420;
  std::ostringstream d;
  for (std::size_t t = 0; t < terms.size(); ++t) {
    d << dq(term_gnuplot(terms[t]));
    for (std::size_t k = 0; k < designs.size(); ++k) {
      const double v = norms[k][t];
      d << ' ' << num(std::isnan(v) ? 0.0 : v);
    }
    d << '\n';
  }
  f.data["norms.dat"] = d.str();
  std::ostringstream s;
  s << COMMON
    << "set style data histograms\nset style histogram clustered gap 1\n"
       "set style fill solid 0.85 border lc rgb '#333333'\nset boxwidth 0.9\n"
       "set yrange [0:1.12]\nset xtics rotate by 40 right font ',11'\n"
       "set grid noxtics ytics\n"
       "set ylabel 'Normalised norm ||β_{p} ∂y/∂β_{p}|| / max (1)'\n"
       "set xlabel 'Term of the final model'\n"
       "set key top right font ',10' samplen 2\n"
    << "set title " << dq(response) << "\n";
  s << "plot ";
  for (std::size_t k = 0; k < designs.size(); ++k)
    s << (k ? ", " : "") << "'norms.dat' using " << k + 2 << (k == 0 ? ":xtic(1)" : "")
      << " lc rgb '" << colour(k + 1) << "' title " << dq(designs[k]);
  s << "\n";
  f.script = s.str();
  return f;
}

Figure parity_figure(const std::string& id, const std::string& response, const std::string& unit,
                     const std::vector<ParitySeries>& series) {
  Figure f;
  f.id = id;
  f.title = "Parity plot of the " + response + " model against the simulations";
  f.width = 520;
  f.height = 480;
  double lo = INFINITY, hi = -INFINITY;
  std::ostringstream s;
  s << COMMON << "set key top left font ',10' samplen 2\nset size ratio -1\n";
  std::string plot;
  for (std::size_t k = 0; k < series.size(); ++k) {
    std::ostringstream d;
    const auto& p = series[k];
    for (std::size_t i = 0; i < p.observed.size(); ++i) {
      d << num(p.observed[i]) << ' ' << num(p.fitted[i]) << ' '
        << dq(i < p.labels.size() ? p.labels[i] : "") << '\n';
      lo = std::min({lo, p.observed[i], p.fitted[i]});
      hi = std::max({hi, p.observed[i], p.fitted[i]});
    }
    const std::string file = "parity" + std::to_string(k) + ".dat";
    f.data[file] = d.str();
    static const int pts[] = {7, 5, 9, 11, 13};
    plot += ", '" + file + "' using 1:2 with points pt " + std::to_string(pts[k % 5]) +
            " ps 1.0 lc rgb '" + colour(k + 1) + "' title " + dq(p.design);
    if (!p.labels.empty())
      plot += ", '" + file + "' using 1:2:3 with labels offset char 0.9,0.6 font ',8' tc rgb '" +
              colour(k + 1) + "' notitle";
  }
  if (!(hi > lo)) lo = 0, hi = 1;
  const double pad = 0.06 * (hi - lo);
  s << "set xrange [" << num(lo - pad) << ":" << num(hi + pad) << "]\n"
    << "set yrange [" << num(lo - pad) << ":" << num(hi + pad) << "]\n"
    << "set xlabel " << dq(response_axis(response, unit, "from the DEM simulation")) << "\n"
    << "set ylabel " << dq(response_axis(response, unit, "from the fitted model")) << "\n"
    << "set title " << dq(response) << "\n"
    << "plot x with lines dt 2 lc rgb '#777777' title 'model = simulation'" << plot << "\n";
  f.script = s.str();
  return f;
}

Figure biplot_figure(const std::string& id, const std::string& title, const analysis::PcaResults& pca,
                     const std::vector<std::string>& labels, const std::vector<double>& values,
                     const std::string& response, const std::string& unit) {
  Figure f;
  f.id = id;
  f.title = title;
  f.width = 620;
  f.height = 560;
  const std::size_t nv = pca.variables.size();
  const bool two = pca.eigenvalues.size() >= 2;
  double smax = 1e-12, lmax = 1e-12;
  for (const auto& row : pca.scores)
    for (std::size_t c = 0; c < std::min<std::size_t>(2, row.size()); ++c) smax = std::max(smax, std::fabs(row[c]));
  for (std::size_t c = 0; c < std::min<std::size_t>(2, pca.loadings.size()); ++c)
    for (double l : pca.loadings[c]) lmax = std::max(lmax, std::fabs(l));
  const double scale = 0.9 * smax / lmax;  // loadings drawn in score units
  std::ostringstream sc, ld;
  for (std::size_t i = 0; i < pca.scores.size(); ++i) {
    const auto& row = pca.scores[i];
    const double resp = i < values.size() ? values[i] : NAN;
    sc << num(row.empty() ? 0 : row[0]) << ' ' << num(two && row.size() > 1 ? row[1] : 0) << ' '
       << num(resp) << ' ' << dq(i < labels.size() ? labels[i] : std::to_string(i + 1)) << '\n';
  }
  for (std::size_t v = 0; v < nv; ++v) {
    const double l1 = pca.loadings.empty() ? 0 : pca.loadings[0][v];
    const double l2 = two ? pca.loadings[1][v] : 0;
    ld << "0 0 " << num(l1 * scale) << ' ' << num(l2 * scale) << ' ' << dq(term_gnuplot(pca.variables[v])) << '\n';
  }
  f.data["scores.dat"] = sc.str();
  f.data["loadings.dat"] = ld.str();
  auto pc_label = [&](int c) {
    char b[96];
    const bool nu = std::find(pca.non_unique_components.begin(), pca.non_unique_components.end(), c + 1) !=
                    pca.non_unique_components.end();
    std::snprintf(b, sizeof b, "PC%d score (%.1f%% of variance%s)", c + 1,
                  c < static_cast<int>(pca.explained_variance.size()) ? 100 * pca.explained_variance[c] : 0.0,
                  nu ? ", not unique" : "");
    return std::string(b);
  };
  const double lim = 1.25 * smax;
  std::ostringstream s;
  s << COMMON << "set size ratio -1\n"
    << "set xrange [" << num(-lim) << ":" << num(lim) << "]\nset yrange [" << num(-lim) << ":" << num(lim) << "]\n"
    << "set x2range [" << num(-lim / scale) << ":" << num(lim / scale) << "]\n"
    << "set y2range [" << num(-lim / scale) << ":" << num(lim / scale) << "]\n"
    << "set x2tics font ',9' tc rgb '#555555'\nset y2tics font ',9' tc rgb '#555555'\n"
    << "set x2label 'PC1 loading' tc rgb '#555555'\nset y2label 'PC2 loading' tc rgb '#555555'\n"
    << "set xlabel " << dq(pc_label(0)) << "\nset ylabel " << dq(pc_label(1)) << "\n"
    << "set xzeroaxis lt -1 lw 0.6\nset yzeroaxis lt -1 lw 0.6\n"
    << "set palette defined (0 '#0072B2', 1 '#F0E442', 2 '#D55E00')\n"
    << "set cblabel " << dq(response_axis(response, unit)) << "\n"
    << "set colorbox user origin screen 0.90, screen 0.15 size screen 0.025, screen 0.7\n"
    << "set rmargin at screen 0.76\n"
    << "plot 'scores.dat' using 1:2:3 with points pt 5 ps 1.3 lc palette notitle, "
       "'' using 1:2:4 with labels offset char 0.8,0.7 font ',9' notitle, "
       "'loadings.dat' using 1:2:3:4 with vectors head filled size screen 0.015,20 lw 1.6 lc rgb '#000000' notitle, "
       "'' using 3:4:5 with labels offset char 0,0.9 font ',12' tc rgb '#000000' notitle\n";
  f.script = s.str();
  return f;
}

Figure bed_figure(const std::string& id, const VtkPoints& p, const VtkPoints* blade, double vessel_d) {
  Figure f;
  f.id = id;
  f.title = "The bed at the last snapshot";
  f.width = 640;
  f.height = 640;
  std::ostringstream d;
  double zmax = 0, rmean = 0;
  for (std::size_t i = 0; i < p.points.size(); ++i) {
    const auto& x = p.points[i];
    d << num(1e3 * x[0]) << ' ' << num(1e3 * x[1]) << ' ' << num(1e3 * x[2]) << '\n';
    zmax = std::max(zmax, x[2]);
    if (i < p.radius.size()) rmean += p.radius[i];
  }
  rmean = p.radius.empty() ? 0.002 : rmean / static_cast<double>(p.radius.size());
  f.data["particles.dat"] = d.str();
  std::ostringstream b;
  if (blade)
    for (const auto& t : blade->triangles) {
      for (int k : {0, 1, 2, 0}) {
        const auto& v = blade->points[static_cast<std::size_t>(k == 0 ? t[0] : k == 1 ? t[1] : t[2])];
        b << num(1e3 * v[0]) << ' ' << num(1e3 * v[1]) << ' ' << num(1e3 * v[2]) << '\n';
      }
      b << "\n";
    }
  // The view ends a little above the bed: the blade's shaft is cut off there (it is ~10 cm long).
  f.data["blade.dat"] = b.str().empty() ? std::string("NaN NaN NaN\n") : b.str();
  const double r = 500 * vessel_d;
  std::ostringstream s;
  // Point size: about the sphere's diameter on a 640 px figure spanning ~1.6 vessel diameters.
  const double ps = std::clamp(2 * rmean / (1.6 * vessel_d) * 640 / 7.0, 0.3, 4.0);
  s << "set view 68,30,0.9\nset view equal xyz\nset xyplane at 0\n"
    << "set xrange [" << num(-r) << ":" << num(r) << "]\nset yrange [" << num(-r) << ":" << num(r) << "]\n"
    << "set zrange [0:" << num(std::max(1e3 * zmax * 1.35, 2 * r)) << "]\n"
    << "set xlabel 'x, mm'\nset ylabel 'y, mm'\nset zlabel 'z, mm' rotate parallel\n"
    << "set ticslevel 0\nset tics font ',10'\nset key noautotitle\n"
    << "set palette defined (0 '#0072B2', 1 '#E69F00')\nset cblabel 'Height z, mm'\n"
    << "set parametric\nset urange [0:2*pi]\nset vrange [0:1]\nset isosamples 2,2\nset samples 100\n"
    << "splot " << num(r) << "*cos(u), " << num(r) << "*sin(u), 0 with lines lc rgb '#888888' notitle, "
    << "'particles.dat' using 1:2:3:3 with points pt 7 ps " << num(ps) << " lc palette notitle, "
    << "'blade.dat' using 1:2:3 with lines lw 0.5 lc rgb '#444444' notitle\n";
  f.script = s.str();
  return f;
}

}  // namespace ft4dem::report
