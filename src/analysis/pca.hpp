#pragma once
/// Principal component analysis (Eq. 10, X = T Q^t + Z) of an autoscaled matrix, by the
/// eigen-decomposition of its correlation matrix (Eigen's SelfAdjointEigenSolver).
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace ft4dem::analysis {

/// All components are kept. Conventions (documented in docs/analysis.md):
///  - autoscaling: (x - mean) / sd with the n - 1 standard deviation;
///  - loadings: unit eigenvectors, loadings[c][v] for component c and variable v;
///  - scores: autoscaled data times loadings, scores[run][c];
///  - sign: each component's largest |loading| is positive (first such variable on a tie);
///  - eigenvalues within 1e-6 * largest of each other form a tie: their components span a
///    subspace but are not unique; they are reported in non_unique_components and replaced by
///    a deterministic basis (the variables' unit vectors projected onto the subspace, in
///    variable order, Gram-Schmidt orthonormalised) so that output never depends on the solver.
struct PcaResults {
  std::vector<std::string> variables;
  std::vector<double> means;
  std::vector<double> std_devs;
  std::vector<double> eigenvalues;          ///< descending
  std::vector<double> explained_variance;   ///< eigenvalue / sum, fractions
  std::vector<std::vector<double>> loadings;  ///< [component][variable]
  std::vector<std::vector<double>> scores;    ///< [run][component]
  std::vector<int> non_unique_components;     ///< 1-based component numbers
  std::vector<std::string> notes;
};

/// PCA of `data` (rows = runs, columns = variables). A constant column is dropped with a note.
PcaResults pca(const Eigen::MatrixXd& data, const std::vector<std::string>& variables,
               double tie_tolerance = 1e-6);

}  // namespace ft4dem::analysis
