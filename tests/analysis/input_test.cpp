// Bad input gets a clear error naming file, line and column, or a stated automatic reduction;
// never a silent wrong number. And the elimination rule on data with a known answer.
#include <fstream>

#include <gtest/gtest.h>

#include "analysis/analyze.hpp"
#include "analysis/summary.hpp"
#include "core/error.hpp"
#include "../common/tmp_dir.hpp"

using namespace ft4dem::analysis;

namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ft4dem::InputError& e) {
    return e.what();
  }
  return "";
}

/// A 2^3 factorial in x1, x2, x3 with 2 centre points; y = 1 + 2 x1 + 3 x1 x2 + e, where the
/// "noise" e = 0.01 x1 x2 x3 on the corners and ±0.01 at the centre is orthogonal to every term
/// of the model, so the true terms are estimated exactly and every other estimate is zero.
std::string factorial_csv(const std::string& extra_row = "") {
  std::string s = "# synthetic\npoint,x1,x2,x3,y,status\n";
  int id = 0;
  for (int c = 0; c < 8; ++c) {
    const double x1 = (c & 1) ? 1 : -1, x2 = (c & 2) ? 1 : -1, x3 = (c & 4) ? 1 : -1;
    const double y = 1 + 2 * x1 + 3 * x1 * x2 + 0.01 * x1 * x2 * x3;
    ++id;
    // Appended piece by piece: GCC 12 gives a false -Wrestrict on the + chain once inlined.
    for (const std::string& cell : {std::to_string(id), std::to_string(x1), std::to_string(x2),
                                    std::to_string(x3), std::to_string(y)}) {
      s += cell;
      s += ',';
    }
    s += "ok\n";
  }
  for (int c = 0; c < 2; ++c) {
    ++id;
    s += std::to_string(id) + ",0,0,0," + std::to_string(c ? 1.01 : 0.99) + ",ok\n";
  }
  return s + extra_row;
}

AnalyzeOptions xyz_options() {
  AnalyzeOptions o;
  o.factors = {{"x1", "x1", "1", false, false, 0, 0},
               {"x2", "x2", "1", false, false, 0, 0},
               {"x3", "x3", "1", false, false, 0, 0}};
  o.responses = {"y"};
  o.response_units = {{"y", "1"}};
  return o;
}

}  // namespace

TEST(AnalysisInput, CsvReaderSkipsCommentsAndReadsQuotedFields) {
  const auto t = CsvTable::parse("# c\n\na,b\n1,\"x, y\"\n# mid\n2,z\n", "t.csv");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.cell(0, 1), "x, y");
  EXPECT_EQ(t.line(1), 6);
  EXPECT_DOUBLE_EQ(t.number(1, 0), 2.0);
}

TEST(AnalysisInput, NonNumericMissingAndNanCellsNameFileLineAndColumn) {
  const auto t = CsvTable::parse("a,b,c\n1,2,3\n4,abc,\n7,nan,inf\n", "r.csv");
  auto msg = error_of([&] { t.number(1, 1); });
  EXPECT_NE(msg.find("r.csv:3: column 'b'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not a number"), std::string::npos) << msg;
  msg = error_of([&] { t.number(1, 2); });
  EXPECT_NE(msg.find("r.csv:3: column 'c': missing value"), std::string::npos) << msg;
  msg = error_of([&] { t.number(2, 1); });
  EXPECT_NE(msg.find("r.csv:4: column 'b'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not a finite number"), std::string::npos) << msg;
  msg = error_of([&] { t.number(2, 2); });
  EXPECT_NE(msg.find("not a finite number"), std::string::npos) << msg;
}

TEST(AnalysisInput, RaggedRowAndDuplicateHeaderAreErrors) {
  auto msg = error_of([] { CsvTable::parse("a,b\n1,2,3\n", "x.csv"); });
  EXPECT_NE(msg.find("x.csv:2"), std::string::npos) << msg;
  msg = error_of([] { CsvTable::parse("a,a\n1,2\n", "x.csv"); });
  EXPECT_NE(msg.find("twice"), std::string::npos) << msg;
}

TEST(AnalysisInput, MissingColumnListsTheColumnsAndTheMappingOption) {
  const auto t = CsvTable::parse("point,mu_s,BFE\n1,0.1,0.2\n", "s.csv");
  const auto msg = error_of([&] { analyze(t, AnalyzeOptions{}); });
  EXPECT_NE(msg.find("no column 'mu_r'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--column mu_r=NAME"), std::string::npos) << msg;
}

TEST(AnalysisInput, BadCellInAUsedRowIsAnErrorButAFailedRowIsSkippedWithANote) {
  auto o = xyz_options();
  const auto bad = CsvTable::parse(factorial_csv("11,1,1,oops,5,ok\n"), "f.csv");
  const auto msg = error_of([&] { analyze(bad, o); });
  EXPECT_NE(msg.find("f.csv:13: column 'x3'"), std::string::npos) << msg;
  const auto failed = CsvTable::parse(factorial_csv("11,1,1,oops,nan,failed\n"), "f.csv");
  const auto r = analyze(failed, o);
  EXPECT_EQ(r.designs[0].rows.size(), 10u);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("row 11 skipped: status 'failed'"), std::string::npos) << r.notes[0];
}

// y = 1 + 2 x1 + 3 x1 x2 + noise of ~0.01: the default and rerank rules end with exactly those.
TEST(AnalysisInput, EliminationRecoversAKnownModel) {
  const auto t = CsvTable::parse(factorial_csv(), "f.csv");
  for (const char* rule : {"default", "rerank"}) {
    auto o = xyz_options();
    o.rule = ReductionRule::parse(rule);
    const auto r = analyze(t, o);
    const auto& f = r.designs[0].responses[0].final_fit();
    std::vector<std::string> names;
    for (const auto& te : f.terms) names.push_back(te.name);
    EXPECT_EQ(names, (std::vector<std::string>{"intercept", "x1", "x1*x2"})) << rule;
    EXPECT_NEAR(f.term("x1")->estimate, 2.0, 1e-12) << rule;
    EXPECT_NEAR(f.term("x1*x2")->estimate, 3.0, 1e-12) << rule;
  }
}

// Stop-at-first-rejection ends at its first rejected try, so it keeps a superset here.
TEST(AnalysisInput, FirstRejectionRuleStopsAtTheFirstRejectedTry) {
  const auto t = CsvTable::parse(factorial_csv(), "f.csv");
  auto o = xyz_options();
  o.rule = ReductionRule::parse("first-rejection");
  const auto r = analyze(t, o);
  const auto& ra = r.designs[0].responses[0];
  ASSERT_FALSE(ra.reduction.steps.empty());
  for (std::size_t i = 0; i + 1 < ra.reduction.steps.size(); ++i)
    EXPECT_TRUE(ra.reduction.steps[i].accepted);
  EXPECT_FALSE(ra.reduction.steps.back().accepted);
  for (const char* n : {"intercept", "x1", "x1*x2"}) EXPECT_NE(ra.final_fit().term(n), nullptr) << n;
  EXPECT_GE(ra.final_fit().p, 3);
}

// Eq. 8 norm: |beta| * ||X_p||; Eq. 9 partial F from the SSEs, checked by hand (1e-12).
TEST(AnalysisInput, NormAndPartialFFollowEquations8And9) {
  const auto t = CsvTable::parse(factorial_csv(), "f.csv");
  const auto r = analyze(t, xyz_options());
  const auto& ra = r.designs[0].responses[0];
  const auto& f = ra.final_fit();
  EXPECT_NEAR(f.term("x1")->norm, std::fabs(f.term("x1")->estimate) * std::sqrt(8.0), 1e-12);
  EXPECT_NEAR(f.term("intercept")->norm, std::fabs(f.term("intercept")->estimate) * std::sqrt(10.0), 1e-12);
  const auto& s0 = ra.reduction.steps.front();
  const auto& sf = ra.reduction.start_fit;
  // Recompute the first try by hand: drop s0.term from the start model.
  std::vector<std::string> names;
  for (const auto& n : sf.terms)
    if (n.name != s0.term) names.push_back(n.name);
  auto o = xyz_options();
  o.terms = names;
  const auto red = analyze(t, o).designs[0].responses[0].final_fit();
  const double expected = (red.sse - sf.sse) / (sf.sse / static_cast<double>(sf.df_resid));
  EXPECT_NEAR(s0.partial_f, expected, 1e-9 * std::max(1.0, expected));
  EXPECT_NEAR(s0.f_crit, f_quantile_upper(0.05, 1, static_cast<double>(sf.df_resid)), 1e-12);
}

TEST(AnalysisInput, ConstantFactorIsLeftOutWithANote) {
  std::string csv = "x1,x2,x3,y\n";
  for (int c = 0; c < 8; ++c)
    csv += std::to_string((c & 1) ? 1 : -1) + "," + std::to_string((c & 2) ? 1 : -1) + ",5," +
           std::to_string(1 + ((c & 1) ? 2 : -2) + 0.01 * c) + "\n";
  const auto r = analyze(CsvTable::parse(csv, "c.csv"), xyz_options());
  const auto& ra = r.designs[0].responses[0];
  for (const auto& n : ra.reduction.start_terms) EXPECT_EQ(n.find("x3"), std::string::npos) << n;
  ASSERT_FALSE(ra.notes.empty());
  EXPECT_NE(ra.notes[0].find("'x3' is constant"), std::string::npos) << ra.notes[0];
  EXPECT_NE(ra.pca.notes.at(0).find("'x3' is constant"), std::string::npos);
}

TEST(AnalysisInput, TooFewRunsForAnyModelIsAnError) {
  const auto t = CsvTable::parse("x1,x2,x3,y\n1,2,3,4\n2,1,3,5\n3,3,1,6\n", "few.csv");
  const auto msg = error_of([&] { analyze(t, xyz_options()); });
  EXPECT_NE(msg.find("not estimable from 3 runs"), std::string::npos) << msg;
}

// A response so large that its sums of squares would overflow (found by fuzz_csv) is an input
// error naming the row and column, not a NaN F statistic that Boost's F distribution refuses.
TEST(AnalysisInput, ResponseTooLargeToFitIsAnError) {
  const auto t = CsvTable::parse(factorial_csv("11,1,-1,1,1e233,ok\n"), "big.csv");
  const auto msg = error_of([&] { analyze(t, xyz_options()); });
  EXPECT_NE(msg.find("big.csv: data row 11, column 'y': 1e+233 is too large to analyse"),
            std::string::npos) << msg;
}

TEST(AnalysisInput, DesignWithoutMembershipColumnNeedsRows) {
  const auto t = CsvTable::parse(factorial_csv(), "f.csv");
  auto o = xyz_options();
  o.designs = {"half"};
  auto msg = error_of([&] { analyze(t, o); });
  EXPECT_NE(msg.find("--rows half="), std::string::npos) << msg;
  o.design_rows["half"] = {1, 4, 6, 7, 9, 10};
  o.pca = false;
  const auto r = analyze(t, o);
  EXPECT_EQ(r.designs[0].rows, (std::vector<long>{1, 4, 6, 7, 9, 10}));
  o.design_rows["half"] = {0};
  msg = error_of([&] { analyze(t, o); });
  EXPECT_NE(msg.find("outside the table"), std::string::npos) << msg;
}

TEST(AnalysisInput, UnknownEncodingRuleAndTermAreErrors) {
  EXPECT_NE(error_of([] { paper_factors("log"); }).find("allowed are paper, coded, natural"),
            std::string::npos);
  EXPECT_NE(error_of([] { ReductionRule::parse("fast"); }).find("allowed are"), std::string::npos);
  EXPECT_NE(error_of([] { parse_terms({"mu_s*z"}, {"mu_s"}); }).find("'z' is not a factor"),
            std::string::npos);
}

TEST(AnalysisInput, PaperStyleFormatsLikeTables4And5) {
  EXPECT_EQ(paper_style(0.2475, 0.1321), "0.25 ± 0.13");
  EXPECT_EQ(paper_style(2.317, 0.330), "2.32 ± 0.33");
  EXPECT_EQ(paper_style(-0.3646, 0.2597), "-0.36 ± 0.26");
  EXPECT_EQ(paper_style(9.24e-3, 5.27e-3), "9.2 ± 5.3 ×10^-3");
  EXPECT_EQ(paper_style(-7.05e-4, 4.74e-4), "-7.0 ± 4.7 ×10^-4");
  EXPECT_EQ(paper_style(0.0999, 0.01), "1.0 ± 0.1 ×10^-1");
  EXPECT_EQ(paper_style(12.3, 1.0), "1.2 ± 0.1 ×10^1");
}

TEST(AnalysisInput, WriteOutputsWritesJsonAndCsvTables) {
  const auto t = CsvTable::parse(factorial_csv(), "f.csv");
  const std::string dir = ft4test::tmp_dir() + "/out_synthetic";
  write_outputs(analyze(t, xyz_options()), dir);
  for (const char* f : {"analysis.json", "tables.txt", "models.csv", "terms.csv", "elimination.csv",
                        "fits.csv", "pca_loadings.csv", "pca_scores.csv"}) {
    std::ifstream in(dir + "/" + f);
    EXPECT_TRUE(in.good()) << f;
  }
  std::ifstream in(dir + "/analysis.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["designs"]["full"]["responses"]["y"]["n"], 10);
}
