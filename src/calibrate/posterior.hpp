#pragma once
/// The calibration posterior over the unit cube of the parameters (uniform prior on the box;
/// a log-scale parameter is uniform in its log10): a Gaussian likelihood of the measured
/// quantities given each quantity's surrogate prediction, with variance
///   measurement sd^2 + surrogate variance (latent, plus the nugget when included)
///   + model-discrepancy sd^2,
/// and the bed-to-bed correlation of the quantities (BFE and SE come from one bed) on the
/// noise parts: the measurement's and the nugget's.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "calibrate/gp.hpp"

namespace ft4dem::calibrate {

/// One measured quantity: a summary.json key with its measured value and sd.
struct Measurement {
  std::string key;       ///< summary.json key, e.g. BFE_mJ_per_g
  std::string quantity;  ///< what it measures, e.g. BFE (two keys of one quantity are refused)
  std::string unit;      ///< of value and sd
  std::string where;     ///< file:line: measurements[k].key, for messages
  double value = 0;
  double sd = 0;
  double discrepancy_sd = 0;  ///< model discrepancy, same unit (0: none)
};

/// A surrogate's prediction of one quantity at a point of the unit cube.
using Predictor = std::function<GpPrediction(const Eigen::VectorXd&)>;

struct LikelihoodOptions {
  /// Add the surrogate's noise variance (the simulations' bed-to-bed scatter) to the
  /// likelihood's variance. Right when the measurement's sd does not hold the scatter of one
  /// bed against the mean response; conservative (twice counted) when it does.
  bool include_nugget = true;
  /// Correlation of the quantities' noise (m x m, unit diagonal); empty = none.
  Eigen::MatrixXd correlation;
};

/// The pieces of the likelihood at one point (for reports and diagnostics).
struct LikelihoodTerms {
  Eigen::VectorXd predicted;  ///< surrogate means
  Eigen::VectorXd var_latent, var_noise;
  Eigen::MatrixXd cov;        ///< the likelihood's covariance
  Eigen::VectorXd z;          ///< (measured - predicted) / sqrt(cov_ii)
  double chi2 = 0;            ///< r^t cov^-1 r
  double log_density = 0;
};

class Posterior {
 public:
  Posterior(int dims, std::vector<Measurement> measurements, std::vector<Predictor> predictors,
            LikelihoodOptions options);
  /// log density up to a constant; -infinity outside the unit cube.
  double log_density(const Eigen::VectorXd& u) const;
  LikelihoodTerms terms(const Eigen::VectorXd& u) const;
  int dims() const { return dims_; }
  const std::vector<Measurement>& measurements() const { return measurements_; }
  const LikelihoodOptions& options() const { return options_; }
  /// The likelihood's variance of quantity i at u less the latent surrogate part (what a
  /// perfect surrogate would leave).
  double irreducible_variance(std::size_t i, const GpPrediction& p) const;

 private:
  int dims_;
  std::vector<Measurement> measurements_;
  std::vector<Predictor> predictors_;
  LikelihoodOptions options_;
};

/// The correlation of two quantities' leave-one-out residuals over the same runs (standardised
/// by their LOO sd), with its 95% interval (Fisher z); clipped to [-0.95, 0.95]. n < 5 gives 0.
struct CorrelationEstimate {
  double r = 0;
  double lo = 0, hi = 0;
  int n = 0;
};
CorrelationEstimate residual_correlation(const LooResult& a, const LooResult& b);

}  // namespace ft4dem::calibrate
