// The paper's Tables 4 and 5 (Wilkinson et al. 2017) reproduced from its Table 3
// (examples/wilkinson2017/table3.csv) with the default encoding and reduction rule.
// Tolerance for a printed cell: half a unit of its last printed digit (what rounding allows).
// Cells where the paper is inconsistent with its own Table 3 are listed in PAPER_ERRATA with the
// value the data give, checked to 1e-3 relative, and documented in docs/analysis.md.
#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "analysis/analyze.hpp"

using namespace ft4dem::analysis;

namespace {

const std::string TABLE3 = std::string(FT4DEM_EXAMPLES_DIR) + "/wilkinson2017/table3.csv";

AnalysisResults run_table3(AnalyzeOptions o = {}) {
  o.designs = {"full", "half", "quarter"};
  return analyze(CsvTable::read(TABLE3), o);
}

const AnalysisResults& table3() {
  static const AnalysisResults r = run_table3();
  return r;
}

std::set<std::string> final_terms(const AnalysisResults& r, const std::string& d,
                                  const std::string& resp) {
  std::set<std::string> s;
  for (const auto& t : r.design(d)->response(resp)->final_fit().terms) s.insert(t.name);
  return s;
}

/// A printed cell "estimate ± ci" with `unit` = one unit of its last printed digit.
struct Cell {
  const char* design;
  const char* response;
  const char* term;
  double estimate;
  double ci;
  double unit;
};

// Cells printed in Tables 4 and 5 that the data reproduce to rounding.
const Cell PAPER_CELLS[] = {
    // Table 4, BFE. (The full-design column is checked separately, on the paper's term set.)
    {"half", "BFE", "mu_s", 0.88, 0.35, 0.01},
    {"half", "BFE", "Y", 1.3e-2, 0.4e-2, 0.1e-2},
    {"half", "BFE", "mu_s*mu_r", 2.21, 0.36, 0.01},
    {"quarter", "BFE", "mu_s", 0.77, 0.23, 0.01},
    {"quarter", "BFE", "mu_r", 0.52, 0.26, 0.01},
    {"quarter", "BFE", "Y", 3.9e-2, 2.6e-2, 0.1e-2},
    // Table 5, SE.
    {"full", "SE", "intercept", 6.7e-2, 0.7e-2, 0.1e-2},
    {"full", "SE", "mu_s", 3.6e-2, 2.2e-2, 0.1e-2},
    {"full", "SE", "k", 8.6e-3, 4.7e-3, 0.1e-3},
    {"full", "SE", "mu_s*e_p", 4.8e-2, 2.4e-2, 0.1e-2},
    {"quarter", "SE", "mu_s", 0.15, 0.05, 0.01},
    {"quarter", "SE", "mu_r", 0.10, 0.06, 0.01},
    {"quarter", "SE", "Y", 5.3e-3, 2.4e-3, 0.1e-3},
};

/// A cell where the paper and its Table 3 disagree: what the paper prints and what the data give.
struct Erratum {
  const char* design;
  const char* response;
  const char* term;
  double paper_estimate, paper_ci;
  double data_estimate, data_ci;  ///< our values (4 significant digits)
};

const Erratum PAPER_ERRATA[] = {
    // Estimate or CI off by one in the last printed digit.
    {"half", "BFE", "mu_s*Y", -6.6e-2, 3.6e-2, -6.635e-2, 3.663e-2},
    {"quarter", "BFE", "intercept", -0.37, 0.26, -0.3646, 0.2597},
    {"full", "SE", "mu_s*mu_r", 0.35, 0.05, 0.3449, 0.04812},
    {"full", "SE", "Y*k", -7.0e-4, 5.0e-4, -7.047e-4, 4.742e-4},
    {"half", "SE", "intercept", 7.3e-2, 1.0e-2, 7.336e-2, 0.8898e-2},
    {"half", "SE", "mu_s*mu_r", 0.32, 0.09, 0.3244, 0.08111},
    // Larger: with R² and F matching the paper, these cells cannot come from this fit.
    {"half", "SE", "mu_s", 6.1e-2, 3.7e-2, 4.078e-2, 3.743e-2},
    {"half", "SE", "mu_s*e_p", 4.9e-2, 2.4e-2, 4.515e-2, 4.056e-2},
};

void expect_cell(const OlsResults& f, const Cell& c) {
  const auto* t = f.term(c.term);
  ASSERT_NE(t, nullptr) << c.design << " " << c.response << " " << c.term;
  EXPECT_NEAR(t->estimate, c.estimate, 0.5 * c.unit) << c.design << " " << c.response << " " << c.term;
  EXPECT_NEAR(t->ci95, c.ci, 0.5 * c.unit) << c.design << " " << c.response << " " << c.term << " CI";
}

}  // namespace

TEST(AnalysisTable3, FinalTermSetsReproduceThePaperForBfeHalfQuarterAndSeAllDesigns) {
  const auto& r = table3();
  using S = std::set<std::string>;
  EXPECT_EQ(final_terms(r, "half", "BFE"), (S{"mu_s", "Y", "mu_s*mu_r", "mu_s*Y"}));
  EXPECT_EQ(final_terms(r, "quarter", "BFE"), (S{"intercept", "mu_s", "mu_r", "Y"}));
  EXPECT_EQ(final_terms(r, "full", "SE"), (S{"intercept", "mu_s", "k", "mu_s*mu_r", "mu_s*e_p", "Y*k"}));
  EXPECT_EQ(final_terms(r, "half", "SE"), (S{"intercept", "mu_s", "mu_s*mu_r", "mu_s*e_p"}));
  EXPECT_EQ(final_terms(r, "quarter", "SE"), (S{"mu_s", "mu_r", "Y"}));
}

TEST(AnalysisTable3, PrintedEstimatesAndConfidenceIntervalsMatchToRounding) {
  const auto& r = table3();
  for (const auto& c : PAPER_CELLS) expect_cell(r.design(c.design)->response(c.response)->final_fit(), c);
}

// Tolerance: R² printed with 2 decimals (±0.005), F as an integer (±0.5).
TEST(AnalysisTable3, PrintedR2AndOverallFMatchToRounding) {
  struct M {
    const char *d, *resp;
    double r2, f;
  };
  const M models[] = {{"half", "BFE", 0.97, 144}, {"quarter", "BFE", 0.95, 35},
                      {"full", "SE", 0.96, 124},  {"half", "SE", 0.94, 74},
                      {"quarter", "SE", 0.89, 30}};
  for (const auto& m : models) {
    const auto& f = table3().design(m.d)->response(m.resp)->final_fit();
    EXPECT_NEAR(f.r2, m.r2, 0.005) << m.d << " " << m.resp;
    ASSERT_TRUE(f.f.has_value());
    EXPECT_NEAR(*f.f, m.f, 0.5) << m.d << " " << m.resp;
  }
}

// The paper's inconsistent cells: our value is what the data give (checked to 1e-3 relative), and
// the paper's printed value is outside rounding of it, so the erratum is real.
TEST(AnalysisTable3, PaperErrataAreWhatTheDataGiveAndDifferFromThePrintedCells) {
  for (const auto& e : PAPER_ERRATA) {
    const auto* t = table3().design(e.design)->response(e.response)->final_fit().term(e.term);
    ASSERT_NE(t, nullptr) << e.term;
    EXPECT_NEAR(t->estimate, e.data_estimate, 1e-3 * std::fabs(e.data_estimate)) << e.design << " " << e.term;
    EXPECT_NEAR(t->ci95, e.data_ci, 1e-3 * e.data_ci) << e.design << " " << e.term;
    // Unit of the paper's last digit: the CI is printed to the same decimals as the estimate.
    const double unit = std::pow(10.0, std::floor(std::log10(std::fabs(e.paper_estimate))) - 1);
    const bool est_off = std::fabs(t->estimate - e.paper_estimate) > 0.5 * unit;
    const bool ci_off = std::fabs(t->ci95 - e.paper_ci) > 0.5 * unit;
    EXPECT_TRUE(est_off || ci_off) << e.design << " " << e.term << " is not an erratum";
  }
}

// Full-design BFE: the paper's five-term model (no intercept) fitted to Table 3 gives its column
// of Table 4, except Y*k printed x10^-2 for x10^-3 and Y 9.3 for 9.24 (both in PAPER_ERRATA-like
// checks here).
TEST(AnalysisTable3, FullDesignBfeWithThePapersTermsGivesTable4ExceptTheYkExponent) {
  AnalyzeOptions o;
  o.responses = {"BFE"};
  o.terms = {"mu_s", "Y", "k", "mu_s*mu_r", "Y*k"};
  o.pca = false;
  const auto r = run_table3(o);
  const auto& f = r.design("full")->response("BFE")->final_fit();
  expect_cell(f, {"full", "BFE", "mu_s", 0.25, 0.13, 0.01});
  expect_cell(f, {"full", "BFE", "k", 7.4e-2, 3.2e-2, 0.1e-2});
  expect_cell(f, {"full", "BFE", "mu_s*mu_r", 2.32, 0.33, 0.01});
  // Paper: "-6.8 ± 3.5 (10^-2)"; the data: -6.8 ± 3.5 x 10^-3.
  expect_cell(f, {"full", "BFE", "Y*k", -6.8e-3, 3.5e-3, 0.1e-3});
  // Paper: "9.3 ± 5.3 (10^-3)"; the data: 9.24 ± 5.27 x 10^-3 (last digit).
  EXPECT_NEAR(f.term("Y")->estimate, 9.240e-3, 1e-6);
  EXPECT_NEAR(f.term("Y")->ci95, 5.3e-3, 0.05e-3);
  EXPECT_NEAR(f.r2, 0.94, 0.005);
  EXPECT_NEAR(*f.f, 120, 0.5);
}

// The default rule cannot reach the paper's full-BFE set: mu_s*e_p is tried and kept at every
// pass (partial F > F_crit), ending with the paper's five terms plus mu_s*e_p.
TEST(AnalysisTable3, FullDesignBfeStrictRuleKeepsMuSEpWithPartialFAboveCritical) {
  const auto* ra = table3().design("full")->response("BFE");
  using S = std::set<std::string>;
  EXPECT_EQ(final_terms(table3(), "full", "BFE"), (S{"mu_s", "Y", "k", "mu_s*mu_r", "mu_s*e_p", "Y*k"}));
  int tries = 0;
  for (const auto& s : ra->reduction.steps)
    if (s.term == "mu_s*e_p") {
      ++tries;
      EXPECT_FALSE(s.accepted);
      EXPECT_GT(s.partial_f, s.f_crit);
    }
  EXPECT_EQ(tries, 4);
  // Last pass, 6-term model: removing mu_s*e_p gives F = 6.84 against F(0.95; 1, 29) = 4.18.
  const auto& last = ra->reduction.steps.back();
  EXPECT_EQ(ra->reduction.steps.size(), 19u);
  EXPECT_EQ(last.p_before, 6);
  const auto it = std::find_if(ra->reduction.steps.rbegin(), ra->reduction.steps.rend(),
                               [](const EliminationStep& s) { return s.term == "mu_s*e_p"; });
  EXPECT_NEAR(it->partial_f, 6.835, 0.01);
  EXPECT_NEAR(it->f_crit, 4.183, 0.001);
}

// The quarter design (10 runs) cannot estimate Eq. 14: the start is intercept + main effects.
TEST(AnalysisTable3, QuarterDesignStartsFromInterceptAndMainEffectsWithANote) {
  const auto* ra = table3().design("quarter")->response("BFE");
  EXPECT_EQ(ra->start_level, "main-effects");
  EXPECT_EQ(ra->reduction.start_terms.size(), 6u);
  ASSERT_FALSE(ra->notes.empty());
  EXPECT_NE(ra->notes.front().find("not estimable"), std::string::npos) << ra->notes.front();
  EXPECT_EQ(table3().design("half")->response("BFE")->start_level, "eq14");
  EXPECT_EQ(table3().design("half")->response("BFE")->reduction.start_terms.size(), 16u);
}

TEST(AnalysisTable3, DesignsSelectThePapersRows) {
  const std::vector<long> half = {2, 3, 5, 8, 9, 12, 14, 15, 17, 20, 22, 23, 26, 27, 29, 32, 33, 34};
  const std::vector<long> quarter = {2, 7, 12, 13, 19, 22, 25, 32, 33, 34};
  EXPECT_EQ(table3().design("half")->rows, half);
  EXPECT_EQ(table3().design("quarter")->rows, quarter);
  EXPECT_EQ(table3().design("full")->rows.size(), 35u);
}

// Issue 5: PC1 carries the response with mu_s and mu_r (about 0.71, 0.58, 0.38) and explains
// 31-32% of the variance. Tolerance: ±0.015 on those rounded loadings; 31-32% inclusive.
TEST(AnalysisTable3, PcaFirstComponentCarriesBfeWithMuSAndMuR) {
  const auto& p = table3().design("full")->response("BFE")->pca;
  ASSERT_EQ(p.variables, (std::vector<std::string>{"mu_s", "mu_r", "e_p", "Y", "k", "BFE"}));
  EXPECT_NEAR(p.loadings[0][5], 0.71, 0.015);
  EXPECT_NEAR(p.loadings[0][0], 0.58, 0.015);
  EXPECT_NEAR(p.loadings[0][1], 0.38, 0.015);
  EXPECT_GE(p.explained_variance[0], 0.31);
  EXPECT_LE(p.explained_variance[0], 0.32);
  // The factors of a full factorial are orthogonal: PC2-PC5 share eigenvalue 1 and are not unique.
  EXPECT_EQ(p.non_unique_components, (std::vector<int>{2, 3, 4, 5}));
  EXPECT_NEAR(p.eigenvalues[1], 1.0, 1e-9);
}

// Analytic check: with orthogonal factors the correlation matrix is [[I, r], [r^t, 1]], whose
// extreme eigenvalues are 1 ± |r| with PC1 = (r/|r|, 1)/sqrt(2). Tolerance 1e-10.
TEST(AnalysisTable3, PcaOfOrthogonalDesignMatchesTheAnalyticEigenvalues) {
  const auto table = CsvTable::read(TABLE3);
  const auto enc = paper_factors("paper");
  const std::vector<std::string> cols = {"mu_s", "mu_r", "e_p", "Y", "k"};
  for (const char* resp : {"BFE", "SE"}) {
    // Correlation of each encoded factor with the response, straight from the CSV.
    const std::size_t n = table.rows();
    std::vector<std::vector<double>> v(6, std::vector<double>(n));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t f = 0; f < 5; ++f) v[f][i] = enc[f].encode(table.number(i, table.column(cols[f])));
      v[5][i] = table.number(i, table.column(resp));
    }
    auto mean = [&](const std::vector<double>& x) { double s = 0; for (double e : x) s += e; return s / n; };
    auto corr = [&](const std::vector<double>& a, const std::vector<double>& b) {
      const double ma = mean(a), mb = mean(b);
      double sab = 0, saa = 0, sbb = 0;
      for (std::size_t i = 0; i < n; ++i) {
        sab += (a[i] - ma) * (b[i] - mb);
        saa += (a[i] - ma) * (a[i] - ma);
        sbb += (b[i] - mb) * (b[i] - mb);
      }
      return sab / std::sqrt(saa * sbb);
    };
    double r2 = 0;
    std::vector<double> r(5);
    for (std::size_t f = 0; f < 5; ++f) {
      r[f] = corr(v[f], v[5]);
      r2 += r[f] * r[f];
      for (std::size_t g2 = 0; g2 < f; ++g2) ASSERT_NEAR(corr(v[f], v[g2]), 0.0, 1e-12);
    }
    const auto& p = table3().design("full")->response(resp)->pca;
    EXPECT_NEAR(p.eigenvalues.front(), 1.0 + std::sqrt(r2), 1e-10) << resp;
    EXPECT_NEAR(p.eigenvalues.back(), 1.0 - std::sqrt(r2), 1e-10) << resp;
    EXPECT_NEAR(p.loadings[0][5], std::sqrt(0.5), 1e-10) << resp;
    for (std::size_t f = 0; f < 5; ++f)
      EXPECT_NEAR(p.loadings[0][f], r[f] / std::sqrt(r2) * std::sqrt(0.5), 1e-10) << resp << " " << f;
  }
}

// Scores are the autoscaled data times the loadings, and loadings are orthonormal (also inside the
// tied subspace). Tolerance 1e-10.
TEST(AnalysisTable3, PcaLoadingsAreOrthonormalAndSignConventionHolds) {
  const auto& p = table3().design("full")->response("SE")->pca;
  const std::size_t m = p.variables.size();
  for (std::size_t a = 0; a < m; ++a) {
    double big = 0;
    for (std::size_t v = 0; v < m; ++v)
      if (std::fabs(p.loadings[a][v]) > std::fabs(big) + 1e-12) big = p.loadings[a][v];
    EXPECT_GT(big, 0) << "component " << a + 1 << ": largest |loading| must be positive";
    for (std::size_t b = 0; b < m; ++b) {
      double dot = 0;
      for (std::size_t v = 0; v < m; ++v) dot += p.loadings[a][v] * p.loadings[b][v];
      EXPECT_NEAR(dot, a == b ? 1.0 : 0.0, 1e-10);
    }
  }
}

// Encoding: coded (-1..+1) changes the estimates of a no-intercept model but the full Eq. 14 start
// spans the same space, so its R² is the same (tolerance 1e-10).
TEST(AnalysisTable3, CodedEncodingSpansTheSameStartModel) {
  AnalyzeOptions o;
  o.encoding = "coded";
  o.factors = paper_factors("coded");
  o.pca = false;
  const auto coded = run_table3(o);
  const double r2_paper = table3().design("full")->response("BFE")->reduction.start_fit.r2;
  const double r2_coded = coded.design("full")->response("BFE")->reduction.start_fit.r2;
  EXPECT_NEAR(r2_paper, r2_coded, 1e-10);
  EXPECT_DOUBLE_EQ(coded.factors[3].low, std::log10(2e7));
  EXPECT_DOUBLE_EQ(coded.factors[3].high, std::log10(2e11));
}

TEST(AnalysisTable3, JsonHasTheDocumentedSchema) {
  const auto j = to_json(table3());
  for (const char* k : {"ft4dem_version", "schema_version", "source", "encoding", "designs"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["encoding"]["Y"]["transform"], "log10(x/Pa)");
  const auto& r = j["designs"]["half"]["responses"]["SE"];
  for (const char* k : {"unit", "n", "p", "df_resid", "R2", "R2_uncentred", "F", "F_crit", "s",
                        "terms", "start_terms", "elimination", "observed", "fitted", "notes", "pca"})
    EXPECT_TRUE(r.contains(k)) << k;
  for (const char* k : {"name", "estimate", "std_error", "ci95", "t", "p_value", "norm", "norm_normalised"})
    EXPECT_TRUE(r["terms"][0].contains(k)) << k;
  for (const char* k : {"step", "term", "partial_F", "F_crit", "accepted"})
    EXPECT_TRUE(r["elimination"][0].contains(k)) << k;
  for (const char* k : {"variables", "eigenvalues", "explained_variance", "loadings", "scores",
                        "non_unique_components", "notes"})
    EXPECT_TRUE(r["pca"].contains(k)) << k;
  EXPECT_EQ(r["n"], 18);
  EXPECT_EQ(r["p"], 4);
}
