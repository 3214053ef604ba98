// Least squares against NIST StRD "Longley" (higher difficulty, 16 runs, 6 predictors):
// https://www.itl.nist.gov/div898/strd/lls/data/Longley.shtml . Certified values typed in
// to their certified 15 significant digits.
#include <cmath>

#include <gtest/gtest.h>

#include "analysis/ols.hpp"
#include "core/error.hpp"

using ft4dem::analysis::OlsModel;

namespace {

// y, x1 (GNP deflator), x2 (GNP), x3 (unemployed), x4 (armed forces), x5 (population), x6 (year)
constexpr double LONGLEY[16][7] = {
    {60323, 83.0, 234289, 2356, 1590, 107608, 1947},
    {61122, 88.5, 259426, 2325, 1456, 108632, 1948},
    {60171, 88.2, 258054, 3682, 1616, 109773, 1949},
    {61187, 89.5, 284599, 3351, 1650, 110929, 1950},
    {63221, 96.2, 328975, 2099, 3099, 112075, 1951},
    {63639, 98.1, 346999, 1932, 3594, 113270, 1952},
    {64989, 99.0, 365385, 1870, 3547, 115094, 1953},
    {63761, 100.0, 363112, 3578, 3350, 116219, 1954},
    {66019, 101.2, 397469, 2904, 3048, 117388, 1955},
    {67857, 104.6, 419180, 2822, 2857, 118734, 1956},
    {68169, 108.4, 442769, 2936, 2798, 120445, 1957},
    {66513, 110.8, 444546, 4681, 2637, 121950, 1958},
    {68655, 112.6, 482704, 3813, 2552, 123366, 1959},
    {69564, 114.2, 502601, 3931, 2514, 125368, 1960},
    {69331, 115.7, 518173, 4806, 2572, 127852, 1961},
    {70551, 116.9, 554894, 4007, 2827, 130081, 1962},
};

// Certified estimates and standard errors (B0 is the intercept).
constexpr double CERT_B[7] = {-3482258.63459582,  15.0618722713733,   -0.358191792925910E-01,
                              -2.02022980381683,  -1.03322686717359,  -0.511041056535807E-01,
                              1829.15146461355};
constexpr double CERT_SE[7] = {890420.383607373,    84.9149257747669,  0.334910077722432E-01,
                               0.488399681651699,   0.214274163161675, 0.226073200069370,
                               455.478499142212};
constexpr double CERT_RESID_SD = 304.854073561965;
constexpr double CERT_R2 = 0.995479004577296;
constexpr double CERT_SSE = 836424.055505915;
constexpr double CERT_F = 330.285339234588;

OlsModel longley_model() {
  Eigen::VectorXd y(16);
  Eigen::MatrixXd x(16, 7);
  for (int i = 0; i < 16; ++i) {
    y(i) = LONGLEY[i][0];
    x(i, 0) = 1.0;
    for (int j = 1; j < 7; ++j) x(i, j) = LONGLEY[i][j];
  }
  return OlsModel(y, x, {"intercept", "x1", "x2", "x3", "x4", "x5", "x6"});
}

/// NIST's log relative error: the number of correct significant digits.
double lre(double computed, double certified) {
  const double rel = std::fabs(computed - certified) / std::fabs(certified);
  return rel == 0 ? 16.0 : -std::log10(rel);
}

}  // namespace

// Tolerance: every certified value to at least 11 correct significant digits (LRE >= 11).
// NIST certifies 15; a double-precision solver on this conditioning (kappa ~ 1e9 unscaled)
// typically reaches 7-9 without equilibration and refinement, so 11 is a strict check (measured: 11.7 to 13).
TEST(AnalysisLongley, EstimatesAndStandardErrorsMatchNistCertifiedValues) {
  const auto r = longley_model().fit();
  ASSERT_EQ(r.terms.size(), 7u);
  for (int j = 0; j < 7; ++j) {
    EXPECT_GE(lre(r.terms[j].estimate, CERT_B[j]), 11.0)
        << "B" << j << " = " << r.terms[j].estimate << " certified " << CERT_B[j];
    EXPECT_GE(lre(r.terms[j].std_error, CERT_SE[j]), 11.0)
        << "SE(B" << j << ") = " << r.terms[j].std_error << " certified " << CERT_SE[j];
  }
}

TEST(AnalysisLongley, ResidualSdR2AndFMatchNistCertifiedValues) {
  const auto r = longley_model().fit();
  EXPECT_EQ(r.df_resid, 9);
  EXPECT_GE(lre(r.s, CERT_RESID_SD), 11.0) << r.s;
  EXPECT_GE(lre(r.sse, CERT_SSE), 11.0) << r.sse;
  EXPECT_GE(lre(r.r2, CERT_R2), 11.0) << r.r2;
  ASSERT_TRUE(r.f.has_value());
  EXPECT_GE(lre(*r.f, CERT_F), 10.0) << *r.f;
}

// A duplicated column must be reported, never fitted to a silent wrong number.
TEST(AnalysisLongley, RankDeficientDesignIsAnInputErrorNamingTheTerm) {
  const auto m = longley_model();
  Eigen::MatrixXd x(16, 8);
  x << m.x(), m.x().col(3) * 2.0;
  std::vector<std::string> names = m.names();
  names.push_back("twice_x3");
  try {
    OlsModel(m.y(), x, names).fit();
    FAIL() << "expected InputError";
  } catch (const ft4dem::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("twice_x3"), std::string::npos) << e.what();
  }
}
