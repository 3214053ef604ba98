#include "doe/study.hpp"

#include <unistd.h>

#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/config.hpp"

namespace ft4dem::doe {

namespace fs = std::filesystem;

namespace {

bool is_identifier(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

/// One step of a key path: a table key or an array index.
struct PathStep {
  std::string key;
  long index = -1;
};

std::vector<PathStep> parse_path(const std::string& path) {
  std::vector<PathStep> steps;
  std::size_t i = 0;
  auto bad = [&] {
    throw InputError("key path \"" + path +
                     "\" is not valid: write table.key or array[index].key, e.g. "
                     "interactions[0].friction");
  };
  while (i < path.size()) {
    std::string key;
    while (i < path.size() && path[i] != '.' && path[i] != '[') key.push_back(path[i++]);
    if (!key.empty()) steps.push_back({key, -1});
    else if (i < path.size() && path[i] == '.') bad();
    while (i < path.size() && path[i] == '[') {
      const auto close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) bad();
      const std::string num = path.substr(i + 1, close - i - 1);
      for (char c : num)
        if (!std::isdigit(static_cast<unsigned char>(c))) bad();
      // stol would throw out_of_range past a long; no array of a configuration is that long.
      if (num.size() > 9)
        throw InputError("key path \"" + path + "\": index " + num +
                         " is too large (an array index of at most 9 digits)");
      steps.push_back({"", std::stol(num)});
      i = close + 1;
    }
    if (i < path.size()) {
      if (path[i] != '.') bad();
      ++i;
      if (i == path.size()) bad();
    }
  }
  if (steps.empty()) bad();
  return steps;
}

/// The node at `path`, nullptr when some step does not exist.
toml::node* node_at(toml::table& t, const std::string& path) {
  toml::node* cur = &t;
  for (const auto& s : parse_path(path)) {
    if (s.index < 0) {
      auto* tab = cur->as_table();
      if (!tab) return nullptr;
      cur = tab->get(s.key);
    } else {
      auto* arr = cur->as_array();
      if (!arr || static_cast<std::size_t>(s.index) >= arr->size()) return nullptr;
      cur = arr->get(static_cast<std::size_t>(s.index));
    }
    if (!cur) return nullptr;
  }
  return cur;
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

double parse_double(const std::string& s, const std::string& where) {
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw InputError(where + ": \"" + s + "\" is not a number");
  return v;
}

long parse_long(const std::string& s, const std::string& where) {
  long v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw InputError(where + ": \"" + s + "\" is not an integer");
  return v;
}

bool close_to(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max(std::fabs(a), std::fabs(b)); }

}  // namespace

double Factor::center() const {
  return scale == Scale::log ? std::sqrt(low * high) : 0.5 * (low + high);
}

double Factor::natural(double coded) const {
  if (coded == -1.0) return low;
  if (coded == 1.0) return high;
  if (coded == 0.0) return center();
  if (scale == Scale::log)
    return std::exp(0.5 * (std::log(low) + std::log(high)) + 0.5 * coded * std::log(high / low));
  return center() + 0.5 * coded * (high - low);
}

std::vector<std::string> Study::names() const {
  std::vector<std::string> out;
  for (const auto& f : factors) out.push_back(f.name);
  return out;
}

std::vector<DesignPoint> Study::points() const {
  std::vector<DesignPoint> out;
  const auto runs = design.coded();
  const std::size_t k = factors.size();
  for (const auto& run : runs) {
    DesignPoint p;
    p.id = static_cast<int>(out.size()) + 1;
    p.coded = run;
    for (std::size_t i = 0; i < k; ++i) p.natural.push_back(factors[i].natural(run[i]));
    p.seed = seed;
    out.push_back(std::move(p));
  }
  for (int c = 0; c < center_points; ++c) {
    DesignPoint p;
    p.id = static_cast<int>(out.size()) + 1;
    p.coded.assign(k, 0);
    for (std::size_t i = 0; i < k; ++i) p.natural.push_back(factors[i].center());
    p.seed = center_seeds_differ ? seed + c : seed;
    p.center = true;
    out.push_back(std::move(p));
  }
  return out;
}

std::string Study::describe() const {
  std::ostringstream os;
  os << "Study " << file << ": " << design.name() << " + " << center_points << " centre point"
     << (center_points == 1 ? "" : "s");
  if (center_points > 1) os << " (" << (center_seeds_differ ? "different seeds" : "one seed") << ")";
  os << " = " << design.runs() + center_points << " points; base " << base << "\n";
  os << design.describe(names());
  os << "Levels (low, centre, high):\n";
  for (std::size_t i = 0; i < factors.size(); ++i) {
    const auto& f = factors[i];
    os << "  " << factor_letter(static_cast<int>(i)) << " " << f.name << " [" << f.unit
       << "]: " << number_text(f.low) << ", " << number_text(f.center()) << ", "
       << number_text(f.high) << " (" << (f.scale == Scale::log ? "log" : "linear") << ") at "
       << f.key << "\n";
  }
  return os.str();
}

Factor read_factor(io::ConfigTable& ft, std::set<std::string>& names, std::set<std::string>& keys) {
  static const std::set<std::string> reserved = {"point", "seed", "center", "source_point",
                                                 "BFE", "SE", "bed_mass", "status", "error"};
  Factor f;
  f.name = ft.get_string("name");
  ft.require(is_identifier(f.name), "name",
             "a factor name is a column name: letters, digits and _, starting with a letter");
  ft.require(!reserved.count(f.name) && f.name.find("_coded") == std::string::npos, "name",
             "\"" + f.name + "\" is reserved for another column of design.csv/results.csv");
  ft.require(names.insert(f.name).second, "name", "two factors are named \"" + f.name + "\"");
  f.key = ft.get_string("key");
  parse_path(f.key);
  ft.require(keys.insert(f.key).second, "key", "two factors set \"" + f.key + "\"");
  ft.require(f.key != SEED_KEY, "key", "the bed seed is set by [design] seed, not a factor");
  f.low = ft.get_double("low");
  f.high = ft.get_double("high");
  ft.require(f.low < f.high, "high",
             "factor " + f.name + ": low (" + number_text(f.low) + ") must be less than high (" +
                 number_text(f.high) + ")");
  f.scale = ft.get_choice("scale", {"linear", "log"}, "linear") == "log" ? Scale::log
                                                                         : Scale::linear;
  ft.require(f.scale == Scale::linear || f.low > 0, "low",
             "factor " + f.name + ": a log scale needs positive levels (low = " +
                 number_text(f.low) + "); use scale = \"linear\" or positive levels");
  f.unit = ft.get_string("unit", "-");
  ft.require(!f.unit.empty() && f.unit.find_first_of(",\n") == std::string::npos, "unit",
             "a unit without commas, e.g. \"Pa\" or \"J/m3\"");
  ft.finish();
  return f;
}

Study read_study(const std::string& path) {
  const toml::table root_table = io::parse_toml_file(path);
  io::ConfigTable root(root_table, path, "");
  Study s;
  s.file = path;
  const std::string base = root.get_string("base");
  s.base = fs::path(base).is_absolute() ? base : (fs::path(path).parent_path() / base).string();
  root.get_string("description", "");

  auto factor_tables = root.tables("factors");
  if (factor_tables.empty())
    throw InputError(path + ": no factors: add [[factors]] tables with name, key, low, high");
  std::set<std::string> names, keys;
  for (auto& ft : factor_tables) s.factors.push_back(read_factor(ft, names, keys));
  const int k = static_cast<int>(s.factors.size());
  if (k > MAX_FACTORS)
    throw InputError(path + ": at most " + std::to_string(MAX_FACTORS) + " factors");

  auto d = root.table("design");
  const std::string type = d.get_choice("type", {"full", "fractional"}, "full");
  if (type == "full") {
    d.require(!d.has("fraction") && !d.has("generators"), d.has("fraction") ? "fraction" : "generators",
              "a full design has no fraction or generators: use type = \"fractional\"");
    try {
      s.design = FactorialDesign::full(k);
    } catch (const InputError& e) {
      throw InputError(d.where("type") + ": " + e.what());
    }
  } else {
    std::vector<Generator> gens;
    if (d.has("generators")) {
      for (const auto& g : d.get_strings("generators")) {
        try {
          gens.push_back(parse_generator(g, s.names()));
        } catch (const InputError& e) {
          throw InputError(d.where("generators") + ": " + e.what());
        }
      }
      d.require(!gens.empty(), "generators", "a fractional design needs at least one generator");
    }
    const long p = d.get_int("fraction", static_cast<long>(gens.size()));
    d.require(p >= 1, "fraction", "a fractional design has fraction p >= 1 (2^(k-p) runs)");
    d.require(gens.empty() || p == static_cast<long>(gens.size()), "fraction",
              "fraction = " + std::to_string(p) + " but " + std::to_string(gens.size()) +
                  " generators are given: one generator per halving");
    try {
      s.design = gens.empty() ? FactorialDesign::minimum_aberration(k, static_cast<int>(p))
                              : FactorialDesign::fractional(k, gens);
    } catch (const InputError& e) {
      throw InputError(d.where(gens.empty() ? "fraction" : "generators") + ": " + e.what());
    }
  }
  const long centers = d.get_int("center_points", 0);
  d.require(centers >= 0 && centers <= 1000, "center_points", "0 to 1000 centre points");
  s.center_points = static_cast<int>(centers);
  if (s.center_points >= 2) {
    d.require(d.has("center_seeds"), "center_seeds",
              "with several centre points choose their bed seeds: center_seeds = \"same\" "
              "(identical replicates, as in the paper) or \"different\" (pure error)");
  }
  s.center_seeds_differ =
      d.get_choice("center_seeds", {"same", "different"}, "same") == "different";
  s.seed = d.get_int("seed", 1);
  d.require(s.seed >= 0, "seed", "a non-negative integer");
  d.finish();
  root.finish();
  s.base_where = root.where("base");
  return s;
}

void set_number_at_path(toml::table& t, const std::string& path, double value) {
  toml::node* n = node_at(t, path);
  if (!n) throw InputError("key \"" + path + "\" is not in the configuration");
  if (!n->is_floating_point() && !n->is_integer())
    throw InputError("key \"" + path + "\" is not a number in the configuration");
  if (n->is_integer() && value == std::floor(value) && std::fabs(value) < 9e15)
    *n->as_integer() = static_cast<int64_t>(value);
  else if (n->is_integer())
    throw InputError("key \"" + path + "\" is an integer in the configuration; the value " +
                     number_text(value) + " is not: write it as a float (e.g. 1000.0)");
  else
    *n->as_floating_point() = value;
}

void set_integer_at_path(toml::table& t, const std::string& path, long value) {
  toml::node* n = node_at(t, path);
  if (!n) {
    // The seed key may be absent from its table: add it there.
    const auto dot = path.rfind('.');
    toml::node* parent = dot == std::string::npos ? &t : node_at(t, path.substr(0, dot));
    if (!parent || !parent->as_table())
      throw InputError("key \"" + path.substr(0, dot) + "\" is not a table in the configuration");
    parent->as_table()->insert_or_assign(path.substr(dot + 1), static_cast<int64_t>(value));
    return;
  }
  if (!n->is_integer()) throw InputError("key \"" + path + "\" is not an integer in the configuration");
  *n->as_integer() = value;
}

void check_base_exists(const Study& study) {
  if (!fs::exists(study.base))
    throw InputError(study.base_where + ": base configuration \"" + study.base +
                     "\" not found (the path is relative to the study file)");
}

void check_factor_keys(const toml::table& base, const Study& study) {
  toml::table copy = base;
  for (const auto& f : study.factors) {
    try {
      set_number_at_path(copy, f.key, f.low);
      if (f.low != std::floor(f.low) || f.high != std::floor(f.high) ||
          f.center() != std::floor(f.center()))
        set_number_at_path(copy, f.key, 0.5);  // a non-integer level needs a float key
    } catch (const InputError& e) {
      throw InputError(study.file + ": factor " + f.name + ": " + e.what() + " " + study.base +
                       " (check the key path, e.g. materials.particle.youngs_modulus)");
    }
  }
  try {
    set_integer_at_path(copy, SEED_KEY, study.seed);
  } catch (const InputError& e) {
    throw InputError(study.base + ": " + e.what() + ": the bed seed of each point is set at " +
                     SEED_KEY);
  }
}

toml::table point_config(const toml::table& base, const Study& study, const DesignPoint& point) {
  toml::table t = base;
  for (std::size_t i = 0; i < study.factors.size(); ++i)
    set_number_at_path(t, study.factors[i].key, point.natural[i]);
  set_integer_at_path(t, SEED_KEY, point.seed);
  // The point's configuration lives in points/NNN/: relative paths in the base (a blade STL, a
  // prepared bed) stay relative to the base's own folder.
  if (!t.contains("base_dir"))
    t.insert_or_assign("base_dir", fs::absolute(fs::path(study.base)).parent_path().string());
  return t;
}

std::string toml_text(const toml::table& t) {
  std::ostringstream os;
  os << t << "\n";
  return os.str();
}

std::string number_text(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string point_folder(int id, int n_points) {
  const int width = std::max(3, static_cast<int>(std::to_string(n_points).size()));
  std::string s = std::to_string(id);
  return std::string(static_cast<std::size_t>(std::max(0, width - static_cast<int>(s.size()))), '0') + s;
}

void write_file_atomic(const std::string& path, const std::string& text) {
  io::write_file_atomic(path, text);
}

DesignTable design_table(const Study& study, const std::vector<DesignPoint>& points) {
  DesignTable t;
  t.names = study.names();
  for (const auto& f : study.factors) t.units.push_back(f.unit);
  t.points = points;
  for (const auto& p : points)
    if (p.source) t.has_source = true;
  return t;
}

std::string design_csv(const DesignTable& table, const std::string& description) {
  std::ostringstream os;
  std::istringstream desc(description);
  for (std::string line; std::getline(desc, line);) os << "# " << line << "\n";
  os << "# units:";
  for (std::size_t i = 0; i < table.names.size(); ++i)
    os << (i ? ", " : " ") << table.names[i] << " " << table.units[i];
  os << "\npoint";
  for (const auto& n : table.names) os << "," << n << "_coded," << n;
  os << ",seed,center" << (table.has_source ? ",source_point" : "") << "\n";
  for (const auto& p : table.points) {
    os << p.id;
    for (std::size_t i = 0; i < table.names.size(); ++i)
      os << "," << p.coded[i] << "," << number_text(p.natural[i]);
    os << "," << p.seed << "," << (p.center ? 1 : 0);
    if (table.has_source) os << "," << p.source;
    os << "\n";
  }
  return os.str();
}

DesignTable read_design_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the design (run `ft4dem design` first?)");
  DesignTable t;
  std::string line;
  long lineno = 0;
  bool header = false;
  std::vector<std::string> unit_pairs;
  while (std::getline(in, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = path + ":" + std::to_string(lineno);
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (line.rfind("# units:", 0) == 0) unit_pairs = split(line.substr(8), ',');
      continue;
    }
    const auto cells = split(line, ',');
    if (!header) {
      header = true;
      std::size_t i = 0;
      if (cells.empty() || cells[i++] != "point")
        throw InputError(where + ": not a design.csv header (it starts with point)");
      while (i + 1 < cells.size() && cells[i] != "seed") {
        if (cells[i] != cells[i + 1] + "_coded")
          throw InputError(where + ": expected <factor>_coded,<factor> columns, found " +
                           cells[i] + "," + cells[i + 1]);
        t.names.push_back(cells[i + 1]);
        i += 2;
      }
      if (i + 1 >= cells.size() || cells[i] != "seed" || cells[i + 1] != "center")
        throw InputError(where + ": expected seed,center after the factor columns");
      t.has_source = i + 2 < cells.size() && cells[i + 2] == "source_point";
      continue;
    }
    const std::size_t k = t.names.size();
    const std::size_t expected = 1 + 2 * k + 2 + (t.has_source ? 1 : 0);
    if (cells.size() != expected)
      throw InputError(where + ": " + std::to_string(cells.size()) + " columns, the header has " +
                       std::to_string(expected));
    DesignPoint p;
    p.id = static_cast<int>(parse_long(cells[0], where));
    for (std::size_t i = 0; i < k; ++i) {
      p.coded.push_back(static_cast<int>(parse_long(cells[1 + 2 * i], where)));
      p.natural.push_back(parse_double(cells[2 + 2 * i], where));
    }
    p.seed = parse_long(cells[1 + 2 * k], where);
    p.center = parse_long(cells[2 + 2 * k], where) != 0;
    if (t.has_source) p.source = static_cast<int>(parse_long(cells[3 + 2 * k], where));
    t.points.push_back(std::move(p));
  }
  if (!header) throw InputError(path + ": empty design");
  t.units.assign(t.names.size(), "-");
  for (const auto& pair : unit_pairs) {
    std::istringstream ps(pair);
    std::string name, unit;
    ps >> name >> unit;
    for (std::size_t i = 0; i < t.names.size(); ++i)
      if (t.names[i] == name && !unit.empty()) t.units[i] = unit;
  }
  return t;
}

std::vector<DesignPoint> select_points(const Study& study, const DesignTable& source) {
  const std::string from = "the source design";
  if (source.names != study.names()) {
    std::string a, b;
    for (const auto& n : source.names) a += (a.empty() ? "" : ", ") + n;
    for (const auto& n : study.names()) b += (b.empty() ? "" : ", ") + n;
    throw InputError(from + " has factors (" + a + ") but the study has (" + b +
                     "): the same factors in the same order are needed");
  }
  std::vector<DesignPoint> factorial, centers;
  for (const auto& p : source.points) {
    for (std::size_t i = 0; i < study.factors.size(); ++i) {
      const double want = study.factors[i].natural(p.coded[i]);
      if (!close_to(p.natural[i], want))
        throw InputError(from + ", point " + std::to_string(p.id) + ": " + study.names()[i] +
                         " = " + number_text(p.natural[i]) + " but the study's level is " +
                         number_text(want) + ": the levels differ");
    }
    bool all_pm = true;
    for (int c : p.coded) all_pm = all_pm && (c == 1 || c == -1);
    if (p.center) centers.push_back(p);
    else if (all_pm && study.design.contains(p.coded)) factorial.push_back(p);
  }
  std::set<std::vector<int>> distinct;
  for (const auto& p : factorial) distinct.insert(p.coded);
  if (static_cast<int>(distinct.size()) != study.design.runs())
    throw InputError(from + " holds " + std::to_string(distinct.size()) + " of the " +
                     std::to_string(study.design.runs()) + " runs of " + study.design.name() +
                     " " + study.design.defining_relation_text() +
                     ": select from a design that contains them (the full 2^k)");
  if (static_cast<int>(factorial.size()) != study.design.runs())
    throw InputError(from + " repeats factorial runs: cannot choose one");
  if (static_cast<int>(centers.size()) < study.center_points)
    throw InputError(from + " has " + std::to_string(centers.size()) + " centre points; the study wants " +
                     std::to_string(study.center_points));
  std::vector<DesignPoint> out;
  for (auto p : factorial) out.push_back(p);
  for (int c = 0; c < study.center_points; ++c) out.push_back(centers[static_cast<std::size_t>(c)]);
  for (std::size_t i = 0; i < out.size(); ++i) {
    out[i].source = out[i].id;
    out[i].id = static_cast<int>(i) + 1;
  }
  return out;
}

}  // namespace ft4dem::doe
