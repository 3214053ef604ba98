#include "io/particle_table.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/error.hpp"

namespace ft4dem::io {

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> split(const std::string& line, bool csv) {
  std::vector<std::string> out;
  if (csv) {
    std::string cell;
    std::istringstream is(line);
    while (std::getline(is, cell, ',')) out.push_back(trim(cell));
    if (!line.empty() && line.back() == ',') out.push_back("");
  } else {
    std::istringstream is(line);
    std::string cell;
    while (is >> cell) out.push_back(cell);
  }
  return out;
}

bool to_double(const std::string& s, double& v) {
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, v);
  return r.ec == std::errc() && r.ptr == e && b != e;
}

/// The columns of a table by name: required, optional groups, and (CSV only) nothing else.
struct Columns {
  std::map<std::string, int> index;
  int find(const std::string& name) const {
    const auto it = index.find(name);
    return it == index.end() ? -1 : it->second;
  }
};

const char* CSV_COLUMNS = "id, x, y, z, radius, vx, vy, vz, wx, wy, wz";

}  // namespace

std::string ParticleTable::where(std::size_t k) const {
  return source + ":" + std::to_string(k < line.size() ? line[k] : 0);
}

bool is_particle_table(const std::string& path) {
  if (path.size() >= 4 && path.compare(path.size() - 4, 4, ".csv") == 0) return true;
  std::ifstream f(path, std::ios::binary);
  std::string first;
  std::getline(f, first);
  return trim(first) == "ITEM: TIMESTEP";
}

ParticleTable read_particle_table(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open the particle table");
  std::stringstream s;
  s << f.rdbuf();
  const std::string text = s.str();
  const bool dump = text.rfind("ITEM: TIMESTEP", 0) == 0 ||
                    trim(text.substr(0, text.find('\n'))) == "ITEM: TIMESTEP";
  return parse_particle_table(text, path, dump);
}

ParticleTable parse_particle_table(const std::string& text, const std::string& source,
                                   bool dump) {
  ParticleTable t;
  t.source = source;
  t.format = dump ? "liggghts-dump" : "csv";
  std::vector<std::string> lines;
  {
    std::istringstream is(text);
    std::string l;
    while (std::getline(is, l)) lines.push_back(l);
  }
  auto at = [&](std::size_t k) { return source + ":" + std::to_string(k + 1); };

  // Find the header and the data lines.
  std::size_t header = lines.size(), first = 0, last = 0;  // data lines [first, last)
  if (dump) {
    // The last snapshot: ITEM: TIMESTEP / n / ITEM: NUMBER OF ATOMS / N / ITEM: BOX BOUNDS ...
    // (3 lines) / ITEM: ATOMS columns / N lines.
    std::size_t snap = lines.size();
    for (std::size_t k = 0; k < lines.size(); ++k)
      if (trim(lines[k]) == "ITEM: TIMESTEP") snap = k;
    std::size_t k = snap;
    auto expect_item = [&](const std::string& item) {
      if (k >= lines.size() || trim(lines[k]).rfind(item, 0) != 0)
        throw InputError(at(std::min(k, lines.size() ? lines.size() - 1 : 0)) +
                         ": expected \"" + item + "\" (a LIGGGHTS text dump: ITEM: TIMESTEP, "
                         "ITEM: NUMBER OF ATOMS, ITEM: BOX BOUNDS, ITEM: ATOMS)");
    };
    auto integer = [&](const char* what) {
      double v = 0;
      // At most 2^53: every whole number up to it is exact in a double and fits in a long.
      if (k >= lines.size() || !to_double(trim(lines[k]), v) || v < 0 || v != std::floor(v) ||
          v > 9007199254740992.0)
        throw InputError(at(std::min(k, lines.size() - 1)) + ": " + what +
                         " must be a whole number from 0 to 2^53");
      return static_cast<long>(v);
    };
    expect_item("ITEM: TIMESTEP");
    ++k;
    t.timestep = integer("the timestep");
    ++k;
    expect_item("ITEM: NUMBER OF ATOMS");
    ++k;
    const long n = integer("the number of atoms");
    ++k;
    expect_item("ITEM: BOX BOUNDS");
    k += 4;
    expect_item("ITEM: ATOMS");
    header = k;
    first = k + 1;
    last = first + static_cast<std::size_t>(n);
    if (last > lines.size())
      throw InputError(source + ": the snapshot at timestep " + std::to_string(t.timestep) +
                       " announces " + std::to_string(n) + " atoms but has " +
                       std::to_string(lines.size() - first) + " lines of them");
  } else {
    for (std::size_t k = 0; k < lines.size(); ++k) {
      const std::string l = trim(lines[k]);
      if (l.empty() || l[0] == '#') continue;
      header = k;
      break;
    }
    if (header == lines.size())
      throw InputError(source + ": no header line (expected columns " + CSV_COLUMNS + ")");
    first = header + 1;
    last = lines.size();
  }

  // Columns by name.
  Columns cols;
  {
    std::string h = trim(lines[header]);
    if (dump) h = trim(h.substr(std::string("ITEM: ATOMS").size()));
    const std::vector<std::string> names = split(h, !dump);
    const std::set<std::string> csv_allowed = {"id", "x", "y", "z", "radius", "vx", "vy",
                                               "vz", "wx", "wy", "wz"};
    for (std::size_t c = 0; c < names.size(); ++c) {
      if (!dump && !csv_allowed.count(names[c]))
        throw InputError(at(header) + ": unknown column \"" + names[c] + "\" (allowed: " +
                         CSV_COLUMNS + ")");
      if (!cols.index.emplace(names[c], static_cast<int>(c)).second)
        throw InputError(at(header) + ": column \"" + names[c] + "\" appears twice");
    }
    for (const char* req : {"x", "y", "z", "radius"})
      if (cols.find(req) < 0)
        throw InputError(at(header) + ": missing column \"" + req + "\" (required: x, y, z, "
                         "radius in m" +
                         (dump ? "; a LIGGGHTS dump needs `dump custom ... id type x y z radius`)"
                               : ")"));
  }
  const std::string wn = dump ? "omega" : "w";
  auto group = [&](const std::string& a, const std::string& b, const std::string& c,
                   const char* what) {
    const int n = (cols.find(a) >= 0) + (cols.find(b) >= 0) + (cols.find(c) >= 0);
    if (n != 0 && n != 3)
      throw InputError(at(header) + ": give all of " + a + ", " + b + ", " + c + " (" + what +
                       ") or none");
    return n == 3;
  };
  t.has_velocity = group("vx", "vy", "vz", "velocity, m/s");
  t.has_angular_velocity = dump ? group("omegax", "omegay", "omegaz", "angular velocity, rad/s")
                                : group("wx", "wy", "wz", "angular velocity, rad/s");
  t.has_id = cols.find("id") >= 0;
  const std::size_t ncols = cols.index.size();

  std::set<long> ids;
  for (std::size_t k = first; k < last; ++k) {
    const std::string l = trim(lines[k]);
    if (!dump && (l.empty() || l[0] == '#')) continue;
    const std::vector<std::string> cells = split(l, !dump);
    if (dump && cells.size() < ncols)
      throw InputError(at(k) + ": " + std::to_string(cells.size()) + " values; the ITEM: ATOMS "
                       "line names " + std::to_string(ncols) + " columns");
    if (!dump && cells.size() != ncols)
      throw InputError(at(k) + ": " + std::to_string(cells.size()) + " values; the header has " +
                       std::to_string(ncols) + " columns");
    auto num = [&](const std::string& name) {
      const int c = cols.find(name);
      double v = 0.0;
      if (!to_double(cells[static_cast<std::size_t>(c)], v))
        throw InputError(at(k) + ": column \"" + name + "\": \"" + cells[static_cast<std::size_t>(c)] +
                         "\" is not a number");
      if (!std::isfinite(v))
        throw InputError(at(k) + ": column \"" + name + "\": " + cells[static_cast<std::size_t>(c)] +
                         " is not finite");
      return v;
    };
    const Vec3 x{num("x"), num("y"), num("z")};
    const double r = num("radius");
    if (!(r > 0.0)) throw InputError(at(k) + ": column \"radius\": must be > 0 m");
    long id = static_cast<long>(t.x.size());
    if (t.has_id) {
      const double d = num("id");
      if (d < 0 || d != std::floor(d) || d > 9.0e15)
        throw InputError(at(k) + ": column \"id\": must be a whole number >= 0");
      id = static_cast<long>(d);
      if (!ids.insert(id).second)
        throw InputError(at(k) + ": column \"id\": " + std::to_string(id) + " appears twice");
    }
    t.id.push_back(id);
    t.x.push_back(x);
    t.radius.push_back(r);
    t.v.push_back(t.has_velocity ? Vec3{num("vx"), num("vy"), num("vz")} : Vec3{});
    t.w.push_back(t.has_angular_velocity
                      ? Vec3{num(wn + "x"), num(wn + "y"), num(wn + "z")}
                      : Vec3{});
    t.line.push_back(static_cast<long>(k + 1));
  }
  if (t.size() == 0) throw InputError(source + ": the particle table has no particles");
  return t;
}

std::string particle_table_csv(const ParticleTable& t) {
  std::string out =
      "# ft4dem bed: one sphere a row. units: x y z radius m; vx vy vz m/s; wx wy wz rad/s. "
      "Numbers are exact (shortest round-trip form). No contact history.\n"
      "id,x,y,z,radius,vx,vy,vz,wx,wy,wz\n";
  char buf[32];
  auto add = [&](double v, char sep) {
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, r.ptr);
    out.push_back(sep);
  };
  for (std::size_t k = 0; k < t.size(); ++k) {
    out.append(std::to_string(t.id[k])).push_back(',');
    add(t.x[k].x, ',');
    add(t.x[k].y, ',');
    add(t.x[k].z, ',');
    add(t.radius[k], ',');
    add(t.v[k].x, ',');
    add(t.v[k].y, ',');
    add(t.v[k].z, ',');
    add(t.w[k].x, ',');
    add(t.w[k].y, ',');
    add(t.w[k].z, '\n');
  }
  return out;
}

}  // namespace ft4dem::io
