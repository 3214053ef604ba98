#pragma once
/// What the posterior says: per parameter the best estimate (MAP), median, mean, 95% interval
/// and whether the measurements identify it (posterior width against prior width); the
/// principal directions of the posterior with their widths; a ridge when parameters trade off
/// (a direction left as wide as the prior while another is pinned down); the 95%
/// highest-posterior-density region (as a log-density threshold); the misfit at the best point.
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "calibrate/mcmc.hpp"
#include "calibrate/parameters.hpp"
#include "calibrate/posterior.hpp"

namespace ft4dem::calibrate {

/// Identification thresholds on width / prior width (95% intervals).
inline constexpr double IDENTIFIED_RATIO = 0.5;
inline constexpr double WEAK_RATIO = 0.8;

struct ParameterEstimate {
  std::string name;
  double map = 0, median = 0, mean = 0, lo95 = 0, hi95 = 0;  ///< natural units (mean: of the prior's scale)
  double map_u = 0, median_u = 0, mean_u = 0, lo_u = 0, hi_u = 0, sd_u = 0;  ///< unit cube
  double width_ratio = 0;      ///< (hi_u - lo_u) / 0.95, the prior's 95% width
  std::string identification;  ///< identified | weakly identified | not identified
  double rhat = 0, ess = 0;
};

/// A principal direction of the posterior in the unit cube (unit vector).
struct Direction {
  Eigen::VectorXd v;
  double width = 0;        ///< 95% width of the draws' projection
  double prior_width = 0;  ///< 95% width of the prior's projection
  double ratio() const { return prior_width > 0 ? width / prior_width : 0.0; }
};

struct Ridge {
  bool found = false;
  std::vector<std::string> parameters;  ///< those that trade off (|component| >= 0.3)
  Eigen::VectorXd direction;            ///< along the ridge (unit cube)
  double along_ratio = 0;               ///< posterior / prior width along it
  double across_ratio = 0;              ///< width about the ridge's curve / prior width across
  std::vector<Eigen::VectorXd> curve_u; ///< the ridge's centre line, 2.5% to 97.5% along it
  std::string text;
};

struct MisfitAtBest {
  std::vector<double> predicted, residual;
  std::vector<double> z_total;        ///< residual / the likelihood's whole sd
  std::vector<double> z_measurement;  ///< residual / sqrt(measurement sd^2 + discrepancy^2 + nugget)
  double chi2 = 0;
};

struct PosteriorSummary {
  std::vector<ParameterEstimate> parameters;
  Eigen::MatrixXd correlation;   ///< of the draws in the unit cube (the prior's scale)
  std::vector<Direction> directions;  ///< widest first
  Ridge ridge;
  Eigen::VectorXd map_u;
  double map_log_density = 0;
  double hpd95_log_density = 0;  ///< a point is in the 95% region when its log density is above
  MisfitAtBest misfit;
  int draws = 0;
  std::vector<double> acceptance;
  int extensions = 0;
  std::vector<std::string> warnings;  ///< what the user must know (ridge, bounds, misfit, MCMC)
};

/// Summarises the chains; finds the MAP by NLopt (BOBYQA) from the best draw.
PosteriorSummary summarise(const Posterior& posterior, const ChainDraws& draws,
                           const ParameterSpace& space, const McmcOptions& mcmc);

/// Whether a point of the unit cube lies in the 95% highest-posterior-density region.
bool in_hpd95(const Posterior& posterior, const PosteriorSummary& summary, const Eigen::VectorXd& u);

/// Distance from a point to a polyline (such as a ridge's centre line), both in the unit cube;
/// to its one point when it has one; infinity when it is empty.
double distance_to_polyline(const std::vector<Eigen::VectorXd>& line, const Eigen::VectorXd& p);

/// The 95% width of the prior's projection on a unit direction (Sobol estimate).
double prior_width_along(const Eigen::VectorXd& v);

/// Quantile of a sample (linear interpolation between order statistics).
double quantile(std::vector<double> values, double q);

}  // namespace ft4dem::calibrate
