#include "analysis/ols.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>

#include "core/error.hpp"

namespace ft4dem::analysis {
namespace {

constexpr double RANK_TOL = 1e-10;

struct Solution {
  Eigen::VectorXd beta;
  Eigen::MatrixXd r_inv_scaled;  // R^-1 of the scaled problem (for the covariance)
  Eigen::VectorXd scale;         // column norms
};

/// Residual y - X b accumulated in long double.
Eigen::VectorXd residual_ld(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                            const Eigen::VectorXd& b) {
  Eigen::VectorXd r(y.size());
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    long double acc = y(i);
    for (Eigen::Index j = 0; j < x.cols(); ++j)
      acc -= static_cast<long double>(x(i, j)) * static_cast<long double>(b(j));
    r(i) = static_cast<double>(acc);
  }
  return r;
}

Solution solve(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  Solution s;
  s.scale = x.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < s.scale.size(); ++j)
    if (s.scale(j) == 0) s.scale(j) = 1;
  const Eigen::MatrixXd xs = x * s.scale.cwiseInverse().asDiagonal();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(xs);
  const Eigen::Index p = x.cols();
  const auto r = qr.matrixQR().topLeftCorner(p, p).triangularView<Eigen::Upper>();
  Eigen::VectorXd bs = qr.solve(y);
  // Iterative refinement: solve for the correction from the long double residual.
  for (int it = 0; it < 2; ++it) {
    const Eigen::VectorXd res = residual_ld(xs, y, bs);
    bs += qr.solve(res);
  }
  s.beta = bs.cwiseQuotient(s.scale);
  s.r_inv_scaled = r.solve(Eigen::MatrixXd::Identity(p, p));
  return s;
}

}  // namespace

const TermEstimate* OlsResults::term(const std::string& name) const {
  for (const auto& t : terms)
    if (t.name == name) return &t;
  return nullptr;
}

Eigen::Index numerical_rank(const Eigen::MatrixXd& x) {
  if (x.cols() == 0) return 0;
  Eigen::VectorXd scale = x.colwise().norm().transpose();
  for (Eigen::Index j = 0; j < scale.size(); ++j)
    if (scale(j) == 0) scale(j) = 1;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(x * scale.cwiseInverse().asDiagonal());
  qr.setThreshold(RANK_TOL);
  return qr.rank();
}

double residual_sum_of_squares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  if (x.cols() == 0) return y.squaredNorm();
  const Solution s = solve(x, y);
  return residual_ld(x, y, s.beta).squaredNorm();
}

double t_quantile_two_sided(double alpha, double df) {
  return boost::math::quantile(boost::math::students_t(df), 1.0 - alpha / 2.0);
}
double f_quantile_upper(double alpha, double df1, double df2) {
  return boost::math::quantile(boost::math::fisher_f(df1, df2), 1.0 - alpha);
}
double f_upper_tail(double f, double df1, double df2) {
  return boost::math::cdf(boost::math::complement(boost::math::fisher_f(df1, df2), f));
}

OlsModel::OlsModel(Eigen::VectorXd y, Eigen::MatrixXd x, std::vector<std::string> names)
    : y_(std::move(y)), x_(std::move(x)), names_(std::move(names)) {
  if (x_.rows() != y_.size() || static_cast<std::size_t>(x_.cols()) != names_.size())
    throw std::invalid_argument("OlsModel: inconsistent sizes");
}

OlsResults OlsModel::fit() const {
  const long n = static_cast<long>(x_.rows());
  const long p = static_cast<long>(x_.cols());
  if (p == 0) throw InputError("least squares: the model has no terms");
  if (n <= p)
    throw InputError("least squares: " + std::to_string(n) + " runs for " + std::to_string(p) +
                     " terms; at least p + 1 runs are needed for standard errors");
  if (numerical_rank(x_) < p) {
    // Name the first column that depends on the ones before it.
    for (long j = 1; j <= p; ++j)
      if (numerical_rank(x_.leftCols(j)) < j)
        throw InputError("least squares: the design is rank deficient: term '" + names_[j - 1] +
                         "' is a linear combination of the terms before it");
  }
  const Solution sol = solve(x_, y_);
  const Eigen::VectorXd res = residual_ld(x_, y_, sol.beta);

  OlsResults r;
  r.n = n;
  r.p = p;
  r.df_resid = n - p;
  r.sse = res.squaredNorm();
  const double s2 = r.sse / static_cast<double>(r.df_resid);
  r.s = std::sqrt(s2);
  const double ybar = y_.mean();
  const double sst = (y_.array() - ybar).square().sum();
  const double sst_u = y_.squaredNorm();
  r.r2 = 1.0 - r.sse / sst;
  r.r2_uncentred = 1.0 - r.sse / sst_u;
  r.fitted.resize(n);
  r.residuals.resize(n);
  double ssr = 0;
  for (long i = 0; i < n; ++i) {
    r.residuals[i] = res(i);
    r.fitted[i] = y_(i) - res(i);
    ssr += (r.fitted[i] - ybar) * (r.fitted[i] - ybar);
  }
  if (p > 1 && s2 > 0) {
    r.f = (ssr / static_cast<double>(p - 1)) / s2;
    r.f_crit = f_quantile_upper(0.05, static_cast<double>(p - 1), static_cast<double>(r.df_resid));
    r.f_p_value = f_upper_tail(*r.f, static_cast<double>(p - 1), static_cast<double>(r.df_resid));
  }
  const double tq = t_quantile_two_sided(0.05, static_cast<double>(r.df_resid));
  const Eigen::VectorXd cov_diag_scaled = sol.r_inv_scaled.rowwise().squaredNorm();
  const boost::math::students_t tdist(static_cast<double>(r.df_resid));
  double max_norm = 0;
  for (long j = 0; j < p; ++j) {
    TermEstimate t;
    t.name = names_[j];
    t.estimate = sol.beta(j);
    t.std_error = std::sqrt(s2 * cov_diag_scaled(j)) / sol.scale(j);
    t.ci95 = tq * t.std_error;
    if (t.std_error > 0) {
      t.t = t.estimate / t.std_error;
      t.p_value = 2.0 * boost::math::cdf(boost::math::complement(tdist, std::fabs(t.t)));
    } else {  // an exact fit: no residual variance
      t.t = std::copysign(std::numeric_limits<double>::infinity(), t.estimate);
      t.p_value = 0;
    }
    t.norm = std::fabs(t.estimate) * x_.col(j).norm();
    max_norm = std::max(max_norm, t.norm);
    r.terms.push_back(t);
  }
  for (auto& t : r.terms) t.norm_normalised = max_norm > 0 ? t.norm / max_norm : 0;
  return r;
}

}  // namespace ft4dem::analysis
