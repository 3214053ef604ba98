#include "analysis/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace ft4dem::analysis {
namespace {

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}
std::string g(double v, int digits = 6) {
  if (!std::isfinite(v)) return std::isnan(v) ? "nan" : (v > 0 ? "inf" : "-inf");
  char b[64];
  std::snprintf(b, sizeof b, "%.*g", digits, v);
  return b;
}
std::string g17(double v) { return g(v, 17); }

/// Display width of UTF-8 text (counts code points).
std::size_t width(const std::string& s) {
  std::size_t w = 0;
  for (unsigned char c : s)
    if ((c & 0xC0) != 0x80) ++w;
  return w;
}

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

}  // namespace

std::string paper_style(double est, double ci) {
  const double a = std::fabs(est);
  int e = a > 0 ? static_cast<int>(std::floor(std::log10(a))) : 0;
  if (e == -1 || e == 0) {
    if (std::fabs(std::round(est * 100) / 100) < 10)
      return fmt("%.2f", est) + " ± " + fmt("%.2f", ci);
    e = 1;
  }
  double m = est / std::pow(10.0, e);
  if (std::fabs(std::round(m * 10) / 10) >= 10) {
    ++e;
    m /= 10;
  }
  return fmt("%.1f", m) + " ± " + fmt("%.1f", ci / std::pow(10.0, e)) + " ×10^" +
         std::to_string(e);
}

std::vector<SummaryTable> paper_tables(const AnalysisResults& r) {
  std::vector<SummaryTable> out;
  if (r.designs.empty()) return out;
  std::vector<std::string> responses;
  for (const auto& ra : r.designs.front().responses) responses.push_back(ra.name);
  for (const auto& resp : responses) {
    SummaryTable t;
    t.title = "Summary of significant effects and interactions for the " + resp +
              " empirical model (estimate ± 95% confidence interval; layout of Tables 4-5)";
    t.header = {"Effect/Interaction"};
    // Term order: Eq. 14 order, as in the largest start model.
    std::vector<std::string> order;
    for (const auto& d : r.designs) {
      const auto* ra = d.response(resp);
      if (!ra) continue;
      for (const auto& n : ra->reduction.start_terms)
        if (std::find(order.begin(), order.end(), n) == order.end()) order.push_back(n);
      t.header.push_back(d.name);
    }
    for (const auto& term : order) {
      bool any = false;
      std::vector<std::string> row = {term};
      for (const auto& d : r.designs) {
        const auto* ra = d.response(resp);
        if (!ra) continue;
        const auto* te = ra->final_fit().term(term);
        row.push_back(te ? paper_style(te->estimate, te->ci95) : "–");
        any |= te != nullptr;
      }
      if (any) t.rows.push_back(row);
    }
    auto add = [&](const std::string& label, auto value) {
      std::vector<std::string> row = {label};
      for (const auto& d : r.designs)
        if (const auto* ra = d.response(resp)) row.push_back(value(ra->final_fit()));
      t.rows.push_back(row);
    };
    add("R² value", [](const OlsResults& f) { return fmt("%.2f", f.r2); });
    add("F-value", [](const OlsResults& f) { return f.f ? fmt("%.0f", *f.f) : "–"; });
    add("F_crit (overall)", [](const OlsResults& f) { return f.f_crit ? fmt("%.2f", *f.f_crit) : "–"; });
    add("n, p", [](const OlsResults& f) { return std::to_string(f.n) + ", " + std::to_string(f.p); });
    t.notes.push_back("encoding: " + r.encoding + "; rule: " + r.rule.label() +
                      "; R² = 1 - SSE/Σ(y-ȳ)²; F = [Σ(ŷ-ȳ)²/(p-1)] / [SSE/(n-p)]");
    out.push_back(t);
  }
  return out;
}

SummaryTable model_table(const DesignAnalysis& d, const ResponseAnalysis& ra) {
  const auto& f = ra.final_fit();
  SummaryTable t;
  t.title = ra.name + " (" + ra.unit + "), design " + d.name + ": final model";
  t.header = {"term", "estimate", "std_error", "ci95", "t", "p_value", "norm", "norm_normalised"};
  for (const auto& te : f.terms)
    t.rows.push_back({te.name, g(te.estimate), g(te.std_error), g(te.ci95), g(te.t, 4),
                      g(te.p_value, 3), g(te.norm, 4), fmt("%.3f", te.norm_normalised)});
  std::ostringstream s;
  s << "n = " << f.n << ", p = " << f.p << ", df_resid = " << f.df_resid << ", s = " << g(f.s, 4)
    << ", R² = " << g(f.r2, 4) << ", R² (uncentred) = " << g(f.r2_uncentred, 4);
  if (f.f) s << ", F = " << g(*f.f, 4) << " (F_crit " << g(*f.f_crit, 3) << ", p " << g(*f.f_p_value, 3) << ")";
  t.notes.push_back(s.str());
  t.notes.push_back("start: " + ra.start_level + ", " + std::to_string(ra.reduction.start_terms.size()) +
                    " terms, R² = " + g(ra.reduction.start_fit.r2, 4));
  for (const auto& n : ra.notes) t.notes.push_back(n);
  return t;
}

SummaryTable elimination_table(const DesignAnalysis& d, const ResponseAnalysis& ra) {
  SummaryTable t;
  t.title = ra.name + ", design " + d.name + ": elimination path";
  t.header = {"step", "term", "norm", "p_before", "partial_F", "F_crit", "result"};
  for (const auto& s : ra.reduction.steps)
    t.rows.push_back({std::to_string(s.step), s.term, g(s.norm, 4), std::to_string(s.p_before),
                      g(s.partial_f, 4), fmt("%.3f", s.f_crit), s.accepted ? "removed" : "kept"});
  std::string rk;
  for (const auto& n : ra.reduction.ranking) rk += (rk.empty() ? "" : " < ") + n;
  t.notes.push_back("starting ranking (Eq. 8 norm, least sensitive first): " + rk);
  return t;
}

SummaryTable pca_table(const DesignAnalysis& d, const ResponseAnalysis& ra) {
  SummaryTable t;
  const auto& p = ra.pca;
  t.title = "PCA of [encoded factors, " + ra.name + "], design " + d.name + " (autoscaled)";
  t.header = {"component", "eigenvalue", "explained_%"};
  for (const auto& v : p.variables) t.header.push_back(v);
  for (std::size_t c = 0; c < p.eigenvalues.size(); ++c) {
    const bool nu = std::find(p.non_unique_components.begin(), p.non_unique_components.end(),
                              static_cast<int>(c + 1)) != p.non_unique_components.end();
    std::vector<std::string> row = {"PC" + std::to_string(c + 1), fmt("%.4f", p.eigenvalues[c]),
                                    fmt("%.2f", 100 * p.explained_variance[c])};
    for (std::size_t v = 0; v < p.variables.size(); ++v)
      row.push_back(nu ? "(not unique)" : fmt("%.3f", p.loadings[c][v]));
    t.rows.push_back(row);
  }
  t.notes = p.notes;
  return t;
}

std::string render_text(const SummaryTable& t) {
  std::vector<std::size_t> w(t.header.size(), 0);
  for (std::size_t c = 0; c < t.header.size(); ++c) w[c] = width(t.header[c]);
  for (const auto& r : t.rows)
    for (std::size_t c = 0; c < r.size() && c < w.size(); ++c) w[c] = std::max(w[c], width(r[c]));
  std::ostringstream o;
  auto line = [&](const std::vector<std::string>& r) {
    for (std::size_t c = 0; c < r.size() && c < w.size(); ++c) {
      o << (c ? "  " : "") << r[c];
      if (c + 1 < r.size()) o << std::string(w[c] - width(r[c]), ' ');
    }
    o << "\n";
  };
  std::size_t total = 0;
  for (auto x : w) total += x + 2;
  o << t.title << "\n" << std::string(total > 2 ? total - 2 : 0, '-') << "\n";
  line(t.header);
  o << std::string(total > 2 ? total - 2 : 0, '-') << "\n";
  for (const auto& r : t.rows) line(r);
  for (const auto& n : t.notes) o << "  note: " << n << "\n";
  return o.str();
}

std::string render_csv(const SummaryTable& t) {
  std::ostringstream o;
  auto line = [&](const std::vector<std::string>& r) {
    for (std::size_t c = 0; c < r.size(); ++c) o << (c ? "," : "") << csv_cell(r[c]);
    o << "\n";
  };
  line(t.header);
  for (const auto& r : t.rows) line(r);
  return o.str();
}

std::string render_all_text(const AnalysisResults& r) {
  std::ostringstream o;
  o << "ft4dem analyze: " << r.source << "\n";
  o << "encoding (" << r.encoding << "):";
  for (const auto& f : r.factors) o << "  " << f.name << " = " << f.transform_label();
  o << "\nreduction rule: " << r.rule.label() << " (alpha " << r.rule.alpha << ")\n";
  for (const auto& n : r.notes) o << "note: " << n << "\n";
  for (const auto& d : r.designs) {
    o << "design " << d.name << ": " << d.rows.size() << " runs (rows";
    for (auto x : d.rows) o << " " << x;
    o << ")\n";
    for (const auto& n : d.notes) o << "  note: " << n << "\n";
  }
  o << "\n";
  for (const auto& t : paper_tables(r)) o << render_text(t) << "\n";
  for (const auto& d : r.designs)
    for (const auto& ra : d.responses) {
      o << render_text(elimination_table(d, ra)) << "\n";
      o << render_text(model_table(d, ra)) << "\n";
      if (ra.has_pca) o << render_text(pca_table(d, ra)) << "\n";
    }
  return o.str();
}

void write_outputs(const AnalysisResults& r, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw InputError(dir + ": cannot create the output folder: " + ec.message());
  auto write = [&](const std::string& name, const std::string& text) {
    const std::string path = (fs::path(dir) / name).string();
    std::ofstream out(path);
    if (!out) throw InputError(path + ": cannot write");
    out << text;
  };
  write("analysis.json", to_json(r).dump(2) + "\n");
  write("tables.txt", render_all_text(r));

  std::ostringstream models, terms, elim, fits, load, scores;
  models << "design,response,start_level,n,p,df_resid,R2,R2_uncentred,F,F_crit,F_p_value,s,sse\n";
  terms << "design,response,term,estimate,std_error,ci95,t,p_value,norm,norm_normalised\n";
  elim << "design,response,step,term,norm,p_before,partial_F,F_crit,accepted\n";
  fits << "design,response,row,point,observed,fitted,residual\n";
  load << "design,response,component,eigenvalue,explained_variance,unique,variable,loading\n";
  scores << "design,response,row,point,component,score\n";
  auto o = [](const std::optional<double>& v) { return v ? g17(*v) : std::string(); };
  for (const auto& d : r.designs)
    for (const auto& ra : d.responses) {
      const auto& f = ra.final_fit();
      const std::string key = csv_cell(d.name) + "," + csv_cell(ra.name) + ",";
      models << key << ra.start_level << "," << f.n << "," << f.p << "," << f.df_resid << ","
             << g17(f.r2) << "," << g17(f.r2_uncentred) << "," << o(f.f) << "," << o(f.f_crit)
             << "," << o(f.f_p_value) << "," << g17(f.s) << "," << g17(f.sse) << "\n";
      for (const auto& t : f.terms)
        terms << key << csv_cell(t.name) << "," << g17(t.estimate) << "," << g17(t.std_error) << ","
              << g17(t.ci95) << "," << g17(t.t) << "," << g17(t.p_value) << "," << g17(t.norm) << ","
              << g17(t.norm_normalised) << "\n";
      for (const auto& s : ra.reduction.steps)
        elim << key << s.step << "," << csv_cell(s.term) << "," << g17(s.norm) << "," << s.p_before
             << "," << g17(s.partial_f) << "," << g17(s.f_crit) << ","
             << (s.accepted ? "true" : "false") << "\n";
      for (std::size_t i = 0; i < d.rows.size(); ++i)
        fits << key << d.rows[i] << "," << csv_cell(d.points[i]) << "," << g17(ra.observed[i]) << ","
             << g17(f.fitted[i]) << "," << g17(f.residuals[i]) << "\n";
      if (!ra.has_pca) continue;
      const auto& p = ra.pca;
      for (std::size_t c = 0; c < p.eigenvalues.size(); ++c) {
        const bool nu = std::find(p.non_unique_components.begin(), p.non_unique_components.end(),
                                  static_cast<int>(c + 1)) != p.non_unique_components.end();
        for (std::size_t v = 0; v < p.variables.size(); ++v)
          load << key << c + 1 << "," << g17(p.eigenvalues[c]) << "," << g17(p.explained_variance[c])
               << "," << (nu ? "false" : "true") << "," << csv_cell(p.variables[v]) << ","
               << g17(p.loadings[c][v]) << "\n";
      }
      for (std::size_t i = 0; i < p.scores.size(); ++i)
        for (std::size_t c = 0; c < p.scores[i].size(); ++c)
          scores << key << d.rows[i] << "," << csv_cell(d.points[i]) << "," << c + 1 << ","
                 << g17(p.scores[i][c]) << "\n";
    }
  const auto tables = paper_tables(r);  // one per response, in the first design's order
  for (std::size_t i = 0; i < tables.size(); ++i)
    write("paper_table_" + r.designs.front().responses[i].name + ".csv", render_csv(tables[i]));
  write("models.csv", models.str());
  write("terms.csv", terms.str());
  write("elimination.csv", elim.str());
  write("fits.csv", fits.str());
  write("pca_loadings.csv", load.str());
  write("pca_scores.csv", scores.str());
}

}  // namespace ft4dem::analysis
