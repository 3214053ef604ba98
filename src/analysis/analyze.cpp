#include "analysis/analyze.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/version.hpp"

namespace ft4dem::analysis {
namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep)) {
    const auto b = cur.find_first_not_of(' ');
    const auto e = cur.find_last_not_of(' ');
    if (b != std::string::npos) out.push_back(cur.substr(b, e - b + 1));
  }
  return out;
}

struct Usable {
  std::vector<std::size_t> rows;  // 0-based data rows whose status is ok
  std::vector<std::string> notes;
};

Usable usable_rows(const CsvTable& t, const AnalyzeOptions& o) {
  Usable u;
  const bool has_status = t.has(o.status_column);
  const std::size_t sc = has_status ? t.column(o.status_column) : 0;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    if (has_status && t.cell(r, sc) != "ok") {
      u.notes.push_back(where(t.source(), t.line(r), "") + ": row " + std::to_string(r + 1) +
                        " skipped: status '" + t.cell(r, sc) + "' is not 'ok'");
      continue;
    }
    u.rows.push_back(r);
  }
  if (!has_status)
    u.notes.push_back("no '" + o.status_column + "' column: every row is used");
  return u;
}

/// The largest estimable start model: Eq. 14 (with quadratics if asked; an aliased quadratic is
/// dropped), else Eq. 14, else intercept + main effects (an aliased main effect is dropped).
/// Terms of a factor that is constant over the runs are dropped first. Each reduction is a note.
std::vector<Term> start_model(const Eigen::MatrixXd& z, const std::vector<std::string>& fnames,
                              bool quadratic, std::string& level,
                              std::vector<std::string>& notes) {
  const long n = static_cast<long>(z.rows());
  std::set<int> constant;
  for (Eigen::Index f = 0; f < z.cols(); ++f) {
    const double span = z.col(f).maxCoeff() - z.col(f).minCoeff();
    if (!(span > 1e-12 * std::max(1.0, z.col(f).cwiseAbs().maxCoeff()))) {
      constant.insert(static_cast<int>(f));
      notes.push_back("factor '" + fnames[static_cast<std::size_t>(f)] +
                      "' is constant over these runs: its terms are left out");
    }
  }
  struct Level {
    std::string name;
    bool interactions, quadratic;
  };
  std::vector<Level> levels;
  if (quadratic) levels.push_back({"eq14+quadratic", true, true});
  levels.push_back({"eq14", true, false});
  levels.push_back({"main-effects", false, false});
  std::string why;
  for (std::size_t li = 0; li < levels.size(); ++li) {
    const auto& L = levels[li];
    std::vector<Term> all = eq14_terms(fnames, true, L.interactions, L.quadratic);
    std::vector<Term> kept;
    std::vector<std::string> aliased;
    bool aliased_required = false;  // a term of this level's defining order is aliased
    Eigen::MatrixXd xk(z.rows(), 0);
    for (const auto& t : all) {
      bool uses_constant = false;
      for (int f : t.factors) uses_constant |= constant.count(f) > 0;
      if (uses_constant) continue;
      Eigen::MatrixXd trial(z.rows(), xk.cols() + 1);
      trial << xk, design_matrix(z, {t});
      if (numerical_rank(trial) == trial.cols()) {
        xk = trial;
        kept.push_back(t);
      } else {
        aliased.push_back(t.name);
        const bool is_quadratic = t.order() == 2 && t.factors[0] == t.factors[1];
        if (!(L.quadratic && is_quadratic) && L.name != "main-effects") aliased_required = true;
      }
    }
    const long p = static_cast<long>(kept.size());
    const bool last = li + 1 == levels.size();
    if (!aliased_required && n - p >= 1) {
      level = L.name;
      if (!why.empty()) notes.push_back(why + "; starting from " + L.name + " (" +
                                        std::to_string(p) + " terms)");
      if (!aliased.empty()) {
        std::string a;
        for (const auto& s : aliased) a += (a.empty() ? "" : ", ") + s;
        notes.push_back("aliased with earlier terms over these runs and left out: " + a);
      }
      return kept;
    }
    std::ostringstream w;
    const long rank = static_cast<long>(kept.size());
    const std::size_t p_all = all.size();
    w << "model " << L.name << " (" << p_all << " terms) is not estimable from " << n
      << " runs: rank " << rank << ", " << (n - rank) << " residual degrees of freedom";
    if (why.empty()) why = w.str();
    if (last) throw InputError(w.str() + "; need more runs than terms");
  }
  throw std::logic_error("unreachable");
}

}  // namespace

const ResponseAnalysis* DesignAnalysis::response(const std::string& n) const {
  for (const auto& r : responses)
    if (r.name == n) return &r;
  return nullptr;
}

const DesignAnalysis* AnalysisResults::design(const std::string& n) const {
  for (const auto& d : designs)
    if (d.name == n) return &d;
  return nullptr;
}

std::vector<Term> parse_terms(const std::vector<std::string>& names,
                              const std::vector<std::string>& fnames) {
  auto factor = [&](const std::string& n, const std::string& term) {
    for (std::size_t i = 0; i < fnames.size(); ++i)
      if (fnames[i] == n) return static_cast<int>(i);
    std::string list;
    for (const auto& f : fnames) list += (list.empty() ? "" : ", ") + f;
    throw InputError("term '" + term + "': '" + n + "' is not a factor (factors: " + list + ")");
  };
  std::vector<Term> out;
  for (const auto& n : names) {
    Term t{n, {}};
    if (n == "intercept") {
    } else if (const auto star = n.find('*'); star != std::string::npos) {
      t.factors = {factor(n.substr(0, star), n), factor(n.substr(star + 1), n)};
    } else if (n.size() > 2 && n.substr(n.size() - 2) == "^2") {
      const int f = factor(n.substr(0, n.size() - 2), n);
      t.factors = {f, f};
    } else {
      t.factors = {factor(n, n)};
    }
    for (const auto& o : out)
      if (o.name == n) throw InputError("term '" + n + "' is listed twice");
    out.push_back(t);
  }
  return out;
}

std::vector<std::string> design_names(const CsvTable& table, const AnalyzeOptions& o) {
  std::vector<std::string> names = {"full"};
  auto add = [&](const std::string& s) {
    if (std::find(names.begin(), names.end(), s) == names.end()) names.push_back(s);
  };
  if (table.has(o.design_column)) {
    const std::size_t dc = table.column(o.design_column);
    for (std::size_t r = 0; r < table.rows(); ++r)
      for (const auto& s : split(table.cell(r, dc), ';')) add(s);
  }
  for (const auto& [name, rows] : o.design_rows) add(name);
  return names;
}

AnalysisResults analyze(const CsvTable& table, const AnalyzeOptions& o) {
  AnalysisResults res;
  res.source = table.source();
  res.encoding = o.encoding;
  res.factors = o.factors;
  res.rule = o.rule;
  res.quadratic = o.quadratic;
  if (o.factors.empty()) throw InputError("analysis: no factors");
  if (o.responses.empty()) throw InputError("analysis: no responses");

  const Usable usable = usable_rows(table, o);
  res.notes = usable.notes;
  // Resolve columns first so that a missing one is reported before any number is read.
  std::vector<std::size_t> fcol;
  for (const auto& f : o.factors)
    fcol.push_back(table.column(f.column, "map it with --column " + f.name + "=NAME"));
  std::vector<std::size_t> rcol;
  std::vector<std::string> rcolumn;
  for (const auto& r : o.responses) {
    const auto it = o.response_columns.find(r);
    rcolumn.push_back(it == o.response_columns.end() ? r : it->second);
    rcol.push_back(table.column(rcolumn.back(), "map it with --column " + r + "=NAME"));
  }
  // Encoded factors for every usable row; coded ranges over all usable rows.
  const std::size_t nf = o.factors.size();
  std::vector<std::vector<double>> raw(table.rows(), std::vector<double>(nf, 0));
  for (std::size_t r : usable.rows)
    for (std::size_t f = 0; f < nf; ++f) {
      const double v = table.number(r, fcol[f]);
      if (o.factors[f].log10 && !(v > 0))
        throw InputError(where(table.source(), table.line(r), "column '" + o.factors[f].column +
                                                                  "'") +
                         ": " + std::to_string(v) + " must be > 0 for a log10 encoding");
      raw[r][f] = v;
    }
  for (std::size_t f = 0; f < nf; ++f) {
    auto& enc = res.factors[f];
    if (!enc.coded) continue;
    FactorEncoding plain = enc;
    plain.coded = false;
    enc.low = std::numeric_limits<double>::infinity();
    enc.high = -enc.low;
    for (std::size_t r : usable.rows) {
      enc.low = std::min(enc.low, plain.encode(raw[r][f]));
      enc.high = std::max(enc.high, plain.encode(raw[r][f]));
    }
  }
  std::vector<std::string> fnames;
  for (const auto& f : res.factors) fnames.push_back(f.name);

  const bool has_point = table.has(o.point_column);
  const std::size_t pc = has_point ? table.column(o.point_column) : 0;
  const bool has_dc = table.has(o.design_column);
  const std::size_t dc = has_dc ? table.column(o.design_column) : 0;

  for (const auto& dname : o.designs) {
    DesignAnalysis d;
    d.name = dname;
    std::vector<std::size_t> rows;
    const auto explicit_rows = o.design_rows.find(dname);
    if (explicit_rows != o.design_rows.end()) {
      for (long r1 : explicit_rows->second) {
        if (r1 < 1 || static_cast<std::size_t>(r1) > table.rows())
          throw InputError("design '" + dname + "': row " + std::to_string(r1) +
                           " is outside the table's 1.." + std::to_string(table.rows()));
        const auto r = static_cast<std::size_t>(r1 - 1);
        if (std::find(usable.rows.begin(), usable.rows.end(), r) == usable.rows.end())
          d.notes.push_back("row " + std::to_string(r1) + " is not usable (status) and was left out");
        else
          rows.push_back(r);
      }
    } else if (dname == "full") {
      rows = usable.rows;
    } else {
      if (!has_dc)
        throw InputError(table.source() + ": design '" + dname + "' needs a '" + o.design_column +
                         "' column naming each run's designs, or --rows " + dname + "=1,2,...");
      for (std::size_t r : usable.rows) {
        const auto names = split(table.cell(r, dc), ';');
        if (std::find(names.begin(), names.end(), dname) != names.end()) rows.push_back(r);
      }
      if (rows.empty())
        throw InputError(table.source() + ": no usable run lists design '" + dname + "' in column '" +
                         o.design_column + "'");
    }
    if (rows.empty())  // e.g. a table whose every run failed: nothing to fit (found by fuzz_csv)
      throw InputError(table.source() + ": design '" + dname + "' has no usable run (no data "
                       "row, or every row's " + o.status_column + " is not ok)");
    const Eigen::Index n = static_cast<Eigen::Index>(rows.size());
    Eigen::MatrixXd z(n, static_cast<Eigen::Index>(nf));
    for (Eigen::Index i = 0; i < n; ++i) {
      const std::size_t r = rows[static_cast<std::size_t>(i)];
      d.rows.push_back(static_cast<long>(r + 1));
      d.points.push_back(has_point ? table.cell(r, pc) : std::to_string(r + 1));
      for (std::size_t f = 0; f < nf; ++f)
        z(i, static_cast<Eigen::Index>(f)) = res.factors[f].encode(raw[r][f]);
    }
    for (std::size_t ri = 0; ri < o.responses.size(); ++ri) {
      ResponseAnalysis ra;
      ra.name = o.responses[ri];
      ra.column = rcolumn[ri];
      const auto u = o.response_units.find(ra.name);
      ra.unit = u == o.response_units.end() ? "" : u->second;
      Eigen::VectorXd y(n);
      for (Eigen::Index i = 0; i < n; ++i) {
        const std::size_t r = rows[static_cast<std::size_t>(i)];
        y(i) = table.number(r, rcol[ri]);
        // Beyond this the sums of squares of a fit overflow (found by fuzz_csv).
        constexpr double kLargest = 1e150;
        if (std::fabs(y(i)) > kLargest) {
          char v[32];
          std::snprintf(v, sizeof v, "%.3g", y(i));
          std::string m = table.source();  // appended: GCC 12's false -Wrestrict on a + chain
          m += ": data row ";
          m += std::to_string(r + 1);
          m += ", column '";
          m += ra.column;
          m += "': ";
          m += v;
          m += " is too large to analyse (|value| <= 1e150): check the column and its units";
          throw InputError(m);
        }
      }
      ra.observed.assign(y.data(), y.data() + n);
      std::vector<Term> terms;
      if (o.terms.empty()) {
        terms = start_model(z, fnames, o.quadratic, ra.start_level, ra.notes);
      } else {
        terms = parse_terms(o.terms, fnames);
        ra.start_level = "fixed";
      }
      std::vector<std::string> names;
      for (const auto& t : terms) names.push_back(t.name);
      if (o.terms.empty()) {
        ra.reduction = reduce(design_matrix(z, terms), y, names, o.rule);
      } else {
        ra.reduction.start_terms = names;
        ra.reduction.ranking = names;
        for (std::size_t c = 0; c < names.size(); ++c)
          ra.reduction.final_columns.push_back(static_cast<int>(c));
        ra.reduction.start_fit = OlsModel(y, design_matrix(z, terms), names).fit();
        ra.reduction.final_fit = ra.reduction.start_fit;
        ra.notes.push_back("fixed model given by the user: no reduction");
      }
      if (o.pca) {
        Eigen::MatrixXd data(n, static_cast<Eigen::Index>(nf) + 1);
        data << z, y;
        std::vector<std::string> vars = fnames;
        vars.push_back(ra.name);
        ra.pca = pca(data, vars);
        ra.has_pca = true;
      }
      d.responses.push_back(std::move(ra));
    }
    res.designs.push_back(std::move(d));
  }
  return res;
}

namespace {

nlohmann::ordered_json num(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}
nlohmann::ordered_json opt(const std::optional<double>& v) {
  return v ? num(*v) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json terms_json(const OlsResults& f) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const auto& t : f.terms)
    a.push_back({{"name", t.name},
                 {"estimate", num(t.estimate)},
                 {"std_error", num(t.std_error)},
                 {"ci95", num(t.ci95)},
                 {"t", num(t.t)},
                 {"p_value", num(t.p_value)},
                 {"norm", num(t.norm)},
                 {"norm_normalised", num(t.norm_normalised)}});
  return a;
}

}  // namespace

nlohmann::ordered_json to_json(const AnalysisResults& r) {
  nlohmann::ordered_json j;
  j["ft4dem_version"] = VERSION;
  j["schema_version"] = ANALYSIS_SCHEMA_VERSION;
  j["source"] = r.source;
  j["rule"] = r.rule.label();
  j["alpha"] = r.rule.alpha;
  j["quadratic"] = r.quadratic;
  j["encoding_name"] = r.encoding;
  j["notes"] = r.notes;
  nlohmann::ordered_json enc = nlohmann::ordered_json::object();
  for (const auto& f : r.factors) {
    nlohmann::ordered_json e = {{"column", f.column}, {"transform", f.transform_label()}, {"unit", f.unit}};
    if (f.coded) {
      e["low"] = f.low;
      e["high"] = f.high;
    }
    enc[f.name] = e;
  }
  j["encoding"] = enc;
  nlohmann::ordered_json designs = nlohmann::ordered_json::object();
  for (const auto& d : r.designs) {
    nlohmann::ordered_json dj;
    dj["rows"] = d.rows;
    dj["points"] = d.points;
    dj["notes"] = d.notes;
    nlohmann::ordered_json resp = nlohmann::ordered_json::object();
    for (const auto& ra : d.responses) {
      const auto& f = ra.final_fit();
      nlohmann::ordered_json rj;
      rj["column"] = ra.column;
      rj["unit"] = ra.unit;
      rj["n"] = f.n;
      rj["p"] = f.p;
      rj["df_resid"] = f.df_resid;
      rj["R2"] = num(f.r2);
      rj["R2_uncentred"] = num(f.r2_uncentred);
      rj["F"] = opt(f.f);
      rj["F_crit"] = opt(f.f_crit);
      rj["F_p_value"] = opt(f.f_p_value);
      rj["s"] = num(f.s);
      rj["sse"] = num(f.sse);
      rj["terms"] = terms_json(f);
      rj["start_level"] = ra.start_level;
      rj["start_terms"] = ra.reduction.start_terms;
      rj["start_fit"] = {{"R2", num(ra.reduction.start_fit.r2)},
                         {"df_resid", ra.reduction.start_fit.df_resid},
                         {"terms", terms_json(ra.reduction.start_fit)}};
      rj["ranking"] = ra.reduction.ranking;
      nlohmann::ordered_json el = nlohmann::ordered_json::array();
      for (const auto& s : ra.reduction.steps)
        el.push_back({{"step", s.step},
                      {"term", s.term},
                      {"norm", num(s.norm)},
                      {"p_before", s.p_before},
                      {"partial_F", num(s.partial_f)},
                      {"F_crit", num(s.f_crit)},
                      {"df1", s.df1},
                      {"df2", s.df2},
                      {"accepted", s.accepted}});
      rj["elimination"] = el;
      rj["observed"] = ra.observed;
      rj["fitted"] = f.fitted;
      rj["notes"] = ra.notes;
      if (ra.has_pca) {
        const auto& p = ra.pca;
        rj["pca"] = {{"variables", p.variables},
                     {"means", p.means},
                     {"std_devs", p.std_devs},
                     {"eigenvalues", p.eigenvalues},
                     {"explained_variance", p.explained_variance},
                     {"loadings", p.loadings},
                     {"scores", p.scores},
                     {"non_unique_components", p.non_unique_components},
                     {"notes", p.notes}};
      }
      resp[ra.name] = rj;
    }
    dj["responses"] = resp;
    designs[d.name] = dj;
  }
  j["designs"] = designs;
  return j;
}

}  // namespace ft4dem::analysis
