#include "calibrate/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include "calibrate/sampling.hpp"
#include "core/error.hpp"
#include "core/version.hpp"
#include "io/config.hpp"

namespace ft4dem::calibrate {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

namespace {

constexpr int STATE_SCHEMA = 1;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string hex(std::uint64_t h) {
  std::ostringstream os;
  os << std::hex << h;
  return os.str();
}

std::string fmt(double v, int digits = 4) {
  std::ostringstream os;
  os.precision(digits);
  os << v;
  return os.str();
}

doe::Study study_of(const CalibrationInput& in) {
  doe::Study s;
  s.file = in.file;
  s.base = in.base;
  s.base_where = in.base_where;
  s.factors = in.space.factors();
  s.seed = in.seed;
  return s;
}

long seed_of(const CalibrationInput& in, int id) { return in.seeds_differ ? in.seed + id - 1 : in.seed; }

/// Values of the measured keys in a run folder's summary.json; false with `why` if missing.
bool read_values(const std::string& folder, const std::vector<Measurement>& ms, std::vector<double>& values,
                 std::string& why) {
  values.assign(ms.size(), std::numeric_limits<double>::quiet_NaN());
  try {
    const auto j = nlohmann::json::parse(read_text(folder + "/summary.json"));
    for (std::size_t i = 0; i < ms.size(); ++i) {
      const std::optional<double> v = summary_value(j, ms[i].key, why);
      if (!v) {
        why = folder + "/summary.json " + why;
        return false;
      }
      values[i] = *v;
    }
  } catch (const std::exception& e) {
    why = folder + "/summary.json cannot be read: " + e.what();
    return false;
  }
  return true;
}

/// The first key at which two TOML tables differ ("" when equal), for messages.
std::string first_difference(const toml::node& a, const toml::node& b, const std::string& path) {
  if (a.type() != b.type()) {
    const bool numbers = (a.is_integer() || a.is_floating_point()) && (b.is_integer() || b.is_floating_point());
    if (!numbers) return path.empty() ? "(top level)" : path;
    return a.value<double>() == b.value<double>() ? "" : path;
  }
  if (const auto* ta = a.as_table()) {
    const auto* tb = b.as_table();
    for (const auto& [k, v] : *ta) {
      const std::string p = path.empty() ? std::string(k.str()) : path + "." + std::string(k.str());
      const toml::node* w = tb->get(k.str());
      if (!w) return p;
      const std::string d = first_difference(v, *w, p);
      if (!d.empty()) return d;
    }
    for (const auto& [k, v] : *tb)
      if (!ta->get(k.str())) return path.empty() ? std::string(k.str()) : path + "." + std::string(k.str());
    return "";
  }
  if (const auto* aa = a.as_array()) {
    const auto* ab = b.as_array();
    if (aa->size() != ab->size()) return path;
    for (std::size_t i = 0; i < aa->size(); ++i) {
      const std::string d = first_difference(*aa->get(i), *ab->get(i), path + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  if (a.is_string()) return a.value<std::string>() == b.value<std::string>() ? "" : path;
  if (a.is_boolean()) return a.value<bool>() == b.value<bool>() ? "" : path;
  if (a.is_integer() || a.is_floating_point()) return a.value<double>() == b.value<double>() ? "" : path;
  return "";  // dates and times: not used by run configurations
}

/// Finished runs of another study or calibration folder whose configuration is this
/// calibration's base with only the parameters and the bed seed changed.
std::vector<SimPoint> reused_points(const CalibrationInput& in, std::vector<std::string>& notes) {
  std::vector<SimPoint> out;
  if (in.reuse.empty()) return out;
  const fs::path points = fs::path(in.reuse) / "points";
  if (!fs::is_directory(points))
    throw InputError(in.file + ": [design] reuse: \"" + in.reuse + "\" has no points/ folder (a study or "
                     "calibration output folder is needed)");
  std::vector<fs::path> dirs;
  for (const auto& e : fs::directory_iterator(points))
    if (e.is_directory()) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  const toml::table base = io::parse_toml_file(in.base);
  const doe::Study study = study_of(in);
  int not_done = 0, outside = 0;
  for (const auto& dir : dirs) {
    const std::string d = dir.string();
    if (doe::read_point_result(d).status != doe::PointStatus::ok) {
      ++not_done;
      continue;
    }
    toml::table cfg;
    try {
      cfg = io::parse_toml_file(d + "/config.toml");
    } catch (const InputError& e) {
      notes.push_back("reuse: " + d + " skipped: " + e.what());
      continue;
    }
    SimPoint p;
    p.origin = "reused";
    p.folder = d;
    bool ok = true;
    for (const auto& f : in.space.factors()) {
      const auto v = cfg.at_path(f.key).value<double>();
      if (!v) {
        notes.push_back("reuse: " + d + " skipped: its config.toml has no number at " + f.key);
        ok = false;
        break;
      }
      p.natural.push_back(*v);
    }
    if (!ok) continue;
    p.seed = cfg.at_path(doe::SEED_KEY).value<long>().value_or(0);
    doe::DesignPoint dp;
    dp.natural = p.natural;
    dp.seed = p.seed;
    toml::table expected = doe::point_config(base, study, dp);
    toml::table actual = cfg;
    expected.erase("base_dir");
    actual.erase("base_dir");
    const std::string diff = first_difference(actual, expected, "");
    if (!diff.empty()) {
      notes.push_back("reuse: " + d + " skipped: its configuration differs from this calibration's base " +
                      in.base + " at " + diff + " (only the parameters and bed.seed may differ)");
      continue;
    }
    const Eigen::VectorXd u = in.space.to_unit(p.natural);
    if ((u.array() < -1e-9).any() || (u.array() > 1 + 1e-9).any()) {
      ++outside;
      continue;
    }
    std::string why;
    if (!read_values(d, in.measurements, p.values, why)) {
      notes.push_back("reuse: " + d + " skipped: " + why);
      continue;
    }
    p.status = doe::PointStatus::ok;
    const auto j = nlohmann::json::parse(read_text(d + "/summary.json"));
    p.wall_time_s = j.value("wall_time_s", 0.0);
    out.push_back(std::move(p));
  }
  notes.push_back("reuse: " + std::to_string(out.size()) + " finished run" + (out.size() == 1 ? "" : "s") +
                  " of " + in.reuse + " used" +
                  (not_done ? "; " + std::to_string(not_done) + " not finished" : std::string()) +
                  (outside ? "; " + std::to_string(outside) + " outside the parameter box" : std::string()));
  return out;
}

json state_json(const CalibrationInput& in, const std::vector<SimPoint>& own) {
  json j;
  j["schema_version"] = STATE_SCHEMA;
  j["simulation_hash"] = hex(in.simulation_hash);
  j["plan_hash"] = hex(in.plan_hash);
  j["points"] = json::array();
  for (const auto& p : own)
    j["points"].push_back({{"id", p.id}, {"round", p.round}, {"origin", p.origin}, {"natural", p.natural},
                           {"seed", p.seed}});
  return j;
}

void save_state(const CalibrationInput& in, const std::string& out_dir, const std::vector<SimPoint>& own) {
  if (out_dir.empty()) return;
  fs::create_directories(out_dir);
  doe::write_file_atomic(out_dir + "/rounds.json", state_json(in, own).dump(1) + "\n");
}

std::string point_dir(const std::string& out_dir, int id) {
  return out_dir + "/points/" + doe::point_folder(id, id);
}

/// Largest move of any interval end or median between two rounds, in prior widths.
double estimate_change(const std::vector<ParameterEstimate>& a, const std::vector<ParameterEstimate>& b) {
  double c = 0;
  for (std::size_t j = 0; j < a.size() && j < b.size(); ++j)
    c = std::max({c, std::fabs(a[j].lo_u - b[j].lo_u), std::fabs(a[j].hi_u - b[j].hi_u),
                  std::fabs(a[j].median_u - b[j].median_u)});
  return c;
}

/// Makes a correlation matrix positive definite by shrinking it towards the identity.
Eigen::MatrixXd positive_definite(Eigen::MatrixXd r) {
  const Eigen::MatrixXd id = Eigen::MatrixXd::Identity(r.rows(), r.cols());
  for (int k = 0; k < 20; ++k) {
    Eigen::LLT<Eigen::MatrixXd> llt(r);
    if (llt.info() == Eigen::Success && llt.matrixL().toDenseMatrix().diagonal().minCoeff() > 1e-3) return r;
    r = 0.8 * r + 0.2 * id;
  }
  return id;
}

/// Everything fitted on one round's data.
struct RoundFit {
  std::vector<GaussianProcess> gps;
  std::vector<Eq14Surrogate> eq14;
  std::vector<SurrogateFit> fits;
  CorrelationEstimate correlation;
  Eigen::MatrixXd corr;
  std::unique_ptr<Posterior> posterior;
  ChainDraws draws;
  PosteriorSummary summary;
};

RoundFit fit_round(const CalibrationInput& in, const std::vector<const SimPoint*>& data,
                   SurrogateKind kind, std::uint64_t mcmc_seed) {
  RoundFit f;
  const int d = in.space.dims();
  const auto n = static_cast<Eigen::Index>(data.size());
  const std::size_t m = in.measurements.size();
  Eigen::MatrixXd x(n, d), nat(n, d);
  for (Eigen::Index i = 0; i < n; ++i) {
    x.row(i) = in.space.to_unit(data[static_cast<std::size_t>(i)]->natural).transpose();
    for (int j = 0; j < d; ++j) nat(i, j) = data[static_cast<std::size_t>(i)]->natural[static_cast<std::size_t>(j)];
  }
  std::vector<Predictor> predictors;
  f.gps.reserve(m);
  f.eq14.reserve(m);
  for (std::size_t q = 0; q < m; ++q) {
    Eigen::VectorXd y(n);
    for (Eigen::Index i = 0; i < n; ++i) y[i] = data[static_cast<std::size_t>(i)]->values[q];
    SurrogateFit sf;
    sf.key = in.measurements[q].key;
    if (kind == SurrogateKind::gp) {
      f.gps.push_back(GaussianProcess::fit(x, y, in.gp));
      const auto& gp = f.gps.back();
      sf.kind = "gp";
      sf.loo = gp.loo();
      sf.hyper = gp.hyper();
      sf.mean_coefficients = gp.mean_coefficients();
      sf.log_marginal_likelihood = gp.log_marginal_likelihood();
      sf.note = gp.fit_note();
    } else {
      f.eq14.push_back(Eq14Surrogate::fit(in.space, nat, y));
      const auto& e = f.eq14.back();
      sf.kind = "eq14";
      sf.loo = e.loo();
      sf.eq14_terms = e.final_terms();
      sf.eq14_residual_sd = e.residual_sd();
    }
    f.fits.push_back(sf);
  }
  for (std::size_t q = 0; q < m; ++q) {
    if (kind == SurrogateKind::gp) {
      const GaussianProcess* gp = &f.gps[q];
      predictors.push_back([gp](const Eigen::VectorXd& u) { return gp->predict(u); });
    } else {
      const Eq14Surrogate* e = &f.eq14[q];
      predictors.push_back([e](const Eigen::VectorXd& u) { return e->predict(u); });
    }
  }
  f.corr = Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(m));
  if (m >= 2) f.correlation = residual_correlation(f.fits[0].loo, f.fits[1].loo);
  for (std::size_t a = 0; a < m; ++a)
    for (std::size_t b = 0; b < a; ++b) {
      double r = 0;
      if (in.correlation == CorrelationMode::runs) r = residual_correlation(f.fits[a].loo, f.fits[b].loo).r;
      else if (in.correlation == CorrelationMode::fixed) r = in.correlation_value;
      f.corr(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = r;
      f.corr(static_cast<Eigen::Index>(b), static_cast<Eigen::Index>(a)) = r;
    }
  f.corr = positive_definite(f.corr);
  LikelihoodOptions lo;
  lo.include_nugget = in.include_nugget;
  lo.correlation = f.corr;
  f.posterior = std::make_unique<Posterior>(d, in.measurements, predictors, lo);
  McmcOptions mo = in.mcmc;
  mo.seed = mcmc_seed;
  const Posterior* post = f.posterior.get();
  f.draws = run_mcmc([post](const Eigen::VectorXd& u) { return post->log_density(u); }, d, mo);
  f.summary = summarise(*f.posterior, f.draws, in.space, mo);
  return f;
}

/// The finished points a round's fit uses: the reused ones and the own ones of rounds up to
/// `round` (a resumed calibration has later rounds' points recorded already; fitting round r
/// on exactly the points an uninterrupted run had then gives the same posterior).
std::vector<const SimPoint*> usable(const std::vector<SimPoint>& reused, const std::vector<SimPoint>& own,
                                    int round = std::numeric_limits<int>::max()) {
  std::vector<const SimPoint*> out;
  for (const auto& p : reused)
    if (p.status == doe::PointStatus::ok) out.push_back(&p);
  for (const auto& p : own)
    if (p.status == doe::PointStatus::ok && p.round <= round) out.push_back(&p);
  return out;
}

/// Simulations spent by the end of `round`: reused ones and own ones of rounds up to it.
int spent(const std::vector<SimPoint>& reused, const std::vector<SimPoint>& own, int round) {
  int n = static_cast<int>(reused.size());
  for (const auto& p : own) n += p.round <= round;
  return n;
}

json estimate_json(const ParameterEstimate& e) {
  return {{"name", e.name},           {"map", e.map},          {"median", e.median},
          {"mean", e.mean},           {"lo95", e.lo95},        {"hi95", e.hi95},
          {"map_u", e.map_u},         {"median_u", e.median_u}, {"mean_u", e.mean_u},
          {"lo95_u", e.lo_u},         {"hi95_u", e.hi_u},      {"sd_u", e.sd_u},
          {"width_ratio", e.width_ratio}, {"identification", e.identification},
          {"rhat", e.rhat},           {"ess_bulk", e.ess}};
}

json loo_json(const LooResult& l) {
  return {{"observed", l.observed}, {"predicted", l.predicted}, {"sd", l.sd},      {"rmse", l.rmse},
          {"q2", l.q2},             {"coverage95", l.coverage95}, {"max_abs_z", l.max_abs_z}};
}

json surrogate_json(const SurrogateFit& s, const Measurement& m) {
  json j;
  j["key"] = s.key;
  j["unit"] = m.unit;
  j["kind"] = s.kind;
  if (s.kind == "gp") {
    j["length_scales"] = s.hyper.length;
    j["signal_sd"] = s.hyper.signal_sd;
    j["noise_sd"] = s.hyper.noise_sd;
    j["mean_coefficients"] = s.mean_coefficients;
    j["log_marginal_likelihood"] = s.log_marginal_likelihood;
    j["fit"] = s.note;
  } else {
    j["terms"] = s.eq14_terms;
    j["residual_sd"] = s.eq14_residual_sd;
  }
  j["loo"] = loo_json(s.loo);
  return j;
}

json summary_json(const PosteriorSummary& s, const ParameterSpace& space) {
  json j;
  j["estimates"] = json::array();
  for (const auto& e : s.parameters) j["estimates"].push_back(estimate_json(e));
  json corr = json::array();
  for (Eigen::Index a = 0; a < s.correlation.rows(); ++a) {
    json row = json::array();
    for (Eigen::Index b = 0; b < s.correlation.cols(); ++b) row.push_back(s.correlation(a, b));
    corr.push_back(row);
  }
  j["correlation"] = corr;
  j["directions"] = json::array();
  for (const auto& dv : s.directions)
    j["directions"].push_back({{"vector_u", std::vector<double>(dv.v.data(), dv.v.data() + dv.v.size())},
                               {"width_u", dv.width},
                               {"prior_width_u", dv.prior_width},
                               {"ratio", dv.ratio()},
                               {"identified", dv.ratio() < IDENTIFIED_RATIO}});
  json ridge;
  ridge["found"] = s.ridge.found;
  ridge["parameters"] = s.ridge.parameters;
  ridge["along_ratio"] = s.ridge.along_ratio;
  ridge["across_ratio"] = std::isfinite(s.ridge.across_ratio) ? json(s.ridge.across_ratio) : json(nullptr);
  ridge["direction_u"] = std::vector<double>(s.ridge.direction.data(), s.ridge.direction.data() + s.ridge.direction.size());
  ridge["curve"] = json::array();
  for (const auto& c : s.ridge.curve_u) ridge["curve"].push_back(space.to_natural(c));
  ridge["text"] = s.ridge.text;
  j["ridge"] = ridge;
  j["map"] = space.to_natural(s.map_u);
  j["map_log_density"] = s.map_log_density;
  j["hpd95_log_density"] = s.hpd95_log_density;
  j["misfit_at_map"] = {{"predicted", s.misfit.predicted},
                        {"residual", s.misfit.residual},
                        {"z_total", s.misfit.z_total},
                        {"z_measurement", s.misfit.z_measurement},
                        {"chi2", s.misfit.chi2}};
  j["draws"] = s.draws;
  j["acceptance"] = s.acceptance;
  j["extensions"] = s.extensions;
  j["warnings"] = s.warnings;
  return j;
}

}  // namespace

doe::PointSet point_set(const CalibrationInput& input, const std::vector<SimPoint>& points) {
  doe::PointSet set;
  set.study = study_of(input);
  for (const auto& p : points) {
    doe::DesignPoint dp;
    dp.id = p.id;
    dp.natural = p.natural;
    dp.seed = p.seed;
    set.points.push_back(dp);
  }
  set.folder_points = 0;
  return set;
}

namespace {

/// A batch as rank 0 sends it to the other ranks.
std::string batch_text(const std::vector<SimPoint>& points) {
  json j = json::array();
  for (const auto& p : points) j.push_back({{"id", p.id}, {"natural", p.natural}, {"seed", p.seed}});
  return j.dump();
}

std::vector<SimPoint> batch_of(const std::string& text) {
  std::vector<SimPoint> out;
  for (const auto& p : nlohmann::json::parse(text)) {
    SimPoint s;
    s.id = p.at("id").get<int>();
    s.natural = p.at("natural").get<std::vector<double>>();
    s.seed = p.at("seed").get<long>();
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

RunnerSimulator::RunnerSimulator(const CalibrationInput& input, std::string out_dir, doe::RunnerOptions options,
                                 const doe::MpiSession& mpi)
    : input_(input), out_(std::move(out_dir)), opt_(options), mpi_(mpi) {}

int RunnerSimulator::concurrency() const { return std::max(1, opt_.jobs) * std::max(1, mpi_.size()); }

bool RunnerSimulator::run(std::vector<SimPoint>& points) {
  std::vector<SimPoint> batch;
  for (const auto& p : points)
    if (std::find(failed_here_.begin(), failed_here_.end(), p.id) == failed_here_.end()) batch.push_back(p);
  if (mpi_.size() > 1) mpi_.broadcast(batch_text(batch));
  if (!batch.empty()) doe::run_points(point_set(input_, batch), out_, opt_, mpi_);
  pending_.clear();
  for (auto& p : points) {
    if (std::find(failed_here_.begin(), failed_here_.end(), p.id) != failed_here_.end()) continue;
    const doe::PointResult r = doe::read_point_result(p.folder);
    p.wall_time_s = r.wall_time_s;
    if (r.status == doe::PointStatus::ok) {
      std::string why;
      p.status = read_values(p.folder, input_.measurements, p.values, why) ? doe::PointStatus::ok
                                                                            : doe::PointStatus::failed;
      p.error = why;
    } else if (r.status == doe::PointStatus::failed) {
      p.status = doe::PointStatus::failed;
      p.error = r.error;
    } else if (opt_.prepare_only) {
      p.status = doe::PointStatus::pending;
      pending_.push_back(p.id);
      continue;
    } else {
      p.status = doe::PointStatus::failed;
      p.error = "did not finish (see " + p.folder + "/log.txt)";
    }
    if (p.status == doe::PointStatus::failed && !opt_.prepare_only) failed_here_.push_back(p.id);
  }
  return pending_.empty();
}

void RunnerSimulator::serve() {
  for (;;) {
    const std::string text = mpi_.broadcast("");
    if (text.empty()) return;
    const std::vector<SimPoint> batch = batch_of(text);
    if (!batch.empty()) doe::run_points(point_set(input_, batch), out_, opt_, mpi_);
  }
}

void RunnerSimulator::finish() {
  if (finished_) return;
  finished_ = true;
  if (mpi_.size() > 1) mpi_.broadcast("");
}

std::vector<SimPoint> recorded_points(const CalibrationInput& in, const std::string& out_dir) {
  std::vector<SimPoint> out;
  const std::string path = out_dir + "/rounds.json";
  if (out_dir.empty() || !fs::exists(path)) return out;
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_text(path));
  } catch (const std::exception& e) {
    throw InputError(path + ": cannot be read (" + e.what() + "): it records the calibration's points; "
                     "remove the folder to start again");
  }
  if (j.value("schema_version", 0) != STATE_SCHEMA)
    throw InputError(path + ": written by another version of ft4dem (schema " +
                     std::to_string(j.value("schema_version", 0)) + ", this one reads " +
                     std::to_string(STATE_SCHEMA) + ")");
  if (j.value("simulation_hash", std::string()) != hex(in.simulation_hash))
    throw InputError(out_dir + " holds a calibration of other simulations (its base configuration, "
                     "parameter keys or seeds differ from " + in.file + "): use another --out, with "
                     "[design] reuse = \"" + out_dir + "\" to use its finished runs");
  for (const auto& p : j.at("points")) {
    SimPoint s;
    s.id = p.at("id").get<int>();
    s.round = p.at("round").get<int>();
    s.origin = p.at("origin").get<std::string>();
    s.natural = p.at("natural").get<std::vector<double>>();
    s.seed = p.at("seed").get<long>();
    s.folder = point_dir(out_dir, s.id);
    if (static_cast<int>(s.natural.size()) != in.space.dims())
      throw InputError(path + ": point " + std::to_string(s.id) + " has " + std::to_string(s.natural.size()) +
                       " parameters, the calibration " + std::to_string(in.space.dims()));
    out.push_back(std::move(s));
  }
  return out;
}

std::string run_configuration(const CalibrationInput& in, const std::vector<double>& natural,
                              const std::string& header) {
  const toml::table base = io::parse_toml_file(in.base);
  doe::DesignPoint dp;
  dp.natural = natural;
  dp.seed = in.seed;
  const toml::table t = doe::point_config(base, study_of(in), dp);
  std::string text;
  std::istringstream hs(header);
  for (std::string line; std::getline(hs, line);) text += "# " + line + "\n";
  return text + doe::toml_text(t);
}

CalibrationResult run_calibration(const CalibrationInput& in, Simulator& sim, const DriverOptions& opt) {
  CalibrationResult res;
  const int d = in.space.dims();
  std::vector<SimPoint> reused = reused_points(in, res.reuse_notes);
  std::vector<SimPoint> own = recorded_points(in, opt.out_dir);
  if (!opt.out_dir.empty() && fs::exists(opt.out_dir + "/rounds.json")) {
    const auto j = nlohmann::json::parse(read_text(opt.out_dir + "/rounds.json"));
    if (j.value("plan_hash", std::string()) != hex(in.plan_hash))
      res.notes.push_back("the calibration file changed since the last rounds (other than the budget's "
                          "total): the " + std::to_string(own.size()) +
                          " points asked for so far are kept; the next rounds follow the new input");
  }
  if (own.empty() && opt.surrogate == SurrogateKind::gp) {
    const int n_new = std::max(0, in.budget.initial - static_cast<int>(reused.size()));
    const Eigen::MatrixXd u = in.initial_design == InitialDesign::sobol
                                  ? sobol_points(n_new, d, 0)
                                  : latin_hypercube(n_new, d, static_cast<std::uint64_t>(in.seed));
    for (int i = 0; i < n_new; ++i) {
      SimPoint p;
      p.id = i + 1;
      p.round = 0;
      p.origin = "initial";
      p.natural = in.space.to_natural(u.row(i).transpose());
      p.seed = seed_of(in, p.id);
      p.folder = point_dir(opt.out_dir, p.id);
      own.push_back(p);
    }
    save_state(in, opt.out_dir, own);
  }
  const int batch_size = in.budget.batch > 0 ? in.budget.batch : std::max(1, sim.concurrency());
  int round = 0;
  for (;;) {
    if (opt.surrogate == SurrogateKind::gp) {
      if (!sim.run(own)) {
        res.finished = false;
        res.points = reused;
        res.points.insert(res.points.end(), own.begin(), own.end());
        res.stop_reason = "the points of round " + std::to_string(round) + " are prepared, not run";
        return res;
      }
    } else {
      // The Eq. 14 answer runs nothing: it reads the runs already finished.
      for (auto& p : own)
        if (doe::read_point_result(p.folder).status == doe::PointStatus::ok) {
          std::string why;
          p.status = read_values(p.folder, in.measurements, p.values, why) ? doe::PointStatus::ok
                                                                            : doe::PointStatus::failed;
          p.error = why;
        }
    }
    // An Eq. 14 answer fits every finished run; the sequential design, those up to this round.
    const int upto = opt.surrogate == SurrogateKind::gp ? round : std::numeric_limits<int>::max();
    const auto data = usable(reused, own, upto);
    const int used = spent(reused, own, upto);
    const int needed = opt.surrogate == SurrogateKind::gp
                           ? (in.gp.mean == MeanFunction::constant ? 3 : d + 3)
                           : 2 + d + d * (d - 1) / 2;
    if (static_cast<int>(data.size()) < needed) {
      std::string failed;
      for (const auto& p : own)
        if (p.status == doe::PointStatus::failed && failed.size() < 400) failed += "\n  point " + std::to_string(p.id) + ": " + p.error;
      const std::string what = std::to_string(data.size()) + " finished simulation" + (data.size() == 1 ? "" : "s") +
                               ", the " + (opt.surrogate == SurrogateKind::gp ? "Gaussian process" : "Eq. 14 surrogate") +
                               " needs at least " + std::to_string(needed);
      if (opt.surrogate == SurrogateKind::eq14)
        throw InputError(what + ": --surrogate eq14 runs no simulation; give a study folder with "
                         "[design] reuse, or run the calibration with the Gaussian process first");
      throw SimulationError(what + failed);
    }
    const std::uint64_t mseed = in.mcmc.seed * 1000003ULL + static_cast<std::uint64_t>(round);
    auto fit_ptr = std::make_shared<RoundFit>(fit_round(in, data, opt.surrogate, mseed));
    RoundFit& fit = *fit_ptr;
    RoundRecord rec;
    rec.round = round;
    for (const auto& p : own)
      if (p.round == round) rec.new_points.push_back(p.id);
    rec.simulations = static_cast<int>(data.size());
    rec.estimates = fit.summary.parameters;
    rec.ridge = fit.summary.ridge.found;
    for (const auto& f : fit.fits) rec.loo_rmse.push_back(f.loo.rmse);
    if (!res.rounds.empty()) {
      rec.change = estimate_change(res.rounds.back().estimates, rec.estimates);
      rec.stable = rec.change < in.stop.interval_change ? res.rounds.back().stable + 1 : 0;
    }
    std::string stop;
    if (opt.surrogate == SurrogateKind::eq14) stop = "the Eq. 14 surrogate: no sequential design";
    else if (used >= in.budget.total) stop = "budget spent (" + std::to_string(used) + " simulations)";
    else if (rec.stable >= in.stop.rounds)
      stop = "the posterior stopped moving: for " + std::to_string(in.stop.rounds) + " round" +
             (in.stop.rounds == 1 ? "" : "s") + " no 95% interval end or median moved by " +
             fmt(in.stop.interval_change, 3) + " of its prior width or more";
    if (opt.progress)
      std::cerr << "calibrate: round " << round << ": " << data.size() << " simulations"
                << (rec.change >= 0 ? ", largest move " + fmt(rec.change, 3) + " of the prior width" : std::string())
                << (stop.empty() ? "" : "; stop: " + stop) << "\n";
    if (stop.empty()) {
      const int next = round + 1;
      bool recorded = false;
      for (const auto& p : own) recorded = recorded || p.round == next;
      if (!recorded) {
        std::vector<const GaussianProcess*> gps;
        for (const auto& g : fit.gps) gps.push_back(&g);
        AcquisitionOptions ao = opt.acquisition;
        ao.sobol_skip = 1 + static_cast<long>(next) * (ao.eval_prior + ao.candidates_prior);
        const int k = std::min(batch_size, in.budget.total - used);
        const AcquisitionResult acq = propose_batch(gps, *fit.posterior, fit.draws.pooled(), k, ao);
        rec.surrogate_share_before = acq.surrogate_share_before;
        rec.surrogate_share_after = acq.surrogate_share_after;
        int id = own.empty() ? 0 : own.back().id;
        for (const auto& pick : acq.picks) {
          SimPoint p;
          p.id = ++id;
          p.round = next;
          p.origin = "sequential";
          p.natural = in.space.to_natural(pick.u);
          p.seed = seed_of(in, p.id);
          p.folder = point_dir(opt.out_dir, p.id);
          own.push_back(p);
        }
        save_state(in, opt.out_dir, own);
      }
    }
    res.rounds.push_back(rec);
    if (!stop.empty()) {
      res.stop_reason = stop;
      res.surrogates = fit.fits;
      res.correlation = fit.correlation;
      res.correlation_matrix = fit.corr;
      res.summary = fit.summary;
      res.draws = fit.draws;
      res.log_density = [fit_ptr](const Eigen::VectorXd& u) { return fit_ptr->posterior->log_density(u); };
      break;
    }
    ++round;
  }
  res.finished = true;
  res.points = reused;
  res.points.insert(res.points.end(), own.begin(), own.end());
  if (!in.truth.empty()) {
    res.truth.given = true;
    res.truth.u = in.space.to_unit(in.truth);
    res.truth.log_density = res.log_density(res.truth.u);
    res.truth.in_hpd95 = res.truth.log_density >= res.summary.hpd95_log_density;
    if (res.summary.ridge.found) res.truth.ridge_distance_u = distance_to_polyline(res.summary.ridge.curve_u, res.truth.u);
  }
  if (opt.surrogate == SurrogateKind::gp && opt.compare_eq14) {
    const auto data = usable(reused, own);
    if (static_cast<int>(data.size()) > 1 + d + d * (d - 1) / 2 + 1) {
      try {
        RoundFit e = fit_round(in, data, SurrogateKind::eq14, in.mcmc.seed * 1000003ULL + 999983ULL);
        res.has_eq14 = true;
        res.eq14_surrogates = e.fits;
        res.eq14_summary = e.summary;
      } catch (const InputError& e) {
        res.notes.push_back(std::string("Eq. 14 comparison not fitted: ") + e.what());
      }
    }
  }
  if (!opt.out_dir.empty()) {
    fs::create_directories(opt.out_dir);
    doe::write_file_atomic(opt.out_dir + "/calibration.json", to_json(in, res).dump(1) + "\n");
    std::ostringstream header;
    header << "Best estimate (posterior mode) of " << in.file << ", written by ft4dem calibrate.\n";
    if (res.summary.ridge.found)
      header << "A RIDGE: " << res.summary.ridge.text << ".\nThis is one point on it; ridge_*.toml "
             << "are others along it.\n";
    header << "Run it: ft4dem run " << opt.out_dir << "/best.toml --out DIR";
    doe::write_file_atomic(opt.out_dir + "/best.toml",
                           run_configuration(in, in.space.to_natural(res.summary.map_u), header.str()));
    for (const auto& e : fs::directory_iterator(opt.out_dir))
      if (e.path().filename().string().rfind("ridge_", 0) == 0) fs::remove(e.path());
    if (res.summary.ridge.found) {
      const auto& curve = res.summary.ridge.curve_u;
      const int k = std::min<int>(5, static_cast<int>(curve.size()));
      for (int i = 0; i < k; ++i) {
        const std::size_t c = k == 1 ? 0 : static_cast<std::size_t>(std::lround(i * (curve.size() - 1.0) / (k - 1)));
        doe::write_file_atomic(opt.out_dir + "/ridge_" + std::to_string(i + 1) + ".toml",
                               run_configuration(in, in.space.to_natural(curve[c]),
                                                 "Point " + std::to_string(i + 1) + " of " + std::to_string(k) +
                                                     " along the posterior's ridge (" + in.file + ")"));
      }
    }
    doe::write_file_atomic(opt.out_dir + "/calibration.txt", summary_text(in, res));
  }
  return res;
}

nlohmann::ordered_json to_json(const CalibrationInput& in, const CalibrationResult& r) {
  json j;
  j["schema_version"] = CALIBRATION_SCHEMA_VERSION;
  j["ft4dem_version"] = VERSION;
  j["input"] = in.file;
  j["description"] = in.description;
  j["base"] = in.base;
  j["finished"] = r.finished;
  j["stop_reason"] = r.stop_reason;
  j["parameters"] = json::array();
  for (int k = 0; k < in.space.dims(); ++k) {
    const auto& f = in.space.factors()[static_cast<std::size_t>(k)];
    j["parameters"].push_back({{"name", f.name}, {"key", f.key}, {"unit", f.unit}, {"low", f.low},
                               {"high", f.high}, {"prior", "uniform in " + in.space.scale_name(k)}});
  }
  j["measurements"] = json::array();
  for (const auto& m : in.measurements)
    j["measurements"].push_back({{"key", m.key}, {"quantity", m.quantity}, {"unit", m.unit}, {"value", m.value},
                                 {"sd", m.sd}, {"discrepancy_sd", m.discrepancy_sd}});
  j["likelihood"] = {{"variance", std::string("measurement sd^2 + surrogate latent variance") +
                                      (in.include_nugget ? " + surrogate nugget (bed-to-bed scatter)" : "") +
                                      " + discrepancy sd^2"},
                     {"nugget_included", in.include_nugget},
                     {"correlation", in.correlation == CorrelationMode::runs   ? "estimated from the runs (LOO residuals)"
                                     : in.correlation == CorrelationMode::none ? "none"
                                                                               : "fixed"}};
  json cm = json::array();
  for (Eigen::Index a = 0; a < r.correlation_matrix.rows(); ++a) {
    json row = json::array();
    for (Eigen::Index b = 0; b < r.correlation_matrix.cols(); ++b) row.push_back(r.correlation_matrix(a, b));
    cm.push_back(row);
  }
  j["likelihood"]["correlation_matrix"] = cm;
  j["likelihood"]["loo_residual_correlation"] = {{"r", r.correlation.r}, {"lo95", r.correlation.lo},
                                                 {"hi95", r.correlation.hi}, {"n", r.correlation.n}};
  j["simulations"] = json::array();
  for (const auto& p : r.points) {
    json s;
    s["id"] = p.id;
    s["round"] = p.round;
    s["origin"] = p.origin;
    s["folder"] = p.folder;
    s["seed"] = p.seed;
    json par;
    for (int k = 0; k < in.space.dims(); ++k) par[in.space.factors()[static_cast<std::size_t>(k)].name] = p.natural[static_cast<std::size_t>(k)];
    s["parameters"] = par;
    s["status"] = p.status == doe::PointStatus::ok ? "ok" : p.status == doe::PointStatus::failed ? "failed" : "pending";
    if (p.status == doe::PointStatus::ok) {
      json v;
      for (std::size_t q = 0; q < in.measurements.size(); ++q) v[in.measurements[q].key] = p.values[q];
      s["results"] = v;
      s["wall_time_s"] = p.wall_time_s;
    } else if (!p.error.empty()) {
      s["error"] = p.error;
    }
    j["simulations"].push_back(s);
  }
  j["surrogates"] = json::array();
  for (std::size_t q = 0; q < r.surrogates.size(); ++q)
    j["surrogates"].push_back(surrogate_json(r.surrogates[q], in.measurements[q]));
  j["posterior"] = summary_json(r.summary, in.space);
  if (r.truth.given) {
    json t;
    t["values"] = in.truth;
    t["u"] = std::vector<double>(r.truth.u.data(), r.truth.u.data() + r.truth.u.size());
    t["log_density"] = r.truth.log_density;
    t["in_hpd95"] = r.truth.in_hpd95;
    t["ridge_distance_u"] = r.truth.ridge_distance_u >= 0 ? json(r.truth.ridge_distance_u) : json(nullptr);
    j["posterior"]["truth"] = t;
  }
  // The draws, thinned to at most 4000, with their log density (unit cube and natural units).
  json draws = json::array();
  const Eigen::MatrixXd pooled = r.draws.pooled();
  const auto logp = r.draws.pooled_logp();
  const Eigen::Index step = std::max<Eigen::Index>(1, pooled.rows() / 4000);
  for (Eigen::Index i = 0; i < pooled.rows(); i += step) {
    json row = in.space.to_natural(pooled.row(i).transpose());
    row.push_back(logp[static_cast<std::size_t>(i)]);
    draws.push_back(row);
  }
  j["posterior"]["samples_columns"] = [&] {
    json c = in.space.names();
    c.push_back("log_density");
    return c;
  }();
  j["posterior"]["samples"] = draws;
  j["rounds"] = json::array();
  for (const auto& rd : r.rounds) {
    json x;
    x["round"] = rd.round;
    x["new_points"] = rd.new_points;
    x["simulations"] = rd.simulations;
    x["estimates"] = json::array();
    for (const auto& e : rd.estimates) x["estimates"].push_back(estimate_json(e));
    x["change"] = rd.change < 0 ? json(nullptr) : json(rd.change);
    x["stable_rounds"] = rd.stable;
    x["loo_rmse"] = rd.loo_rmse;
    x["ridge"] = rd.ridge;
    x["surrogate_share_before_next"] = rd.surrogate_share_before;
    x["surrogate_share_after_next"] = rd.surrogate_share_after;
    j["rounds"].push_back(x);
  }
  if (r.has_eq14) {
    json e;
    e["surrogates"] = json::array();
    for (std::size_t q = 0; q < r.eq14_surrogates.size(); ++q)
      e["surrogates"].push_back(surrogate_json(r.eq14_surrogates[q], in.measurements[q]));
    e["posterior"] = summary_json(r.eq14_summary, in.space);
    j["eq14_comparison"] = e;
  }
  j["notes"] = r.reuse_notes;
  for (const auto& n : r.notes) j["notes"].push_back(n);
  j["units"] = {{"parameters", "natural units of each parameter (see parameters[].unit)"},
                {"_u", "unit cube: 0 = low, 1 = high, linear in the prior's scale"},
                {"measurements", "see measurements[].unit"},
                {"wall_time_s", "s"}};
  return j;
}

std::string truth_text(const CalibrationInput& in, const CalibrationResult& r) {
  if (!r.truth.given) return "";
  std::ostringstream os;
  os << "the truth given in [truth] (";
  for (std::size_t j = 0; j < in.truth.size(); ++j)
    os << (j ? ", " : "") << in.space.factors()[j].name << " = " << fmt(in.truth[j]);
  os << ") lies " << (r.truth.in_hpd95 ? "INSIDE" : "OUTSIDE") << " the 95% region (log density "
     << fmt(r.truth.log_density) << ", the region's threshold " << fmt(r.summary.hpd95_log_density) << ")";
  if (r.truth.ridge_distance_u >= 0)
    os << "; its distance from the ridge's centre line is " << fmt(r.truth.ridge_distance_u, 3)
       << " (unit cube: 1 = the box's side)";
  return os.str();
}

std::string summary_text(const CalibrationInput& in, const CalibrationResult& r) {
  std::ostringstream os;
  const auto& s = r.summary;
  os << "Calibration of " << in.file << ": " << r.points.size() << " simulations";
  int ok = 0;
  for (const auto& p : r.points) ok += p.status == doe::PointStatus::ok;
  os << " (" << ok << " ok), " << r.rounds.size() << " round" << (r.rounds.size() == 1 ? "" : "s")
     << "; stopped: " << r.stop_reason << "\n";
  os << "Surrogates (leave-one-out):\n";
  for (std::size_t q = 0; q < r.surrogates.size(); ++q) {
    const auto& f = r.surrogates[q];
    os << "  " << f.key << " [" << in.measurements[q].unit << "] " << f.kind << ": RMSE " << fmt(f.loo.rmse)
       << ", Q2 " << fmt(f.loo.q2, 3) << ", " << fmt(100 * f.loo.coverage95, 3) << "% within 95% bands";
    if (f.kind == "gp") os << "; nugget sd " << fmt(f.hyper.noise_sd) << ", signal sd " << fmt(f.hyper.signal_sd);
    os << "\n";
  }
  if (r.surrogates.size() >= 2)
    os << "  bed-to-bed correlation of " << r.surrogates[0].key << " and " << r.surrogates[1].key
       << " (LOO residuals): " << fmt(r.correlation.r, 3) << " [" << fmt(r.correlation.lo, 3) << ", "
       << fmt(r.correlation.hi, 3) << "], n = " << r.correlation.n
       << (in.correlation == CorrelationMode::runs ? " (used)" : " (not used)") << "\n";
  os << "Posterior (" << s.draws << " draws, " << in.mcmc.chains << " chains):\n";
  os << "  parameter      best (MAP)      median    95% interval                  width/prior  R-hat   ESS   \n";
  for (std::size_t j = 0; j < s.parameters.size(); ++j) {
    const auto& e = s.parameters[j];
    char line[400];
    std::snprintf(line, sizeof line, "  %-12s %12.5g %12.5g    [%11.5g, %11.5g]    %6.2f       %6.4f %6.0f  %s\n",
                  e.name.c_str(), e.map, e.median, e.lo95, e.hi95, e.width_ratio, e.rhat, e.ess,
                  e.identification.c_str());
    os << line;
  }
  if (s.parameters.size() >= 2) {
    os << "  correlations (prior scale):";
    for (std::size_t a = 0; a < s.parameters.size(); ++a)
      for (std::size_t b = 0; b < a; ++b)
        os << " " << s.parameters[b].name << "-" << s.parameters[a].name << " "
           << fmt(s.correlation(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)), 3);
    os << "\n";
  }
  os << "  at the best estimate:";
  for (std::size_t q = 0; q < in.measurements.size() && q < s.misfit.predicted.size(); ++q)
    os << " " << in.measurements[q].key << " " << fmt(s.misfit.predicted[q]) << " (measured "
       << fmt(in.measurements[q].value) << " ± " << fmt(in.measurements[q].sd) << ", "
       << fmt(s.misfit.z_measurement[q], 3) << " sd)";
  os << "\n";
  for (const auto& w : s.warnings) os << "  NOTE: " << w << "\n";
  if (r.truth.given) os << "  " << truth_text(in, r) << "\n";
  if (r.has_eq14) {
    os << "Eq. 14 surrogate on the same runs, for comparison:\n";
    for (const auto& e : r.eq14_summary.parameters)
      os << "  " << e.name << ": median " << fmt(e.median) << ", 95% [" << fmt(e.lo95) << ", " << fmt(e.hi95)
         << "], " << e.identification << "\n";
  }
  for (const auto& n : r.reuse_notes) os << "  " << n << "\n";
  for (const auto& n : r.notes) os << "  " << n << "\n";
  return os.str();
}

}  // namespace ft4dem::calibrate
