#pragma once
/// Factor encoding and the effects-and-interactions model of Eq. 14 (Wilkinson et al. 2017):
/// intercept, main effects, two-way products and, as an option, quadratic terms.
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace ft4dem::analysis {

/// How one factor column enters the model. The encoded value is
///   natural: x;  log10: log10(x / unit);  coded: 2 (t(x) - mid) / (high - low)
/// where t is the factor's natural or log10 transform and low/high its range in the table.
struct FactorEncoding {
  std::string name;    ///< factor name used in term names ("mu_s")
  std::string column;  ///< CSV column it is read from
  std::string unit;    ///< unit of the column ("1", "Pa", "J m^-3")
  bool log10 = false;  ///< take log10(x/unit) first
  bool coded = false;  ///< then map [low, high] to [-1, +1]
  double low = 0;      ///< range of t(x) over the used rows (set when coded)
  double high = 0;
  /// "x", "log10(x/Pa)", "coded(log10(x/Pa))"...
  std::string transform_label() const;
  double encode(double x) const;
};

/// Named encodings: "paper" (mu_s, mu_r, e_p natural; Y, k log10), "coded" (paper, then -1..+1),
/// "natural" (every factor as read). Throws InputError for other names.
std::vector<FactorEncoding> paper_factors(const std::string& encoding);

/// One model term: a product of factor indices ({} intercept, {i} main, {i,j} interaction,
/// {i,i} quadratic).
struct Term {
  std::string name;
  std::vector<int> factors;
  int order() const { return static_cast<int>(factors.size()); }
};

/// Terms of Eq. 14 in the paper's order: intercept, main effects, then the products
/// (0,1),(0,2)...; quadratics after the interactions when asked.
std::vector<Term> eq14_terms(const std::vector<std::string>& factor_names, bool intercept,
                             bool interactions, bool quadratic);

/// The design matrix: one column per term, rows = runs; `z` holds the encoded factors.
Eigen::MatrixXd design_matrix(const Eigen::MatrixXd& z, const std::vector<Term>& terms);

}  // namespace ft4dem::analysis
