#include "calibrate/input.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "io/config.hpp"

namespace ft4dem::calibrate {

namespace fs = std::filesystem;

namespace {

/// Parameters a Gaussian process over the unit cube can learn from a few dozen simulations.
constexpr int MAX_PARAMETERS = 8;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string allowed_keys() {
  std::string s;
  for (const auto& f : summary_fields()) s += (s.empty() ? "" : ", ") + std::string(f.key);
  return s;
}

}  // namespace

const std::vector<SummaryField>& summary_fields() {
  static const std::vector<SummaryField> fields = {
      {"BFE_J", "BFE", "J"},
      {"SE_J", "SE", "J"},
      {"BFE_mJ_per_g", "BFE", "mJ/g"},
      {"SE_mJ_per_g", "SE", "mJ/g"},
      // The split bed's height is fixed, so its mass and bulk density are one measurement.
      {"bed_mass_kg", "bulk density", "kg"},
      {"bulk_density_kg_per_m3", "bulk density", "kg/m3"},
      // The stability and variable flow rate programme's indices (docs/ft4.md). Its BFE, SE and
      // CBD are also the top-level BFE_J, SE_J, SE_mJ_per_g and bulk_density_kg_per_m3.
      {"programme.SI", "SI", "1", "SI"},
      {"programme.FRI", "FRI", "1", "FRI"},
      {"programme.BFE_J", "BFE", "J", "BFE"},
      {"programme.SE_J", "SE", "J", "SE"},
      {"programme.SE_mJ_per_g", "SE", "mJ/g", "SE"},
      {"programme.CBD_kg_per_m3", "bulk density", "kg/m3", "CBD"},
  };
  return fields;
}

const SummaryField* summary_field(const std::string& key) {
  for (const auto& f : summary_fields())
    if (key == f.key) return &f;
  return nullptr;
}

std::optional<double> summary_value(const nlohmann::json& summary, const std::string& key,
                                    std::string& why) {
  const nlohmann::json* at = &summary;
  std::size_t from = 0;
  for (std::size_t dot; (dot = key.find('.', from)) != std::string::npos; from = dot + 1) {
    const std::string part = key.substr(from, dot - from);
    if (!at->is_object() || !at->contains(part) || !(*at)[part].is_object()) {
      why = "has no \"" + key.substr(0, dot) + "\" object (\"" + key + "\" is in the summary of a " +
            "stability_vfr programme)";
      return std::nullopt;
    }
    at = &(*at)[part];
  }
  const std::string leaf = key.substr(from);
  if (!at->is_object() || !at->contains(leaf) || !(*at)[leaf].is_number()) {
    why = "has no number \"" + key + "\"";
    const SummaryField* f = summary_field(key);
    if (f && *f->programme_index && at->contains("not_formed") && (*at)["not_formed"].is_object() &&
        (*at)["not_formed"].contains(f->programme_index) &&
        (*at)["not_formed"][f->programme_index].is_string())
      why += ": the programme did not form " + std::string(f->programme_index) + ": " +
             (*at)["not_formed"][f->programme_index].get<std::string>();
    return std::nullopt;
  }
  const double v = (*at)[leaf].get<double>();
  if (!std::isfinite(v)) {
    why = "holds a non-finite \"" + key + "\"";
    return std::nullopt;
  }
  return v;
}

std::uint64_t fnv1a(const std::string& text, std::uint64_t h) {
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

CalibrationInput read_calibration(const std::string& path) {
  const toml::table root_table = io::parse_toml_file(path);
  io::ConfigTable root(root_table, path, "");
  CalibrationInput in;
  in.file = path;
  const fs::path folder = fs::path(path).parent_path();
  const std::string base = root.get_string("base");
  in.base = fs::path(base).is_absolute() ? base : (folder / base).string();
  in.base_where = root.where("base");
  in.description = root.get_string("description", "");

  auto parameter_tables = root.tables("parameters");
  if (parameter_tables.empty())
    throw InputError(path + ": no parameters: add [[parameters]] tables with name, key, low, high "
                     "(and scale = \"log\" for a log-uniform prior)");
  std::vector<doe::Factor> factors;
  std::set<std::string> names, keys;
  for (auto& t : parameter_tables) factors.push_back(doe::read_factor(t, names, keys));
  if (static_cast<int>(factors.size()) > MAX_PARAMETERS)
    throw InputError(path + ": " + std::to_string(factors.size()) + " parameters: at most " +
                     std::to_string(MAX_PARAMETERS) + " can be calibrated at once");
  in.space = ParameterSpace(factors);
  const int d = in.space.dims();

  auto measurement_tables = root.tables("measurements");
  if (measurement_tables.empty())
    throw InputError(path + ": no measurements: add [[measurements]] tables with key (a "
                     "summary.json field: " + allowed_keys() + "), value and sd");
  std::map<std::string, std::string> quantity_key;
  for (auto& t : measurement_tables) {
    Measurement m;
    m.key = t.get_string("key");
    m.where = t.where("key");
    const SummaryField* field = summary_field(m.key);
    t.require(field != nullptr, "key",
              "\"" + m.key + "\" is not a measurable summary.json field; allowed are " + allowed_keys());
    m.quantity = field->quantity;
    m.unit = field->unit;
    const auto seen = quantity_key.find(m.quantity);
    t.require(seen == quantity_key.end(), "key",
              seen == quantity_key.end()
                  ? std::string()
                  : "\"" + m.key + "\" and \"" + seen->second + "\" are the same measurement (" +
                        m.quantity + ") in other units: give it once");
    quantity_key[m.quantity] = m.key;
    m.value = t.get_double("value");
    m.sd = t.get_double("sd");
    t.require(m.sd > 0, "sd", "the measurement's standard deviation, > 0, in " + m.unit);
    m.discrepancy_sd = t.get_double("discrepancy_sd", 0.0);
    t.require(m.discrepancy_sd >= 0, "discrepancy_sd", "a standard deviation >= 0, in " + m.unit);
    t.finish();
    in.measurements.push_back(m);
  }

  auto s = root.optional_table("surrogate");
  if (s) {
    in.gp.kernel = s->get_choice("kernel", {"matern52", "sqexp"}, "matern52") == "sqexp"
                       ? Kernel::sqexp
                       : Kernel::matern52;
    in.gp.mean = s->get_choice("mean", {"constant", "linear"}, "constant") == "linear"
                     ? MeanFunction::linear
                     : MeanFunction::constant;
    in.gp.starts = static_cast<int>(s->get_int("starts", in.gp.starts));
    s->require(in.gp.starts >= 1 && in.gp.starts <= 100, "starts",
               "1 to 100 starts of the hyperparameter search");
    s->finish();
  }
  const int gp_minimum = (in.gp.mean == MeanFunction::constant ? 1 : 1 + d) + 2;

  auto b = root.table("budget");
  const long total = b.get_int("total");
  b.require(total >= 2 && total <= 100000, "total", "the simulations in all (reused ones included), 2 to 100000");
  const long initial = b.get_int("initial");
  b.require(initial >= gp_minimum, "initial",
            "the initial design needs at least " + std::to_string(gp_minimum) +
                " simulations for a Gaussian process with a " + mean_name(in.gp.mean) + " mean in " +
                std::to_string(d) + " parameter" + (d == 1 ? "" : "s") + " (5 per parameter is usual)");
  b.require(initial <= total, "total",
            "the budget (total = " + std::to_string(total) + ") is smaller than the initial design (initial = " +
                std::to_string(initial) + "): raise total or lower initial");
  in.budget.total = static_cast<int>(total);
  in.budget.initial = static_cast<int>(initial);
  if (b.has("batch")) {
    const long batch = b.get_int("batch");
    b.require(batch >= 1 && batch <= total, "batch", "simulations per sequential round, 1 to total");
    in.budget.batch = static_cast<int>(batch);
  }
  b.finish();

  auto ds = root.optional_table("design");
  if (ds) {
    in.initial_design = ds->get_choice("initial", {"sobol", "lhs"}, "sobol") == "lhs" ? InitialDesign::lhs
                                                                                     : InitialDesign::sobol;
    in.seed = ds->get_int("seed", 1);
    ds->require(in.seed >= 0, "seed", "a non-negative integer (the bed seed of point 1)");
    in.seeds_differ = ds->get_choice("seeds", {"different", "same"}, "different") == "different";
    if (ds->has("reuse")) {
      const std::string r = ds->get_string("reuse");
      in.reuse = fs::path(r).is_absolute() ? r : (folder / r).string();
      ds->require(fs::is_directory(in.reuse), "reuse",
                  "a study or calibration folder (with points/NNN/); \"" + in.reuse + "\" is not a folder");
    }
    ds->finish();
  }
  in.mcmc.seed = static_cast<std::uint64_t>(in.seed);

  auto lk = root.optional_table("likelihood");
  if (lk) {
    in.include_nugget = lk->get_choice("nugget", {"include", "exclude"}, "include") == "include";
    if (lk->has("correlation")) {
      const toml::node* node = root_table["likelihood"]["correlation"].node();
      if (node && node->is_string()) {
        const std::string c = lk->get_choice("correlation", {"runs", "none"}, "runs");
        in.correlation = c == "none" ? CorrelationMode::none : CorrelationMode::runs;
      } else {
        in.correlation_value = lk->get_double("correlation");
        lk->require(std::fabs(in.correlation_value) < 1.0, "correlation",
                    "\"runs\" (estimated from the simulations), \"none\", or a number between -1 and 1");
        in.correlation = CorrelationMode::fixed;
      }
    }
    lk->finish();
  }

  auto mc = root.optional_table("mcmc");
  if (mc) {
    in.mcmc.chains = static_cast<int>(mc->get_int("chains", 4));
    mc->require(in.mcmc.chains >= 4 && in.mcmc.chains <= 64, "chains",
                "4 to 64 chains (R-hat compares at least 4)");
    in.mcmc.warmup = static_cast<int>(mc->get_int("warmup", in.mcmc.warmup));
    mc->require(in.mcmc.warmup >= 200 && in.mcmc.warmup <= 1000000, "warmup", "200 to 1000000 iterations per chain");
    in.mcmc.samples = static_cast<int>(mc->get_int("samples", in.mcmc.samples));
    mc->require(in.mcmc.samples >= 200 && in.mcmc.samples <= 1000000, "samples", "200 to 1000000 draws per chain");
    in.mcmc.seed = static_cast<std::uint64_t>(mc->get_int("seed", in.seed));
    mc->finish();
  }

  auto st = root.optional_table("stop");
  if (st) {
    in.stop.interval_change = st->get_double("interval_change", in.stop.interval_change);
    st->require(in.stop.interval_change > 0 && in.stop.interval_change < 1, "interval_change",
                "a fraction of the prior width between 0 and 1 (0.05: stop when the 95% intervals move by "
                "less than 5% of the prior width)");
    in.stop.rounds = static_cast<int>(st->get_int("rounds", in.stop.rounds));
    st->require(in.stop.rounds >= 1 && in.stop.rounds <= 100, "rounds", "1 to 100 rounds in a row");
    st->finish();
  }
  auto tr = root.optional_table("truth");
  if (tr) {
    for (const auto& f : in.space.factors()) {
      const double v = tr->get_double(f.name);
      tr->require(v >= f.low && v <= f.high, f.name,
                  doe::number_text(v) + " is outside the box of parameter " + f.name + ": its known value lies in [" +
                      doe::number_text(f.low) + ", " + doe::number_text(f.high) + "]");
      in.truth.push_back(v);
    }
    tr->finish();
  }
  root.finish();

  if (!fs::exists(in.base))
    throw InputError(in.base_where + ": base configuration \"" + in.base +
                     "\" not found (the path is relative to the calibration file)");
  std::string sim = read_text(in.base);
  for (const auto& f : in.space.factors()) sim += "\n" + f.name + "=" + f.key;
  sim += "\nseed=" + std::to_string(in.seed) + (in.seeds_differ ? " different" : " same");
  in.simulation_hash = fnv1a(sim);
  toml::table plan = root_table;
  if (auto* bt = plan["budget"].as_table()) bt->erase("total");
  plan.erase("truth");  // a check of the result: it changes no round
  std::ostringstream os;
  os << plan;
  in.plan_hash = fnv1a(os.str());
  return in;
}

}  // namespace ft4dem::calibrate
