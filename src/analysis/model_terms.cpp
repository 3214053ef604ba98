#include "analysis/model_terms.hpp"

#include <cmath>

#include "core/error.hpp"

namespace ft4dem::analysis {

std::string FactorEncoding::transform_label() const {
  std::string t = log10 ? "log10(x/" + unit + ")" : "x";
  if (coded) t = "coded(" + t + ")";
  return t;
}

double FactorEncoding::encode(double x) const {
  double t = log10 ? std::log10(x) : x;  // the unit is 1 in the column's own unit
  if (coded) t = high > low ? (2.0 * t - (high + low)) / (high - low) : 0.0;
  return t;
}

std::vector<FactorEncoding> paper_factors(const std::string& encoding) {
  if (encoding != "paper" && encoding != "coded" && encoding != "natural")
    throw InputError("encoding '" + encoding + "': allowed are paper, coded, natural");
  const bool logs = encoding != "natural";
  const bool coded = encoding == "coded";
  std::vector<FactorEncoding> f = {
      {"mu_s", "mu_s", "1", false, coded, 0, 0},
      {"mu_r", "mu_r", "1", false, coded, 0, 0},
      {"e_p", "e_p", "1", false, coded, 0, 0},
      {"Y", "Y", "Pa", logs, coded, 0, 0},
      {"k", "k", "J m^-3", logs, coded, 0, 0},
  };
  return f;
}

std::vector<Term> eq14_terms(const std::vector<std::string>& names, bool intercept,
                             bool interactions, bool quadratic) {
  std::vector<Term> t;
  if (intercept) t.push_back({"intercept", {}});
  const int m = static_cast<int>(names.size());
  for (int i = 0; i < m; ++i) t.push_back({names[i], {i}});
  if (interactions)
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j) t.push_back({names[i] + "*" + names[j], {i, j}});
  if (quadratic)
    for (int i = 0; i < m; ++i) t.push_back({names[i] + "^2", {i, i}});
  return t;
}

Eigen::MatrixXd design_matrix(const Eigen::MatrixXd& z, const std::vector<Term>& terms) {
  Eigen::MatrixXd x(z.rows(), static_cast<Eigen::Index>(terms.size()));
  for (std::size_t c = 0; c < terms.size(); ++c) {
    for (Eigen::Index i = 0; i < z.rows(); ++i) {
      double v = 1.0;
      for (int f : terms[c].factors) v *= z(i, f);
      x(i, static_cast<Eigen::Index>(c)) = v;
    }
  }
  return x;
}

}  // namespace ft4dem::analysis
