#pragma once
/// Sensitivity-ranked backward elimination (Wilkinson et al. 2017, §2.3.2, Eqs 8-9).
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "analysis/ols.hpp"

namespace ft4dem::analysis {

/// The reduction rule. Default (the paper's, as issue 5 states it): rank the terms once by the
/// Eq. 8 norm of the starting model; try removing the least sensitive; accept when the partial
/// F of Eq. 9 is below F(1 - alpha; 1, n - p) of the current model; on rejection try the next;
/// after an acceptance start again from the least sensitive remaining; stop when none is accepted.
struct ReductionRule {
  bool rerank_each_step = false;         ///< re-rank by the current model's norms after each removal
  bool stop_at_first_rejection = false;  ///< stop as soon as one candidate is rejected
  /// Test each reduced model against the starting model instead of the current one:
  /// F = [(SSE_red - SSE_start)/(p_start - p_red)] / [SSE_start/(n - p_start)] against
  /// F(1 - alpha; p_start - p_red, n - p_start). An option to explore the paper's full-BFE set.
  bool against_start = false;
  double alpha = 0.05;
  /// "default" or '+'-joined options: "rerank", "first-rejection", "cumulative".
  static ReductionRule parse(const std::string& text);
  std::string label() const;
};

/// One tried removal.
struct EliminationStep {
  int step = 0;            ///< 1-based order of the try
  std::string term;
  double norm = 0;         ///< the term's Eq. 8 norm in the ranking used
  long p_before = 0;       ///< terms in the current model before the try
  double partial_f = 0;    ///< [(SSE_reduced - SSE_current)/1] / [SSE_current/(n - p_current)]
  double f_crit = 0;       ///< F(1 - alpha; 1, n - p_current)
  long df1 = 1;            ///< numerator degrees of freedom (1 unless against_start)
  long df2 = 0;            ///< denominator degrees of freedom
  bool accepted = false;
};

struct Reduction {
  std::vector<std::string> start_terms;
  std::vector<std::string> ranking;    ///< starting model's terms, least sensitive first
  std::vector<int> final_columns;      ///< columns of the start matrix kept, in order
  std::vector<EliminationStep> steps;
  OlsResults start_fit;
  OlsResults final_fit;
};

/// Runs the reduction from the full-rank start model (x, names) for response y.
Reduction reduce(const Eigen::MatrixXd& x, const Eigen::VectorXd& y,
                 const std::vector<std::string>& names, const ReductionRule& rule);

}  // namespace ft4dem::analysis
