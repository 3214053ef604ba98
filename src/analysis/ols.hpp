#pragma once
/// Ordinary least squares, statsmodels style: OlsModel (data) -> fit() -> OlsResults (statistics).
/// Householder QR on equilibrated columns with one step of iterative refinement (residuals in
/// long double), so ill-conditioned problems such as NIST Longley keep their certified digits.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace ft4dem::analysis {

/// One estimated term of a fitted model.
struct TermEstimate {
  std::string name;
  double estimate = 0;
  double std_error = 0;
  double ci95 = 0;  ///< half-width t(0.975, n-p) * std_error
  double t = 0;
  double p_value = 0;
  double norm = 0;             ///< Eq. 8: |beta_p| * ||X_p||
  double norm_normalised = 0;  ///< norm / max norm of this model (Fig. 9)
};

/// Statistics of one fit. R2 = 1 - SSE/sum (y - ybar)^2 whether or not the model has an intercept;
/// R2_uncentred = 1 - SSE/sum y^2; F = [sum (yhat - ybar)^2/(p-1)] / [SSE/(n-p)].
struct OlsResults {
  std::vector<TermEstimate> terms;
  long n = 0;
  long p = 0;
  long df_resid = 0;
  double sse = 0;
  double s = 0;  ///< residual standard deviation sqrt(SSE/(n-p))
  double r2 = 0;
  double r2_uncentred = 0;
  std::optional<double> f;        ///< absent when p = 1
  std::optional<double> f_crit;   ///< F(0.95; p-1, n-p)
  std::optional<double> f_p_value;
  std::vector<double> fitted;
  std::vector<double> residuals;

  const TermEstimate* term(const std::string& name) const;
};

/// A linear model y = X beta + e with named columns.
class OlsModel {
 public:
  OlsModel(Eigen::VectorXd y, Eigen::MatrixXd x, std::vector<std::string> names);
  /// Fits; throws InputError when n <= p or X is rank deficient (naming the dependent column).
  OlsResults fit() const;

  const Eigen::MatrixXd& x() const { return x_; }
  const Eigen::VectorXd& y() const { return y_; }
  const std::vector<std::string>& names() const { return names_; }

 private:
  Eigen::VectorXd y_;
  Eigen::MatrixXd x_;
  std::vector<std::string> names_;
};

/// Numerical rank of X after scaling each column to unit norm (relative threshold 1e-10).
Eigen::Index numerical_rank(const Eigen::MatrixXd& x);

/// Residual sum of squares of the least-squares fit of y on X (same method as OlsModel::fit).
double residual_sum_of_squares(const Eigen::MatrixXd& x, const Eigen::VectorXd& y);

/// Upper quantiles used throughout: t(1 - alpha/2; df) and F(1 - alpha; df1, df2).
double t_quantile_two_sided(double alpha, double df);
double f_quantile_upper(double alpha, double df1, double df2);
double f_upper_tail(double f, double df1, double df2);

}  // namespace ft4dem::analysis
