// The posterior's frequentist behaviour on the stand-in (tests/calibrate/stand_in.hpp), through
// the calibration driver with the sequential design: over 50 seeded replicates (a random truth,
// its measurement, <= 25 simulations each) the 95% region holds the truth in 90-99% of them,
// the estimate is within 5% of the range in most, and the intervals are narrower than half the
// prior's width. A function with a built-in ridge is reported as not identifiable along it,
// with the ridge holding the truth.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>

#include <gtest/gtest.h>

#include "calibrate/estimates.hpp"
#include "stand_in.hpp"

using namespace ft4dem::calibrate;

namespace {

struct Outcome {
  bool covered = false;
  double max_error = 0;     ///< largest |MAP - truth| over the parameters, in prior widths
  double max_width = 0;     ///< largest 95% width / prior width
  int simulations = 0;
  bool ridge = false;
};

Outcome replicate(standin::Function f, std::uint64_t r, int total, int initial, int batch) {
  const auto t = standin::truth_of(f, r);
  const CalibrationInput in = standin::input(f, t, r, total, initial, batch);
  standin::FunctionSimulator sim(f, r);
  DriverOptions opt;
  opt.compare_eq14 = false;
  const CalibrationResult res = run_calibration(in, sim, opt);
  Outcome o;
  Eigen::VectorXd tu(static_cast<Eigen::Index>(t.size()));
  for (std::size_t j = 0; j < t.size(); ++j) tu[static_cast<Eigen::Index>(j)] = t[j];
  o.covered = res.log_density(tu) >= res.summary.hpd95_log_density;
  for (std::size_t j = 0; j < t.size(); ++j) {
    const auto& e = res.summary.parameters[j];
    o.max_error = std::max(o.max_error, std::fabs(e.map_u - t[j]));
    o.max_width = std::max(o.max_width, e.width_ratio);
  }
  o.simulations = sim.runs();
  o.ridge = res.summary.ridge.found;
  return o;
}

int replicates() {
  const char* e = std::getenv("FT4DEM_COVERAGE_REPLICATES");
  return e && *e ? std::atoi(e) : 50;
}

}  // namespace

TEST(CalibrateCoverage, TwoParametersSequentialDesign) {
  const int n = replicates();
  int covered = 0, close = 0, narrow = 0, ridges = 0, most_sims = 0;
  for (int r = 0; r < n; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const Outcome o = replicate(standin::Function::smooth2, static_cast<std::uint64_t>(r), 25, 10, 5);
    covered += o.covered;
    close += o.max_error <= 0.05;
    narrow += o.max_width < 0.5;
    ridges += o.ridge;
    most_sims = std::max(most_sims, o.simulations);
    if (std::getenv("FT4DEM_COVERAGE_VERBOSE"))
      std::cerr << "replicate " << r << ": covered " << o.covered << " error " << o.max_error << " width "
                << o.max_width << " sims " << o.simulations << " "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s\n";
  }
  RecordProperty("covered", covered);
  RecordProperty("estimate_within_5pc", close);
  RecordProperty("narrower_than_half", narrow);
  std::cerr << "coverage: " << covered << "/" << n << " regions hold the truth; " << close << "/" << n
            << " estimates within 5% of the range; " << narrow << "/" << n << " intervals narrower than half "
            << "the prior; at most " << most_sims << " simulations\n";
  EXPECT_LE(most_sims, 25);
  EXPECT_GE(covered, static_cast<int>(std::ceil(0.90 * n)));
  EXPECT_LE(covered, static_cast<int>(std::floor(0.99 * n)));
  EXPECT_GT(close, n / 2);
  EXPECT_GE(narrow, static_cast<int>(std::ceil(0.9 * n)));
  EXPECT_EQ(ridges, 0) << "an identifiable function reported as a ridge";
}

TEST(CalibrateRidge, ReportedAlongTheRidgeWithTheTruthOnIt) {
  // Both quantities depend on mu_s and mu_r only through u_s + u_r: the measurements fix the
  // sum, not the split. Five replicates with truths on different ridges. A 95% region holds
  // the truth with probability 0.95, so at least 4 of 5 must (P = 0.977 when the region is
  // right); every truth must lie on the reported ridge.
  int covered = 0;
  for (std::uint64_t r = 0; r < 5; ++r) {
    auto t = standin::truth_of(standin::Function::ridge2, 100 + r);
    CalibrationInput in = standin::input(standin::Function::ridge2, t, 100 + r, 25, 10, 5);
    Eigen::VectorXd tu(2);
    tu << t[0], t[1];
    in.truth = in.space.to_natural(tu);
    standin::FunctionSimulator sim(standin::Function::ridge2, 100 + r);
    DriverOptions opt;
    opt.compare_eq14 = false;
    const CalibrationResult res = run_calibration(in, sim, opt);
    const auto& ridge = res.summary.ridge;
    SCOPED_TRACE("replicate " + std::to_string(r) + ", truth " + std::to_string(t[0]) + ", " + std::to_string(t[1]));
    EXPECT_TRUE(ridge.found) << "along " << ridge.along_ratio << " across " << ridge.across_ratio;
    EXPECT_EQ(ridge.parameters, (std::vector<std::string>{"mu_s", "mu_r"}));
    const Eigen::Vector2d along(1 / std::sqrt(2.0), -1 / std::sqrt(2.0));
    EXPECT_GT(std::fabs(ridge.direction.dot(along)), 0.95) << ridge.direction.transpose();
    // The [truth] check the calibration reports is the one computed here from its posterior.
    ASSERT_TRUE(res.truth.given);
    EXPECT_NEAR((res.truth.u - tu).norm(), 0.0, 1e-12);
    EXPECT_EQ(res.truth.in_hpd95, res.log_density(tu) >= res.summary.hpd95_log_density);
    covered += res.truth.in_hpd95;
    EXPECT_NEAR(res.truth.ridge_distance_u, distance_to_polyline(ridge.curve_u, tu), 1e-12);
    EXPECT_LT(res.truth.ridge_distance_u, 0.05) << "the truth lies on the reported ridge";
    for (const auto& e : res.summary.parameters) EXPECT_NE(e.identification, "identified") << e.name;
    EXPECT_FALSE(ridge.text.empty());
    bool warned = false;
    for (const auto& w : res.summary.warnings) warned = warned || w.rfind("ridge:", 0) == 0;
    EXPECT_TRUE(warned);
  }
  EXPECT_GE(covered, 4) << "replicates whose truth lies in the 95% region";
}

TEST(CalibrateTruth, ReportedInsideOrOutsideTheRegion) {
  // The same calibration (replicate 3 of the smooth function) checked against its own truth
  // and against a point in the far corner of the box: the [truth] check changes nothing that is
  // fitted, and says inside or outside as the posterior's log density does.
  const auto t = standin::truth_of(standin::Function::smooth2, 3);
  Eigen::VectorXd tu(2), far(2);
  tu << t[0], t[1];
  far << (t[0] < 0.5 ? 0.98 : 0.02), (t[1] < 0.5 ? 0.98 : 0.02);
  DriverOptions opt;
  opt.compare_eq14 = false;
  CalibrationInput in = standin::input(standin::Function::smooth2, t, 3, 16, 8, 4);
  standin::FunctionSimulator plain_sim(standin::Function::smooth2, 3);
  const CalibrationResult plain = run_calibration(in, plain_sim, opt);
  EXPECT_FALSE(plain.truth.given);
  EXPECT_EQ(truth_text(in, plain), "");
  for (int k = 0; k < 2; ++k) {
    const Eigen::VectorXd u = k == 0 ? tu : far;
    in.truth = in.space.to_natural(u);
    standin::FunctionSimulator sim(standin::Function::smooth2, 3);
    const CalibrationResult res = run_calibration(in, sim, opt);
    ASSERT_TRUE(res.truth.given);
    EXPECT_EQ(res.summary.parameters[0].median_u, plain.summary.parameters[0].median_u) << "the truth changed the fit";
    EXPECT_DOUBLE_EQ(res.truth.log_density, res.log_density(u));
    EXPECT_EQ(res.truth.in_hpd95, res.log_density(u) >= res.summary.hpd95_log_density);
    EXPECT_LT(res.truth.ridge_distance_u, 0) << "no ridge, no distance from it";
    const std::string line = truth_text(in, res);
    EXPECT_NE(line.find(res.truth.in_hpd95 ? "INSIDE the 95% region" : "OUTSIDE the 95% region"), std::string::npos)
        << line;
    EXPECT_NE(summary_text(in, res).find(line), std::string::npos);
    const auto j = to_json(in, res);
    EXPECT_EQ(j["posterior"]["truth"]["in_hpd95"].get<bool>(), res.truth.in_hpd95);
    if (k == 1) {
      EXPECT_FALSE(res.truth.in_hpd95) << "a corner far from the truth (" << far.transpose() << ") is in the region";
    }
  }
}
