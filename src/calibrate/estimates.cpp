#include "calibrate/estimates.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <nlopt.hpp>

#include "calibrate/sampling.hpp"
#include "doe/study.hpp"

namespace ft4dem::calibrate {

namespace {

std::string fmt(double v, int digits = 4) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

std::vector<double> column(const Eigen::MatrixXd& x, Eigen::Index j) {
  std::vector<double> out(static_cast<std::size_t>(x.rows()));
  for (Eigen::Index i = 0; i < x.rows(); ++i) out[static_cast<std::size_t>(i)] = x(i, j);
  return out;
}

std::vector<double> projection(const Eigen::MatrixXd& x, const Eigen::VectorXd& v) {
  const Eigen::VectorXd p = x * v;
  return std::vector<double>(p.data(), p.data() + p.size());
}

double width95(const std::vector<double>& v) { return quantile(v, 0.975) - quantile(v, 0.025); }

struct MapProblem {
  const Posterior* posterior;
};

double map_objective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  (void)grad;
  const auto* p = static_cast<MapProblem*>(data);
  Eigen::VectorXd u(static_cast<Eigen::Index>(x.size()));
  for (std::size_t j = 0; j < x.size(); ++j) u[static_cast<Eigen::Index>(j)] = x[j];
  const double v = p->posterior->log_density(u);
  return std::isfinite(v) ? v : -1e300;
}

/// Sign convention of a direction: its largest component is positive.
Eigen::VectorXd canonical(Eigen::VectorXd v) {
  Eigen::Index k = 0;
  v.cwiseAbs().maxCoeff(&k);
  if (v[k] < 0) v = -v;
  return v;
}

}  // namespace

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double pos = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  const double f = pos - static_cast<double>(lo);
  return values[lo] * (1.0 - f) + values[hi] * f;
}

double prior_width_along(const Eigen::VectorXd& v) {
  const Eigen::MatrixXd s = sobol_points(4096, static_cast<int>(v.size()), 1);
  return width95(projection(s, v));
}

bool in_hpd95(const Posterior& posterior, const PosteriorSummary& summary, const Eigen::VectorXd& u) {
  return posterior.log_density(u) >= summary.hpd95_log_density;
}

double distance_to_polyline(const std::vector<Eigen::VectorXd>& line, const Eigen::VectorXd& p) {
  if (line.size() == 1) return (line[0] - p).norm();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Eigen::VectorXd& a = line[i];
    const Eigen::VectorXd& b = line[i + 1];
    const double len2 = (b - a).squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + t * (b - a) - p).norm());
  }
  return best;
}

PosteriorSummary summarise(const Posterior& posterior, const ChainDraws& draws,
                           const ParameterSpace& space, const McmcOptions& mcmc) {
  PosteriorSummary s;
  const int d = posterior.dims();
  const Eigen::MatrixXd x = draws.pooled();
  const std::vector<double> logp = draws.pooled_logp();
  s.draws = static_cast<int>(x.rows());
  s.acceptance = draws.acceptance;
  s.extensions = draws.extensions;
  const auto diag = diagnose(draws);

  // MAP: from the best draw, BOBYQA inside the box.
  Eigen::Index best = 0;
  for (Eigen::Index i = 1; i < x.rows(); ++i)
    if (logp[static_cast<std::size_t>(i)] > logp[static_cast<std::size_t>(best)]) best = i;
  std::vector<double> start(static_cast<std::size_t>(d));
  for (int j = 0; j < d; ++j) start[static_cast<std::size_t>(j)] = x(best, j);
  double map_value = logp[static_cast<std::size_t>(best)];
  {
    MapProblem prob{&posterior};
    nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(d));
    opt.set_lower_bounds(std::vector<double>(static_cast<std::size_t>(d), 0.0));
    opt.set_upper_bounds(std::vector<double>(static_cast<std::size_t>(d), 1.0));
    opt.set_max_objective(map_objective, &prob);
    opt.set_xtol_abs(1e-7);
    opt.set_maxeval(600);
    std::vector<double> t = start;
    for (auto& v : t) v = std::clamp(v, 0.0, 1.0);
    double f = 0;
    try {
      opt.optimize(t, f);
    } catch (const std::exception&) {
      f = -std::numeric_limits<double>::infinity();  // keep the best draw
    }
    if (f > map_value) {
      map_value = f;
      start = t;
    }
  }
  s.map_u.resize(d);
  for (int j = 0; j < d; ++j) s.map_u[j] = start[static_cast<std::size_t>(j)];
  s.map_log_density = map_value;
  s.hpd95_log_density = quantile(logp, 0.05);

  const Eigen::VectorXd mean = x.colwise().mean().transpose();
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(d, d);
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    const Eigen::VectorXd dx = x.row(i).transpose() - mean;
    cov += dx * dx.transpose();
  }
  cov /= std::max<Eigen::Index>(1, x.rows() - 1);
  s.correlation.resize(d, d);
  for (int a = 0; a < d; ++a)
    for (int b = 0; b < d; ++b) {
      const double den = std::sqrt(cov(a, a) * cov(b, b));
      s.correlation(a, b) = a == b ? 1.0 : (den > 0 ? cov(a, b) / den : 0.0);
    }

  for (int j = 0; j < d; ++j) {
    ParameterEstimate e;
    e.name = space.factors()[static_cast<std::size_t>(j)].name;
    const auto col = column(x, j);
    e.lo_u = quantile(col, 0.025);
    e.median_u = quantile(col, 0.5);
    e.hi_u = quantile(col, 0.975);
    e.mean_u = mean[j];
    e.sd_u = std::sqrt(cov(j, j));
    e.map_u = s.map_u[j];
    e.lo95 = space.to_natural(j, e.lo_u);
    e.hi95 = space.to_natural(j, e.hi_u);
    e.median = space.to_natural(j, e.median_u);
    e.mean = space.to_natural(j, e.mean_u);
    e.map = space.to_natural(j, e.map_u);
    e.width_ratio = (e.hi_u - e.lo_u) / 0.95;
    e.identification = e.width_ratio < IDENTIFIED_RATIO ? "identified"
                       : e.width_ratio < WEAK_RATIO     ? "weakly identified"
                                                        : "not identified";
    if (static_cast<std::size_t>(j) < diag.size()) {
      e.rhat = diag[static_cast<std::size_t>(j)].rhat;
      e.ess = diag[static_cast<std::size_t>(j)].ess_bulk;
    }
    s.parameters.push_back(e);
  }

  // Principal directions, widest first.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(cov);
  for (int k = d - 1; k >= 0; --k) {
    Direction dir;
    dir.v = canonical(eig.eigenvectors().col(k));
    dir.width = width95(projection(x, dir.v));
    dir.prior_width = prior_width_along(dir.v);
    s.directions.push_back(dir);
  }

  // A ridge: the widest direction as wide as the prior, mixing two or more parameters, while
  // the draws lie close to a centre line along it.
  if (d >= 2 && s.directions[0].ratio() >= IDENTIFIED_RATIO) {
    const Eigen::VectorXd v1 = s.directions[0].v;
    std::vector<std::string> involved;
    for (int j = 0; j < d; ++j)
      if (std::fabs(v1[j]) >= 0.3) involved.push_back(space.factors()[static_cast<std::size_t>(j)].name);
    const auto t = projection(x.rowwise() - mean.transpose(), v1);
    const int bins = 10;
    const double t_lo = quantile(t, 0.025), t_hi = quantile(t, 0.975);
    std::vector<double> centre_t;
    std::vector<Eigen::VectorXd> curve;
    for (int b = 0; b < bins; ++b) {
      const double a = quantile(t, 0.025 + 0.95 * b / bins), c = quantile(t, 0.025 + 0.95 * (b + 1) / bins);
      std::vector<std::vector<double>> cols(static_cast<std::size_t>(d));
      std::vector<double> ts;
      for (Eigen::Index i = 0; i < x.rows(); ++i) {
        const double ti = t[static_cast<std::size_t>(i)];
        if (ti < a || ti > c) continue;
        ts.push_back(ti);
        for (int j = 0; j < d; ++j) cols[static_cast<std::size_t>(j)].push_back(x(i, j));
      }
      if (ts.empty()) continue;
      Eigen::VectorXd p(d);
      for (int j = 0; j < d; ++j) p[j] = quantile(cols[static_cast<std::size_t>(j)], 0.5);
      centre_t.push_back(quantile(ts, 0.5));
      curve.push_back(p);
    }
    // Width across: residuals from the centre line (interpolated along t), in the other directions.
    double across = std::numeric_limits<double>::infinity();
    if (curve.size() >= 2) {
      std::vector<std::vector<double>> proj(static_cast<std::size_t>(d - 1));
      for (Eigen::Index i = 0; i < x.rows(); ++i) {
        const double ti = t[static_cast<std::size_t>(i)];
        if (ti < t_lo || ti > t_hi) continue;
        std::size_t k = 0;
        while (k + 2 < centre_t.size() && ti > centre_t[k + 1]) ++k;
        const double span = centre_t[k + 1] - centre_t[k];
        const double f = span > 0 ? std::clamp((ti - centre_t[k]) / span, 0.0, 1.0) : 0.0;
        const Eigen::VectorXd c = (1.0 - f) * curve[k] + f * curve[k + 1];
        const Eigen::VectorXd r = x.row(i).transpose() - c;
        for (int k2 = 1; k2 < d; ++k2) proj[static_cast<std::size_t>(k2 - 1)].push_back(r.dot(s.directions[static_cast<std::size_t>(k2)].v));
      }
      for (int k2 = 1; k2 < d; ++k2) {
        const double pw = s.directions[static_cast<std::size_t>(k2)].prior_width;
        if (pw > 0) across = std::min(across, width95(proj[static_cast<std::size_t>(k2 - 1)]) / pw);
      }
    }
    s.ridge.direction = v1;
    s.ridge.along_ratio = s.directions[0].ratio();
    s.ridge.across_ratio = across;
    s.ridge.curve_u = curve;
    s.ridge.parameters = involved;
    s.ridge.found = involved.size() >= 2 && across < IDENTIFIED_RATIO;
    if (s.ridge.found) {
      std::ostringstream os;
      os << "ridge: ";
      for (std::size_t i = 0; i < involved.size(); ++i)
        os << (i ? (i + 1 == involved.size() ? " and " : ", ") : "") << involved[i];
      os << " trade off: the measurements fix a combination of them (the posterior about its "
            "centre line is "
         << fmt(across, 2) << " of the prior's width across it) but not where along it ("
         << fmt(s.ridge.along_ratio, 2) << " of the prior's width); the line runs from (";
      const auto a = space.to_natural(curve.front()), b = space.to_natural(curve.back());
      for (int j = 0; j < d; ++j) os << (j ? ", " : "") << fmt(a[static_cast<std::size_t>(j)]);
      os << ") to (";
      for (int j = 0; j < d; ++j) os << (j ? ", " : "") << fmt(b[static_cast<std::size_t>(j)]);
      os << ") in (";
      for (int j = 0; j < d; ++j) os << (j ? ", " : "") << space.factors()[static_cast<std::size_t>(j)].name;
      os << "); any point on it reproduces the measurements as well, so no single best point "
            "is meaningful along it: add measurements that separate them";
      s.ridge.text = os.str();
      s.warnings.push_back(s.ridge.text);
    }
  }

  for (const auto& e : s.parameters) {
    const bool in_ridge = s.ridge.found && std::find(s.ridge.parameters.begin(), s.ridge.parameters.end(),
                                                     e.name) != s.ridge.parameters.end();
    if (e.identification == "not identified" && !in_ridge)
      s.warnings.push_back(e.name + " is not identified by these measurements: its 95% interval "
                           "covers " + fmt(100.0 * e.width_ratio, 3) + "% of the prior's width");
  }
  for (int j = 0; j < d; ++j) {
    const auto col = column(x, j);
    const double low_share = static_cast<double>(std::count_if(col.begin(), col.end(), [](double v) { return v < 0.02; })) / col.size();
    const double high_share = static_cast<double>(std::count_if(col.begin(), col.end(), [](double v) { return v > 0.98; })) / col.size();
    const auto& f = space.factors()[static_cast<std::size_t>(j)];
    if (low_share >= 0.2 && s.map_u[j] < 0.02)
      s.warnings.push_back("the posterior of " + f.name + " piles up at its low bound (" +
                           doe::number_text(f.low) + "): " + fmt(100 * low_share, 2) +
                           "% of the draws lie in the lowest 2% of the box; the measurements may "
                           "be matched best below it");
    if (high_share >= 0.2 && s.map_u[j] > 0.98)
      s.warnings.push_back("the posterior of " + f.name + " piles up at its high bound (" +
                           doe::number_text(f.high) + "): " + fmt(100 * high_share, 2) +
                           "% of the draws lie in the highest 2% of the box; the measurements may "
                           "be matched best above it");
  }

  const LikelihoodTerms at = posterior.terms(s.map_u);
  s.misfit.chi2 = at.chi2;
  for (std::size_t i = 0; i < posterior.measurements().size(); ++i) {
    const auto& m = posterior.measurements()[i];
    const auto ii = static_cast<Eigen::Index>(i);
    const double r = m.value - at.predicted[ii];
    s.misfit.predicted.push_back(at.predicted[ii]);
    s.misfit.residual.push_back(r);
    s.misfit.z_total.push_back(at.z[ii]);
    const double irr = m.sd * m.sd + m.discrepancy_sd * m.discrepancy_sd +
                       (posterior.options().include_nugget ? at.var_noise[ii] : 0.0);
    const double zm = r / std::sqrt(irr);
    s.misfit.z_measurement.push_back(zm);
    if (std::fabs(zm) > 3.0)
      s.warnings.push_back("misfit: at the best estimate the surrogate gives " + m.key + " = " +
                           fmt(at.predicted[ii]) + " " + m.unit + " against the measured " +
                           fmt(m.value) + " ± " + fmt(m.sd) + ": " + fmt(std::fabs(zm), 3) +
                           " measurement sd away; the model in this box cannot reproduce it");
  }
  for (std::size_t j = 0; j < s.parameters.size(); ++j) {
    const auto& e = s.parameters[j];
    if (e.rhat > mcmc.max_rhat || e.ess < mcmc.min_ess)
      s.warnings.push_back("MCMC: " + e.name + " has R-hat " + fmt(e.rhat, 4) + " and bulk ESS " +
                           fmt(e.ess, 4) + " (wanted R-hat <= " + fmt(mcmc.max_rhat, 4) +
                           ", ESS >= " + fmt(mcmc.min_ess, 4) + "): the intervals are uncertain");
  }
  return s;
}

}  // namespace ft4dem::calibrate
