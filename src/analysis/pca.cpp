#include "analysis/pca.hpp"

#include <cmath>
#include <sstream>

#include "core/error.hpp"

namespace ft4dem::analysis {
namespace {

void fix_sign(Eigen::Ref<Eigen::VectorXd> v) {
  Eigen::Index best = 0;
  for (Eigen::Index i = 1; i < v.size(); ++i)
    if (std::fabs(v(i)) > std::fabs(v(best)) + 1e-12) best = i;
  if (v(best) < 0) v = -v;
}

}  // namespace

PcaResults pca(const Eigen::MatrixXd& data, const std::vector<std::string>& variables,
               double tie_tolerance) {
  PcaResults r;
  const Eigen::Index n = data.rows();
  if (n < 3) throw InputError("PCA: needs at least 3 runs, got " + std::to_string(n));
  std::vector<Eigen::Index> keep;
  for (Eigen::Index j = 0; j < data.cols(); ++j) {
    const double mean = data.col(j).mean();
    const double sd =
        std::sqrt((data.col(j).array() - mean).square().sum() / static_cast<double>(n - 1));
    if (!(sd > 1e-12 * std::max(1.0, std::fabs(mean)))) {
      r.notes.push_back("variable '" + variables[static_cast<std::size_t>(j)] +
                        "' is constant over these runs and was left out of the PCA");
      continue;
    }
    keep.push_back(j);
    r.variables.push_back(variables[static_cast<std::size_t>(j)]);
    r.means.push_back(mean);
    r.std_devs.push_back(sd);
  }
  const Eigen::Index m = static_cast<Eigen::Index>(keep.size());
  if (m < 2) throw InputError("PCA: fewer than two non-constant variables");
  Eigen::MatrixXd z(n, m);
  for (Eigen::Index j = 0; j < m; ++j)
    z.col(j) = (data.col(keep[static_cast<std::size_t>(j)]).array() - r.means[j]) / r.std_devs[j];
  const Eigen::MatrixXd corr = z.transpose() * z / static_cast<double>(n - 1);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(corr);
  if (es.info() != Eigen::Success) throw std::runtime_error("PCA: eigen-decomposition failed");
  // Descending order.
  Eigen::VectorXd lambda = es.eigenvalues().reverse();
  Eigen::MatrixXd vecs = es.eigenvectors().rowwise().reverse();
  const double lmax = lambda(0);
  // Tie groups: consecutive eigenvalues within tolerance of each other.
  Eigen::Index g0 = 0;
  while (g0 < m) {
    Eigen::Index g1 = g0 + 1;
    while (g1 < m && std::fabs(lambda(g1 - 1) - lambda(g1)) <= tie_tolerance * lmax) ++g1;
    if (g1 - g0 > 1) {
      const Eigen::MatrixXd v = vecs.middleCols(g0, g1 - g0);
      const Eigen::MatrixXd proj = v * v.transpose();
      Eigen::MatrixXd basis(m, g1 - g0);
      Eigen::Index found = 0;
      for (Eigen::Index e = 0; e < m && found < g1 - g0; ++e) {
        Eigen::VectorXd u = proj.col(e);
        for (Eigen::Index b = 0; b < found; ++b) u -= basis.col(b).dot(u) * basis.col(b);
        if (u.norm() > 1e-6) basis.col(found++) = u.normalized();
      }
      vecs.middleCols(g0, g1 - g0) = basis;
      const double mean_l = lambda.segment(g0, g1 - g0).mean();
      std::ostringstream note;
      note << "components " << g0 + 1 << "-" << g1 << " have equal eigenvalues (" << mean_l
           << "): they span a subspace but are not unique; their loadings are one deterministic "
              "basis of it, not findings";
      r.notes.push_back(note.str());
      for (Eigen::Index c = g0; c < g1; ++c) {
        r.non_unique_components.push_back(static_cast<int>(c + 1));
        lambda(c) = mean_l;
      }
    }
    g0 = g1;
  }
  for (Eigen::Index c = 0; c < m; ++c) fix_sign(vecs.col(c));
  const double total = lambda.sum();
  const Eigen::MatrixXd scores = z * vecs;
  for (Eigen::Index c = 0; c < m; ++c) {
    r.eigenvalues.push_back(lambda(c));
    r.explained_variance.push_back(lambda(c) / total);
    std::vector<double> l(static_cast<std::size_t>(m));
    for (Eigen::Index v = 0; v < m; ++v) l[static_cast<std::size_t>(v)] = vecs(v, c);
    r.loadings.push_back(l);
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    std::vector<double> s(static_cast<std::size_t>(m));
    for (Eigen::Index c = 0; c < m; ++c) s[static_cast<std::size_t>(c)] = scores(i, c);
    r.scores.push_back(s);
  }
  return r;
}

}  // namespace ft4dem::analysis
