#include "report/sections.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include "analysis/summary.hpp"

namespace ft4dem::report {
namespace {

using analysis::AnalysisResults;
using analysis::CsvTable;
using analysis::DesignAnalysis;
using analysis::ResponseAnalysis;

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

bool usable(const CsvTable& t, std::size_t row, const std::string& status_column) {
  if (!t.has(status_column)) return true;
  return trim(t.cell(row, t.column(status_column))) == "ok";
}

std::string fixed(double v, int decimals) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

/// Terms containing factor `f` ("mu_s" in "mu_s*mu_r", not in "mu_s2").
bool term_has(const std::string& term, const std::string& f) {
  std::size_t start = 0;
  while (start <= term.size()) {
    auto end = term.find('*', start);
    if (end == std::string::npos) end = term.size();
    std::string part = term.substr(start, end - start);
    if (part.size() > 2 && part.compare(part.size() - 2, 2, "^2") == 0) part.resize(part.size() - 2);
    if (part == f) return true;
    start = end + 1;
  }
  return false;
}

std::string list_html(const std::vector<std::string>& items, const std::string& last = " and ") {
  std::string o;
  for (std::size_t i = 0; i < items.size(); ++i)
    o += (i == 0 ? "" : i + 1 == items.size() ? last : ", ") + items[i];
  return o;
}

}  // namespace

std::string fmt_g(double v, int digits) {
  if (std::isnan(v)) return "–";
  char b[48];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}

std::string FigureSink::html(const Figure& f) {
  const RenderedFigure r = gnuplot.render(f);
  if (r.svg.empty()) {
    ++failed;
    if (first_error.empty()) first_error = r.error;
  } else {
    ++drawn;
  }
  return figure_html(f, r);
}

std::map<std::string, std::string> read_units_line(const std::string& path) {
  std::map<std::string, std::string> units;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] != '#') break;
    const auto pos = line.find("units:");
    if (pos == std::string::npos) continue;
    std::stringstream items(line.substr(pos + 6));
    for (std::string item; std::getline(items, item, ',');) {
      item = trim(item);
      const auto sp = item.find(' ');
      if (sp != std::string::npos) units[item.substr(0, sp)] = trim(item.substr(sp + 1));
    }
  }
  return units;
}

std::vector<FactorInfo> factor_infos(const CsvTable& t, const std::vector<analysis::FactorEncoding>& factors,
                                     const std::map<std::string, std::string>& units,
                                     const std::string& status_column) {
  std::vector<FactorInfo> out;
  for (const auto& f : factors) {
    FactorInfo fi;
    fi.name = f.name;
    fi.log = f.log10;
    const auto u = units.find(f.column);
    fi.unit = u != units.end() ? u->second : (f.unit == "1" ? "-" : f.unit);
    if (!t.has(f.column)) continue;
    const auto c = t.column(f.column);
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t r = 0; r < t.rows(); ++r) {
      if (!usable(t, r, status_column)) continue;
      double v = 0;
      if (!analysis::parse_double(t.cell(r, c), v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (!std::isfinite(lo)) lo = hi = 0;
    fi.low = lo;
    fi.high = hi;
    fi.centre = fi.log && lo > 0 ? std::sqrt(lo * hi) : 0.5 * (lo + hi);
    out.push_back(fi);
  }
  return out;
}

std::vector<Alias> find_aliases(const CsvTable& t, const AnalysisResults& res,
                                const std::vector<FactorInfo>& factors) {
  std::vector<Alias> out;
  const std::size_t k = factors.size();
  std::vector<std::size_t> cols;
  for (const auto& f : factors) {
    std::string column = f.name;
    for (const auto& e : res.factors)
      if (e.name == f.name) column = e.column;
    if (!t.has(column)) return out;
    cols.push_back(t.column(column));
  }
  for (const auto& d : res.designs) {
    // Factorial runs of the design, coded.
    std::vector<std::vector<double>> x;
    for (long row : d.rows) {
      std::vector<double> z(k);
      bool factorial = true;
      for (std::size_t j = 0; j < k; ++j) {
        double v = 0;
        analysis::parse_double(t.cell(static_cast<std::size_t>(row - 1), cols[j]), v);
        z[j] = factors[j].coded(v);
        factorial &= std::fabs(std::fabs(z[j]) - 1) < 1e-6;
      }
      if (factorial) x.push_back(z);
    }
    if (x.size() < 2) continue;
    // Columns: main effects, then two-factor interactions.
    struct Col { std::string name; std::vector<double> v; };
    std::vector<Col> c;
    for (std::size_t a = 0; a < k; ++a) {
      Col col{factors[a].name, {}};
      for (const auto& z : x) col.v.push_back(z[a]);
      c.push_back(col);
    }
    for (std::size_t a = 0; a < k; ++a)
      for (std::size_t b = a + 1; b < k; ++b) {
        Col col{factors[a].name + "*" + factors[b].name, {}};
        for (const auto& z : x) col.v.push_back(z[a] * z[b]);
        c.push_back(col);
      }
    const double n = static_cast<double>(x.size());
    for (std::size_t i = 0; i < c.size(); ++i)
      for (std::size_t j = std::max(i + 1, k); j < c.size(); ++j) {
        double dot = 0;
        for (std::size_t r = 0; r < x.size(); ++r) dot += c[i].v[r] * c[j].v[r];
        if (std::fabs(std::fabs(dot) - n) < 1e-6) out.push_back({d.name, c[i].name, c[j].name, dot > 0 ? 1 : -1});
      }
  }
  return out;
}

std::string AnalysisView::label(const std::string& d) const {
  const auto it = design_labels.find(d);
  return it == design_labels.end() ? d : it->second;
}

std::string results_table_html(const CsvTable& t, const std::vector<FactorInfo>& factors,
                               const std::vector<std::string>& responses,
                               const std::map<std::string, std::string>& units) {
  analysis::SummaryTable s;
  std::vector<std::size_t> cols;
  std::vector<std::string> row_classes;
  auto add = [&](const std::string& column, const std::string& header) {
    if (!t.has(column)) return;
    cols.push_back(t.column(column));
    s.header.push_back(header);
  };
  add("point", "point");
  for (const auto& f : factors) {
    const auto u = units.find(f.name);
    const std::string unit = u != units.end() ? u->second : f.unit;
    add(f.name, f.name + (unit.empty() || unit == "-" || unit == "1" ? "" : " (" + unit + ")"));
  }
  for (const auto& r : responses) {
    const auto u = units.find(r);
    add(r, r + " (" + (u != units.end() ? u->second : "J") + ")");
  }
  for (const char* extra : {"bed_mass", "designs", "status", "error"}) {
    const auto u = units.find(extra);
    add(extra, std::string(extra) + (u != units.end() ? " (" + u->second + ")" : ""));
  }
  const bool has_status = t.has("status");
  int failed = 0, pending = 0;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    std::vector<std::string> row;
    for (auto c : cols) {
      // Shortest exact numbers (results.csv) are 17 digits; 4 significant digits read better.
      double x = 0;
      const std::string& cell = t.cell(r, c);
      const bool numeric = t.header()[c] != "point" && analysis::parse_double(cell, x);
      row.push_back(numeric ? fmt_g(x, 4) : cell);
    }
    if (!t.has("point")) row.insert(row.begin(), std::to_string(r + 1));
    s.rows.push_back(row);
    const std::string st = has_status ? trim(t.cell(r, t.column("status"))) : "ok";
    row_classes.push_back(st == "ok" ? "" : st == "pending" ? "pending" : "failed");
    failed += st != "ok" && st != "pending";
    pending += st == "pending";
  }
  if (!t.has("point")) s.header.insert(s.header.begin(), "row");
  s.title = "Results (layout of Table 3): " + std::to_string(t.rows()) + " runs" +
            (failed ? ", " + std::to_string(failed) + " failed (red, left out of the analysis)" : "") +
            (pending ? ", " + std::to_string(pending) + " pending (amber)" : "");
  s.notes.push_back("source: " + t.source());
  return table_html(s, row_classes);
}

void add_models(HtmlPage& page, const AnalysisView& v) {
  const auto& res = v.results;
  std::ostringstream o;
  o << "<p>Effects-and-interactions models (Eq. 14) reduced by the Jacobian-ranked elimination "
       "(Eqs 8-9), encoding <code>"
    << escape(res.encoding) << "</code>:";
  for (const auto& f : res.factors) o << " " << term_html(f.name) << " = " << escape(f.transform_label()) << ";";
  o << " rule <code>" << escape(res.rule.label()) << "</code>, α = " << res.rule.alpha
    << ". Designs: ";
  std::vector<std::string> ds;
  for (const auto& d : res.designs) ds.push_back(escape(v.label(d.name)) + " (" + std::to_string(d.rows.size()) + " runs)");
  o << list_html(ds) << ".</p>\n";
  page.raw(o.str());
  for (const auto& n : res.notes) page.callout("note", escape(n));
  for (auto t : analysis::paper_tables(res)) {
    for (std::size_t i = 1; i < t.header.size(); ++i) t.header[i] = v.label(t.header[i]);
    page.raw(table_html(t, {}, true));
    // The folded detail of each model of this response.
    const std::string resp = [&] {
      for (const auto& ra : res.designs.front().responses)
        if (t.title.find(" " + ra.name + " ") != std::string::npos) return ra.name;
      return std::string();
    }();
    for (const auto& d : res.designs) {
      const auto* ra = d.response(resp);
      if (!ra) continue;
      const auto& f = ra->final_fit();
      int removed = 0;
      for (const auto& s : ra->reduction.steps) removed += s.accepted;
      std::ostringstream sum;
      sum << escape(ra->name) << ", " << escape(v.label(d.name)) << ": final model of " << f.p
          << " terms, R² " << fixed(f.r2, 3) << " — elimination path (" << ra->reduction.steps.size()
          << " tries, " << removed << " removed from " << ra->reduction.start_terms.size() << " terms, start "
          << escape(ra->start_level) << ")";
      std::string body = table_html(analysis::model_table(d, *ra), {}, true) +
                         table_html(analysis::elimination_table(d, *ra), {}, false);
      analysis::SummaryTable start;
      start.title = "Start model (" + ra->start_level + ")";
      start.header = {"term", "estimate", "ci95", "norm", "norm_normalised"};
      for (const auto& te : ra->reduction.start_fit.terms)
        start.rows.push_back({te.name, fmt_g(te.estimate), fmt_g(te.ci95), fmt_g(te.norm, 4), fixed(te.norm_normalised, 3)});
      body += table_html(start, {}, true);
      page.raw("<details><summary>" + sum.str() + "</summary>\n" + body + "</details>\n");
    }
  }
}

void add_analysis_figures(HtmlPage& page, FigureSink& sink, const AnalysisView& v) {
  const auto& res = v.results;
  if (res.designs.empty()) return;
  const DesignAnalysis& main = res.designs.front();
  std::vector<std::string> responses, units;
  for (const auto& ra : main.responses) {
    responses.push_back(ra.name);
    units.push_back(ra.unit);
  }
  // Runs of the first (largest) design for the effect plots.
  std::vector<EffectRun> runs;
  std::vector<std::size_t> fcols;
  for (const auto& f : v.factors) {
    std::string column = f.name;
    for (const auto& e : res.factors)
      if (e.name == f.name) column = e.column;
    fcols.push_back(v.table.column(column));
  }
  for (std::size_t i = 0; i < main.rows.size(); ++i) {
    EffectRun r;
    r.label = main.points[i];
    const auto row = static_cast<std::size_t>(main.rows[i] - 1);
    for (std::size_t j = 0; j < v.factors.size(); ++j) {
      double x = 0;
      analysis::parse_double(v.table.cell(row, fcols[j]), x);
      r.coded.push_back(v.factors[j].coded(x));
    }
    for (const auto& ra : main.responses) r.responses.push_back(i < ra.observed.size() ? ra.observed[i] : NAN);
    runs.push_back(r);
  }
  page.subsection("Effects of each factor (Figs 4-7)");
  for (std::size_t fi = 0; fi < v.factors.size(); ++fi) {
    Figure f = effect_figure("effect-" + v.factors[fi].name, v.factors, fi, responses, units, runs);
    f.caption = "Effect of " + term_html(v.factors[fi].name) + " on " + escape(list_html(responses)) + " (" +
                escape(v.label(main.name)) + ", " + std::to_string(runs.size()) +
                " runs): every run at its level, the mean at each level in bold; thin lines join runs "
                "that differ only in this factor (none in a fractional design of resolution III).";
    page.raw(sink.html(f));
  }
  page.subsection("Normalised Jacobian norms (Fig. 9)");
  std::vector<std::string> dnames;
  for (const auto& d : res.designs) dnames.push_back(v.label(d.name));
  for (const auto& resp : responses) {
    std::vector<std::string> terms;
    for (const auto& d : res.designs)
      if (const auto* ra = d.response(resp))
        for (const auto& n : ra->reduction.start_terms)
          if (ra->final_fit().term(n) && std::find(terms.begin(), terms.end(), n) == terms.end()) terms.push_back(n);
    // Eq. 14 order: as listed by the largest start model.
    std::vector<std::string> order;
    for (const auto& d : res.designs)
      if (const auto* ra = d.response(resp))
        for (const auto& n : ra->reduction.start_terms)
          if (std::find(order.begin(), order.end(), n) == order.end()) order.push_back(n);
    std::stable_sort(terms.begin(), terms.end(), [&](const auto& a, const auto& b) {
      return std::find(order.begin(), order.end(), a) < std::find(order.begin(), order.end(), b);
    });
    std::vector<std::vector<double>> norms;
    for (const auto& d : res.designs) {
      std::vector<double> row;
      const auto* ra = d.response(resp);
      for (const auto& t : terms) {
        const auto* te = ra ? ra->final_fit().term(t) : nullptr;
        row.push_back(te ? te->norm_normalised : NAN);
      }
      norms.push_back(row);
    }
    Figure f = norms_figure("norms-" + resp, resp, dnames, terms, norms);
    f.caption = "Normalised norms of the Jacobian (Eq. 8, |β<sub>p</sub>|·‖X<sub>p</sub>‖ divided by the "
                "largest in the model) of the final " + escape(resp) +
                " models; a missing bar: the term was eliminated from that design's model.";
    page.raw(sink.html(f));
  }
  page.subsection("Parity plots (Fig. 10)");
  page.raw("<div class=\"grid2\">\n");
  for (const auto& resp : responses) {
    std::vector<ParitySeries> series;
    std::string unit = "J";
    for (const auto& d : res.designs)
      if (const auto* ra = d.response(resp)) {
        unit = ra->unit;
        ParitySeries p{v.label(d.name), ra->observed, ra->final_fit().fitted, {}};
        if (d.points.size() <= 20) p.labels = d.points;
        series.push_back(p);
      }
    Figure f = parity_figure("parity-" + resp, resp, unit, series);
    f.caption = "Final " + escape(resp) + " model against the simulated values, per design; the dashed "
                "line is equality. Points are labelled with their run number where there are few.";
    page.raw(sink.html(f));
  }
  page.raw("</div>\n");
  page.subsection("PCA biplots (Figs 11-12)");
  page.raw("<div class=\"grid2\">\n");
  std::string tables;
  for (const auto& resp : responses)
    for (const auto& d : res.designs) {
      const auto* ra = d.response(resp);
      if (!ra || !ra->has_pca) continue;
      const std::string title = "PCA biplot, " + resp + ", " + v.label(d.name);
      Figure f = biplot_figure("pca-" + resp + "-" + d.name, title, ra->pca, d.points, ra->observed, resp, ra->unit);
      std::string nu;
      if (!ra->pca.non_unique_components.empty()) {
        std::vector<std::string> pcs;
        for (int c : ra->pca.non_unique_components) pcs.push_back("PC" + std::to_string(c));
        nu = " " + list_html(pcs) + " have equal eigenvalues and are not unique (any rotation of them fits "
             "equally well): read no meaning into their individual loadings.";
      }
      f.caption = escape(title) + ": scores of the runs on PC1 and PC2 (squares, labelled with the run, coloured "
                  "by " + escape(resp) + ") and the loadings of the autoscaled variables (arrows, top and right "
                  "axes)." + escape(nu);
      page.raw(sink.html(f));
      tables += table_html(analysis::pca_table(d, *ra), {}, false);
    }
  page.raw("</div>\n");
  if (!tables.empty()) page.raw("<details><summary>PCA eigenvalues and loadings</summary>\n" + tables + "</details>\n");
}

void add_findings(HtmlPage& page, const AnalysisView& v, const std::vector<Alias>& aliases) {
  const auto& res = v.results;
  if (res.designs.empty()) return;
  const DesignAnalysis& main = res.designs.front();
  std::ostringstream o;
  o << "<p>Generated from the numbers above: the normalised Jacobian norms (Eq. 8) of the final models of "
       "the " << escape(v.label(main.name)) << " (" << main.rows.size()
    << " runs), the terms kept in each design, and the first principal component.</p>\n<ol class=\"ranked\">\n";
  for (const auto& ra : main.responses) {
    const auto& fit = ra.final_fit();
    struct Rank { std::string factor; double norm; std::vector<std::string> terms; };
    std::vector<Rank> ranks;
    std::vector<std::string> absent;
    for (const auto& f : v.factors) {
      Rank r{f.name, 0, {}};
      for (const auto& te : fit.terms)
        if (term_has(te.name, f.name)) {
          r.norm = std::max(r.norm, te.norm_normalised);
          r.terms.push_back(term_html(te.name) + " " + fixed(te.norm_normalised, 2));
        }
      if (r.terms.empty()) absent.push_back(term_html(f.name));
      else ranks.push_back(r);
    }
    std::stable_sort(ranks.begin(), ranks.end(), [](const Rank& a, const Rank& b) { return a.norm > b.norm; });
    o << "<li><strong>" << escape(ra.name) << "</strong> (R² " << fixed(fit.r2, 2) << "): ";
    if (ranks.empty()) {
      o << "no factor term is left in the final model";
    } else {
      std::vector<std::string> parts;
      for (const auto& r : ranks)
        parts.push_back("<strong>" + term_html(r.factor) + "</strong> (" + list_html(r.terms, ", ") + ")");
      o << "driven by " << list_html(parts, "; then ") << ", in order of the largest normalised norm of "
           "the terms that contain each factor";
    }
    if (!absent.empty()) o << "; " << list_html(absent) << (absent.size() == 1 ? " has" : " have") << " no term in the final model";
    if (const auto* ic = fit.term("intercept"); ic && ic->norm_normalised > 0.999)
      o << "; the intercept is the largest term: much of " << escape(ra.name)
        << " does not change with these factors";
    o << ".";
    // Consistency over designs.
    if (res.designs.size() > 1) {
      std::vector<std::string> every, some;
      for (const auto& f : v.factors) {
        std::vector<std::string> in;
        for (const auto& d : res.designs)
          if (const auto* r2 = d.response(ra.name))
            for (const auto& te : r2->final_fit().terms)
              if (term_has(te.name, f.name)) {
                in.push_back(v.label(d.name));
                break;
              }
        if (in.size() == res.designs.size()) every.push_back(term_html(f.name));
        else if (!in.empty()) some.push_back(term_html(f.name) + " only in " + escape(list_html(in)));
      }
      o << " Over the designs: " << (every.empty() ? std::string("no factor") : list_html(every))
        << (every.size() == 1 ? " is" : " are") << " in every final model";
      if (!some.empty()) o << "; " << list_html(some, "; ");
      o << ".";
    }
    if (ra.has_pca && !ra.pca.loadings.empty()) {
      const auto& p = ra.pca;
      const auto& l = p.loadings[0];
      std::size_t ri = p.variables.size() - 1;
      std::vector<std::pair<double, std::string>> big;
      for (std::size_t j = 0; j < p.variables.size(); ++j)
        if (j != ri && std::fabs(l[j]) >= 0.3) big.emplace_back(std::fabs(l[j]), term_html(p.variables[j]) + " (" + (l[j] > 0 ? "+" : "") + fixed(l[j], 2) + ")");
      std::sort(big.begin(), big.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
      std::vector<std::string> names;
      for (const auto& b : big) names.push_back(b.second);
      o << " PCA: PC1 (" << fixed(100 * p.explained_variance[0], 1) << "% of the variance) loads "
        << escape(ra.name) << " at " << fixed(l[ri], 2);
      if (!names.empty())
        o << " together with " << list_html(names)
          << ": on PC1, a factor with the sign of " << escape(ra.name) << " goes with a higher "
          << escape(ra.name) << ", one with the opposite sign with a lower";
      else
        o << "; no factor loads PC1 strongly (|loading| ≥ 0.3)";
      o << ".";
    }
    o << "</li>\n";
  }
  o << "</ol>\n";
  page.raw(o.str());

  // Caveats.
  std::vector<std::string> cav = v.caveats;
  std::map<std::string, std::vector<std::string>> by_design;
  for (const auto& a : aliases)
    by_design[a.design].push_back(term_html(a.a) + (a.sign > 0 ? " = " : " = −") + term_html(a.b));
  for (const auto& [d, list] : by_design) {
    const std::size_t shown = std::min<std::size_t>(list.size(), 12);
    std::vector<std::string> head(list.begin(), list.begin() + static_cast<long>(shown));
    cav.push_back("Aliasing in " + escape(v.label(d)) + " (fractional design, factorial runs): " +
                  list_html(head, ", ") + (list.size() > shown ? ", … (" + std::to_string(list.size()) + " pairs)" : "") +
                  ". An aliased pair has one estimate between them: the model cannot tell which of the two acts, "
                  "so a main effect kept in this design may be the interaction it is aliased with.");
  }
  std::map<std::string, std::vector<std::string>> non_unique;  // "PC2, PC3" -> where
  for (const auto& d : res.designs)
    for (const auto& ra : d.responses)
      if (ra.has_pca && !ra.pca.non_unique_components.empty()) {
        std::vector<std::string> pcs;
        for (int c : ra.pca.non_unique_components) pcs.push_back("PC" + std::to_string(c));
        non_unique[list_html(pcs)].push_back(escape(ra.name) + " " + escape(v.label(d.name)));
      }
  for (const auto& [pcs, where] : non_unique)
    cav.push_back("PCA (" + list_html(where, ", ") + "): " + pcs +
                  " share one eigenvalue and are not unique (expected when the factors are uncorrelated, "
                  "as in an orthogonal design): their loadings are one arbitrary basis of that subspace, so "
                  "their individual loadings, PC2's included, are not interpreted here (the paper's Figs 11-12 do).");
  for (const auto& d : res.designs) {
    for (const auto& n : d.notes) cav.push_back(escape(v.label(d.name)) + ": " + escape(n));
    for (const auto& ra : d.responses) {
      for (const auto& n : ra.notes) cav.push_back(escape(ra.name) + ", " + escape(v.label(d.name)) + ": " + escape(n));
      const auto& f = ra.final_fit();
      if (f.r2 < 0.8)
        cav.push_back(escape(ra.name) + ", " + escape(v.label(d.name)) + ": the final model explains only " +
                      fixed(100 * f.r2, 0) + "% of the variance (R²).");
      if (f.df_resid < 3)
        cav.push_back(escape(ra.name) + ", " + escape(v.label(d.name)) + ": only " + std::to_string(f.df_resid) +
                      " residual degrees of freedom; the confidence intervals and F-tests are weak.");
    }
  }
  for (const auto& n : res.notes) cav.push_back(escape(n));
  if (!cav.empty()) {
    std::string h = "<strong>Caveats</strong><ul>\n";
    for (const auto& c : cav) h += "<li>" + c + "</li>\n";
    page.callout("note", h + "</ul>");
  }
}

}  // namespace ft4dem::report
