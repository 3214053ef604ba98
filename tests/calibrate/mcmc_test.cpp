// MCMC and its diagnostics: R-hat near 1 for chains of one distribution and well above for
// chains of different ones; bulk ESS of an AR(1) chain against its known value; the sampler
// recovers a correlated Gaussian's means, sds, correlation and 95% region; the posterior's
// likelihood variance adds its parts; the batch rule picks distinct points where the
// surrogate's uncertainty matters to the posterior.
#include <cmath>

#include <gtest/gtest.h>

#include "calibrate/acquisition.hpp"
#include "calibrate/estimates.hpp"
#include "calibrate/mcmc.hpp"
#include "calibrate/sampling.hpp"
#include "core/rng.hpp"

using namespace ft4dem::calibrate;

namespace {

std::vector<std::vector<double>> ar1_chains(int m, int n, double phi, const std::vector<double>& means,
                                            std::uint64_t seed) {
  ft4dem::Rng rng(seed);
  std::vector<std::vector<double>> out;
  for (int c = 0; c < m; ++c) {
    std::vector<double> ch;
    double x = rng.normal() / std::sqrt(1 - phi * phi);
    for (int i = 0; i < n; ++i) {
      x = phi * x + rng.normal();
      ch.push_back(x + means[static_cast<std::size_t>(c)]);
    }
    out.push_back(ch);
  }
  return out;
}

}  // namespace

TEST(McmcDiagnostics, RhatSeesChainsThatDisagree) {
  const auto same = diagnose(ar1_chains(4, 2000, 0.5, {0, 0, 0, 0}, 1));
  EXPECT_LT(same.rhat, 1.01);
  const auto apart = diagnose(ar1_chains(4, 2000, 0.5, {0, 0, 0, 1.0}, 2));
  EXPECT_GT(apart.rhat, 1.05);
}

TEST(McmcDiagnostics, EssOfAnAr1ChainMatchesTheory) {
  const double phi = 0.8;
  const int m = 4, n = 5000;
  const auto d = diagnose(ar1_chains(m, n, phi, {0, 0, 0, 0}, 3));
  const double expected = m * n * (1 - phi) / (1 + phi);  // integrated autocorrelation time
  EXPECT_NEAR(d.ess_bulk, expected, 0.2 * expected);
}

TEST(Mcmc, RecoversACorrelatedGaussian) {
  const Eigen::Vector2d mu(0.4, 0.6);
  const double s1 = 0.05, s2 = 0.08, rho = 0.7;
  Eigen::Matrix2d cov;
  cov << s1 * s1, rho * s1 * s2, rho * s1 * s2, s2 * s2;
  const Eigen::Matrix2d inv = cov.inverse();
  auto logp = [&](const Eigen::VectorXd& u) {
    if ((u.array() < 0).any() || (u.array() > 1).any()) return -std::numeric_limits<double>::infinity();
    const Eigen::Vector2d d = u - mu;
    return -0.5 * d.dot(inv * d);
  };
  McmcOptions o;
  o.seed = 7;
  const ChainDraws draws = run_mcmc(logp, 2, o);
  ASSERT_EQ(draws.draws.size(), 4u);
  const Eigen::MatrixXd x = draws.pooled();
  const Eigen::VectorXd m = x.colwise().mean();
  EXPECT_NEAR(m[0], mu[0], 0.01);
  EXPECT_NEAR(m[1], mu[1], 0.015);
  const Eigen::MatrixXd c = (x.rowwise() - m.transpose()).transpose() * (x.rowwise() - m.transpose()) / (x.rows() - 1);
  EXPECT_NEAR(std::sqrt(c(0, 0)), s1, 0.005);
  EXPECT_NEAR(std::sqrt(c(1, 1)), s2, 0.008);
  EXPECT_NEAR(c(0, 1) / std::sqrt(c(0, 0) * c(1, 1)), rho, 0.05);
  for (const auto& d : diagnose(draws)) {
    EXPECT_LT(d.rhat, 1.01);
    EXPECT_GT(d.ess_bulk, 400);
  }
  // The 95% region of a bivariate Gaussian: chi^2_2 <= 5.991 (-log density <= 2.996).
  std::vector<double> lp = draws.pooled_logp();
  EXPECT_NEAR(quantile(lp, 0.05), -0.5 * 5.991, 0.15);
}

TEST(Posterior, VarianceIsMeasurementPlusSurrogatePlusDiscrepancy) {
  Measurement m;
  m.key = "BFE_J";
  m.value = 1.0;
  m.sd = 0.3;
  m.discrepancy_sd = 0.2;
  Predictor p = [](const Eigen::VectorXd&) {
    GpPrediction g;
    g.mean = 0.5;
    g.var_latent = 0.04;
    g.var_noise = 0.01;
    return g;
  };
  for (bool nugget : {true, false}) {
    LikelihoodOptions lo;
    lo.include_nugget = nugget;
    const Posterior post(1, {m}, {p}, lo);
    const auto t = post.terms(Eigen::VectorXd::Constant(1, 0.5));
    const double var = 0.09 + 0.04 + 0.04 + (nugget ? 0.01 : 0.0);
    EXPECT_NEAR(t.cov(0, 0), var, 1e-15);
    EXPECT_NEAR(t.log_density, -0.5 * 0.25 / var - 0.5 * std::log(var), 1e-12);
    EXPECT_EQ(post.log_density(Eigen::VectorXd::Constant(1, 1.5)), -std::numeric_limits<double>::infinity());
  }
}

TEST(Acquisition, BatchIsDistinctAndWhereThePosteriorIs) {
  // A GP of a smooth function from 8 points; the posterior is a narrow bump at (0.7, 0.3).
  const Eigen::MatrixXd x = sobol_points(8, 2, 0);
  Eigen::VectorXd y(8);
  for (int i = 0; i < 8; ++i) y[i] = std::sin(3 * x(i, 0)) + x(i, 1) * x(i, 1);
  const GaussianProcess gp = GaussianProcess::fit(x, y, GpOptions{});
  Measurement m;
  m.key = "BFE_J";
  m.sd = 0.01;
  m.value = gp.predict(Eigen::Vector2d(0.7, 0.3)).mean;
  const Posterior post(2, {m}, {[&](const Eigen::VectorXd& u) { return gp.predict(u); }}, LikelihoodOptions{});
  ft4dem::Rng rng(3);
  Eigen::MatrixXd draws(2000, 2);
  for (int i = 0; i < 2000; ++i) draws.row(i) << 0.7 + 0.03 * rng.normal(), 0.3 + 0.03 * rng.normal();
  const AcquisitionResult a = propose_batch({&gp}, post, draws, 4, AcquisitionOptions{});
  ASSERT_EQ(a.picks.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_LT((a.picks[i].u - Eigen::Vector2d(0.7, 0.3)).norm(), 0.3) << a.picks[i].u.transpose();
    for (std::size_t j = 0; j < i; ++j) EXPECT_GT((a.picks[i].u - a.picks[j].u).norm(), 1e-6);
  }
  EXPECT_LT(a.surrogate_share_after, a.surrogate_share_before);
}

// Posterior draws that repeat (a chain that rejected its proposals: 6 distinct points, each 400
// times) and a GP with a large nugget (noisy results): the batch still holds 4 distinct points
// (before the fix one round proposed the same point three times).
TEST(Acquisition, RepeatedDrawsAndANuggetStillGiveDistinctPoints) {
  const Eigen::MatrixXd x = sobol_points(12, 2, 0);
  ft4dem::Rng noise(5);
  Eigen::VectorXd y(12);
  for (int i = 0; i < 12; ++i) y[i] = std::sin(3 * x(i, 0)) + x(i, 1) * x(i, 1) + 0.2 * noise.normal();
  const GaussianProcess gp = GaussianProcess::fit(x, y, GpOptions{});
  Measurement m;
  m.key = "BFE_J";
  m.sd = 0.01;
  m.value = gp.predict(Eigen::Vector2d(0.7, 0.3)).mean;
  const Posterior post(2, {m}, {[&](const Eigen::VectorXd& u) { return gp.predict(u); }}, LikelihoodOptions{});
  Eigen::MatrixXd draws(2400, 2);
  for (int i = 0; i < 2400; ++i) draws.row(i) << 0.68 + 0.01 * (i % 6), 0.3 + 0.005 * (i % 6);
  const AcquisitionResult a = propose_batch({&gp}, post, draws, 4, AcquisitionOptions{});
  ASSERT_EQ(a.picks.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i)
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_GT((a.picks[i].u - a.picks[j].u).cwiseAbs().maxCoeff(), 1e-12)
          << i << " and " << j << ": " << a.picks[i].u.transpose();
}
