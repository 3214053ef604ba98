#include "ft4/blade.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "core/error.hpp"

namespace ft4dem::ft4 {

using dem::TriangleMesh;

namespace {

constexpr double DEG = std::numbers::pi / 180.0;

void require(bool ok, const std::string& what) {
  if (!ok) throw InputError("blade: " + what);
}

/// Flips every triangle of the shell that starts at `first` if its volume is negative, so that
/// normals point outwards whatever order the generator walked the surface in.
void orient_outward(TriangleMesh& m, std::size_t first) {
  double v6 = 0.0;
  for (std::size_t t = first; t < m.size(); ++t) {
    const int ti = static_cast<int>(t);
    v6 += dot(m.vertex(ti, 0), cross(m.vertex(ti, 1), m.vertex(ti, 2)));
  }
  if (v6 < 0.0)
    for (std::size_t t = first; t < m.size(); ++t) std::swap(m.triangles[t][1], m.triangles[t][2]);
}

/// Closes the ring of vertices ring[0..n) with a fan about a new centre vertex.
void cap(TriangleMesh& m, const std::vector<int>& ring, bool reverse) {
  Vec3 c{};
  for (int v : ring) c += m.vertices[v];
  c = c / static_cast<double>(ring.size());
  const int ci = static_cast<int>(m.vertices.size());
  m.vertices.push_back(c);
  const std::size_t n = ring.size();
  for (std::size_t i = 0; i < n; ++i) {
    const int a = ring[i], b = ring[(i + 1) % n];
    if (reverse) m.triangles.push_back({ci, b, a});
    else m.triangles.push_back({ci, a, b});
  }
}

/// Joins two rings of equal size with quads split into two triangles.
void loft(TriangleMesh& m, const std::vector<int>& r0, const std::vector<int>& r1) {
  const std::size_t n = r0.size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    m.triangles.push_back({r0[i], r0[j], r1[j]});
    m.triangles.push_back({r0[i], r1[j], r1[i]});
  }
}

/// A closed cylinder about the z axis.
void add_cylinder(TriangleMesh& m, double radius, double z0, double z1, int segments) {
  const std::size_t first = m.size();
  std::vector<int> lo, hi;
  for (int k = 0; k < segments; ++k) {
    const double a = 2.0 * std::numbers::pi * k / segments;
    lo.push_back(static_cast<int>(m.vertices.size()));
    m.vertices.push_back({radius * std::cos(a), radius * std::sin(a), z0});
    hi.push_back(static_cast<int>(m.vertices.size()));
    m.vertices.push_back({radius * std::cos(a), radius * std::sin(a), z1});
  }
  loft(m, lo, hi);
  cap(m, lo, true);
  cap(m, hi, false);
  orient_outward(m, first);
}

/// Monotone piecewise-cubic interpolation (Fritsch-Carlson) through (x[i], y[i]).
double pchip(const std::vector<std::array<double, 2>>& pts, double x) {
  const std::size_t n = pts.size();
  if (n == 1 || x <= pts.front()[0]) return pts.front()[1];
  if (x >= pts.back()[0]) return pts.back()[1];
  std::vector<double> h(n - 1), d(n - 1), m(n);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = pts[i + 1][0] - pts[i][0];
    d[i] = (pts[i + 1][1] - pts[i][1]) / h[i];
  }
  m[0] = d[0];
  m[n - 1] = d[n - 2];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    if (d[i - 1] * d[i] <= 0.0) {
      m[i] = 0.0;
    } else {
      const double w1 = 2.0 * h[i] + h[i - 1], w2 = h[i] + 2.0 * h[i - 1];
      m[i] = (w1 + w2) / (w1 / d[i - 1] + w2 / d[i]);
    }
  }
  std::size_t i = 0;
  while (x > pts[i + 1][0]) ++i;
  const double t = (x - pts[i][0]) / h[i];
  const double t2 = t * t, t3 = t2 * t;
  return (2 * t3 - 3 * t2 + 1) * pts[i][1] + (t3 - 2 * t2 + t) * h[i] * m[i] +
         (-2 * t3 + 3 * t2) * pts[i + 1][1] + (t3 - t2) * h[i] * m[i + 1];
}

void validate(const BladeParams& p) {
  const double R = 0.5 * p.diameter;
  require(p.diameter > 0.0 && std::isfinite(p.diameter), "diameter must be > 0");
  require(p.thickness > 0.0 && p.thickness < 0.2 * p.diameter, "thickness must be > 0 and small against the diameter");
  require(p.chord_min > 0.0 && p.chord_tip > 0.0, "chord_min and chord_tip must be > 0");
  require(p.chord_min_radius >= 0.0 && p.chord_min_radius < R, "chord_min_radius must lie in [0, diameter/2)");
  require(!p.pitch_table_deg.empty(), "pitch_table_deg needs at least one {radius, pitch} entry");
  for (std::size_t i = 0; i < p.pitch_table_deg.size(); ++i) {
    require(std::abs(p.pitch_table_deg[i][1]) < 89.0, "pitch must stay within +-89 degrees");
    if (i > 0) require(p.pitch_table_deg[i][0] > p.pitch_table_deg[i - 1][0], "pitch_table_deg radii must increase");
  }
  require(p.shaft_diameter > 0.0 && p.shaft_diameter < p.diameter, "shaft_diameter must be in (0, diameter)");
  require(p.shaft_top > p.shaft_bottom, "shaft_top must be above shaft_bottom");
  require(p.hub_diameter == 0.0 || (p.hub_diameter < p.diameter && p.hub_top > p.hub_bottom),
          "hub_diameter must be 0 or less than the diameter, with hub_top above hub_bottom");
  require(p.radial_stations >= 2 && p.radial_stations <= 10000, "radial_stations must be in [2, 10000]");
  require(p.chord_points >= 1 && p.chord_points <= 1000, "chord_points must be in [1, 1000]");
  require(p.circle_segments >= 6 && p.circle_segments <= 10000, "circle_segments must be in [6, 10000]");
}

/// Unit vector along the long axis and the anticlockwise tangent there.
std::pair<Vec3, Vec3> axis_frame(const TriangleMesh& mesh) {
  const double phi = blade_axis_angle(mesh);
  const Vec3 d{std::cos(phi), std::sin(phi), 0.0};
  return {d, cross(Vec3{0, 0, 1}, d)};
}

}  // namespace

BladeParams BladeParams::fine() {
  BladeParams p;
  p.radial_stations = 80;
  p.chord_points = 13;
  p.circle_segments = 64;
  return p;
}

double BladeParams::chord_at(double r) const {
  const double R = 0.5 * diameter;
  const double s = (r - chord_min_radius) / (R - chord_min_radius);
  return chord_min + (chord_tip - chord_min) * s * s;
}

double BladeParams::pitch_at(double r) const { return pchip(pitch_table_deg, r) * DEG; }

TriangleMesh make_blade(const BladeParams& p) {
  validate(p);
  TriangleMesh m;
  const double R = 0.5 * p.diameter;
  // The twisted plate runs from tip to tip through the axis, sampled at planes x = const. The
  // -x arm is the +x arm turned half a turn about z, which is the same section with the pitch
  // negated: pitch(x) = sign(x) pitch(|x|). The pitch is 0 at the hub, so the plate is smooth
  // through the axis.
  const int n_st = 2 * p.radial_stations;
  const int nc = p.chord_points;
  std::vector<std::vector<int>> rings;
  for (int k = 0; k <= n_st; ++k) {
    const double x = -R + 2.0 * R * k / n_st;
    const double r = std::abs(x);
    const double th = (x < 0.0 ? -1.0 : 1.0) * p.pitch_at(r);
    const double c = p.chord_at(r);
    const Vec3 u{0.0, std::cos(th), std::sin(th)};   // chord direction, rising towards +y at +x
    const Vec3 n{0.0, -std::sin(th), std::cos(th)};  // upper face normal
    std::vector<int> ring;
    for (int side = 0; side < 2; ++side) {
      const double b = side == 0 ? 0.5 * p.thickness : -0.5 * p.thickness;
      for (int j = 0; j <= nc; ++j) {
        const int jj = side == 0 ? j : nc - j;
        const double a = -0.5 * c + c * jj / nc;
        ring.push_back(static_cast<int>(m.vertices.size()));
        m.vertices.push_back(Vec3{x, 0.0, 0.0} + u * a + n * b);
      }
    }
    rings.push_back(std::move(ring));
  }
  for (int k = 0; k < n_st; ++k) loft(m, rings[k], rings[k + 1]);
  cap(m, rings.front(), true);
  cap(m, rings.back(), false);
  orient_outward(m, 0);
  if (p.hub_diameter > 0.0) add_cylinder(m, 0.5 * p.hub_diameter, p.hub_bottom, p.hub_top, p.circle_segments);
  add_cylinder(m, 0.5 * p.shaft_diameter, p.shaft_bottom, p.shaft_top, p.circle_segments);
  return m;
}

double blade_axis_angle(const TriangleMesh& mesh) {
  double sxx = 0.0, syy = 0.0, sxy = 0.0;
  for (std::size_t t = 0; t < mesh.size(); ++t) {
    const int ti = static_cast<int>(t);
    const Vec3 a = mesh.vertex(ti, 0), b = mesh.vertex(ti, 1), c = mesh.vertex(ti, 2);
    const double area = 0.5 * norm(cross(b - a, c - a));
    // Exact second moments of the triangle: area/12 * (sum v v^T + (sum v)(sum v)^T).
    const Vec3 s = a + b + c;
    sxx += area / 12.0 * (a.x * a.x + b.x * b.x + c.x * c.x + s.x * s.x);
    syy += area / 12.0 * (a.y * a.y + b.y * b.y + c.y * c.y + s.y * s.y);
    sxy += area / 12.0 * (a.x * a.y + b.x * b.y + c.x * c.y + s.x * s.y);
  }
  double phi = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  if (phi >= 0.5 * std::numbers::pi) phi -= std::numbers::pi;
  return phi;
}

double blade_span(const TriangleMesh& mesh) {
  const auto [d, t] = axis_frame(mesh);
  double lo = 0.0, hi = 0.0;
  for (const Vec3& v : mesh.vertices) {
    lo = std::min(lo, dot(v, d));
    hi = std::max(hi, dot(v, d));
  }
  return hi - lo;
}

BladeSection measure_section(const TriangleMesh& mesh, double s) {
  auto [d, tdir] = axis_frame(mesh);
  if (s < 0.0) {  // the other arm: look along -d, so that t is again the anticlockwise direction
    d = -d;
    tdir = -tdir;
    s = -s;
  }
  struct Seg { double t0, z0, t1, z1; };
  std::vector<Seg> segs;
  for (std::size_t ti = 0; ti < mesh.size(); ++ti) {
    const int tr = static_cast<int>(ti);
    double f[3];
    for (int k = 0; k < 3; ++k) f[k] = dot(mesh.vertex(tr, k), d) - s;
    Vec3 pts[2];
    int np = 0;
    for (int k = 0; k < 3 && np < 2; ++k) {
      const int l = (k + 1) % 3;
      if ((f[k] < 0.0) != (f[l] < 0.0)) {
        const double w = f[k] / (f[k] - f[l]);
        pts[np++] = mesh.vertex(tr, k) + (mesh.vertex(tr, l) - mesh.vertex(tr, k)) * w;
      }
    }
    if (np == 2) segs.push_back({dot(pts[0], tdir), pts[0].z, dot(pts[1], tdir), pts[1].z});
  }
  BladeSection out;
  out.segments = static_cast<int>(segs.size());
  if (segs.empty()) return out;
  // Second moments of the cut outline (its perimeter), exact for straight segments.
  double L = 0.0, mt = 0.0, mz = 0.0;
  for (const Seg& g : segs) {
    const double len = std::hypot(g.t1 - g.t0, g.z1 - g.z0);
    L += len;
    mt += len * 0.5 * (g.t0 + g.t1);
    mz += len * 0.5 * (g.z0 + g.z1);
  }
  if (!(L > 0.0)) return out;
  mt /= L;
  mz /= L;
  double stt = 0.0, szz = 0.0, stz = 0.0;
  for (const Seg& g : segs) {
    const double len = std::hypot(g.t1 - g.t0, g.z1 - g.z0);
    const double a0 = g.t0 - mt, b0 = g.z0 - mz, a1 = g.t1 - mt, b1 = g.z1 - mz;
    stt += len / 3.0 * (a0 * a0 + a0 * a1 + a1 * a1);
    szz += len / 3.0 * (b0 * b0 + b0 * b1 + b1 * b1);
    stz += len / 6.0 * (2 * a0 * b0 + a0 * b1 + a1 * b0 + 2 * a1 * b1);
  }
  const double ang = 0.5 * std::atan2(2.0 * stz, stt - szz);
  const double ca = std::cos(ang), sa = std::sin(ang);
  double umin = 1e300, umax = -1e300, wmin = 1e300, wmax = -1e300, zmin = 1e300, zmax = -1e300;
  for (const Seg& g : segs)
    for (int e = 0; e < 2; ++e) {
      const double tt = (e == 0 ? g.t0 : g.t1) - mt, zz = (e == 0 ? g.z0 : g.z1);
      const double u = tt * ca + (zz - mz) * sa, w = -tt * sa + (zz - mz) * ca;
      umin = std::min(umin, u);
      umax = std::max(umax, u);
      wmin = std::min(wmin, w);
      wmax = std::max(wmax, w);
      zmin = std::min(zmin, zz);
      zmax = std::max(zmax, zz);
    }
  out.pitch = ang;
  out.chord = umax - umin;
  out.thickness = wmax - wmin;
  out.axial_extent = zmax - zmin;
  out.center_z = mz;
  return out;
}

double tip_axial_extent(const TriangleMesh& mesh, double band) {
  const auto [d, t] = axis_frame(mesh);
  double lo = 1e300, hi = -1e300;
  for (const Vec3& v : mesh.vertices) {
    lo = std::min(lo, dot(v, d));
    hi = std::max(hi, dot(v, d));
  }
  double sum = 0.0;
  for (int arm = 0; arm < 2; ++arm) {
    double zmin = 1e300, zmax = -1e300;
    for (const Vec3& v : mesh.vertices) {
      const double s = dot(v, d);
      if (arm == 0 ? s >= hi - band : s <= lo + band) {
        zmin = std::min(zmin, v.z);
        zmax = std::max(zmax, v.z);
      }
    }
    sum += zmax - zmin;
  }
  return 0.5 * sum;
}

namespace {
/// Winding number of the mesh about p from the signed crossings of a horizontal ray
/// (Moller-Trumbore) with the listed triangles (those spanning p's height): an exit through an
/// outward face counts +1, an entry -1, so overlapping closed shells (the plate through the
/// hub) still read inside. True when inside.
bool inside(const TriangleMesh& mesh, const std::vector<int>& tris, const Vec3& p) {
  // A direction off the generator's planes of symmetry.
  const Vec3 dir = normalized(Vec3{0.8191, 0.5736, 0.0});
  int crossings = 0;
  for (int tr : tris) {
    const Vec3 a = mesh.vertex(tr, 0);
    const Vec3 e1 = mesh.vertex(tr, 1) - a, e2 = mesh.vertex(tr, 2) - a;
    const Vec3 h = cross(dir, e2);
    const double det = dot(e1, h);
    if (std::abs(det) < 1e-300) continue;
    const Vec3 s = p - a;
    const double u = dot(s, h) / det;
    if (u < 0.0 || u > 1.0) continue;
    const Vec3 q = cross(s, e1);
    const double v = dot(dir, q) / det;
    if (v < 0.0 || u + v > 1.0) continue;
    if (dot(e2, q) / det > 0.0) crossings += det < 0.0 ? 1 : -1;  // det < 0: leaving the shell
  }
  return crossings > 0;
}

struct Raster {
  double r_lo, r_hi, z_lo, z_hi, cell;
  int nr, nz;
  std::vector<char> occ;
  void mark(const Vec3& v) {
    const double r = std::hypot(v.x, v.y);
    const int i = static_cast<int>(std::floor((r - r_lo) / cell));
    const int k = static_cast<int>(std::floor((v.z - z_lo) / cell));
    if (i >= 0 && i < nr && k >= 0 && k < nz) occ[static_cast<std::size_t>(k) * nr + i] = 1;
  }
  /// Marks the image of triangle abc, split until its edges allow a modest sample grid, and
  /// skipping the parts outside the raster (a 100 mm shaft triangle costs only its band).
  void sample(const Vec3& a, const Vec3& b, const Vec3& c, int depth) {
    const double zmin = std::min({a.z, b.z, c.z}), zmax = std::max({a.z, b.z, c.z});
    if (zmax < z_lo - cell || zmin > z_hi + cell) return;
    const double edge = std::max({norm(b - a), norm(c - b), norm(a - c)});
    const double step = 0.5 * cell;
    if (edge > 64.0 * step && depth < 40) {
      const Vec3 ab = (a + b) * 0.5, bc = (b + c) * 0.5, ca = (c + a) * 0.5;
      sample(a, ab, ca, depth + 1);
      sample(ab, b, bc, depth + 1);
      sample(ca, bc, c, depth + 1);
      sample(ab, bc, ca, depth + 1);
      return;
    }
    const int n = std::max(1, static_cast<int>(std::ceil(edge / step)));
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j <= n - i; ++j) mark(a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n));
  }
};
}  // namespace

double swept_volume(const TriangleMesh& mesh, double r_lo, double r_hi, double z_lo, double z_hi,
                    double cell) {
  require(cell > 0.0 && r_hi > r_lo && z_hi > z_lo && r_lo >= 0.0, "swept_volume: bad raster");
  Raster ras{r_lo, r_hi, z_lo, z_hi, cell, static_cast<int>(std::ceil((r_hi - r_lo) / cell)),
             static_cast<int>(std::ceil((z_hi - z_lo) / cell)), {}};
  require(static_cast<double>(ras.nr) * ras.nz < 1e9, "swept_volume: raster too fine");
  const int nr = ras.nr, nz = ras.nz;
  ras.occ.assign(static_cast<std::size_t>(nr) * nz, 0);
  // The image of the surface: samples no further apart than half a cell (r and z are
  // 1-Lipschitz in the position, so the marked cells of each triangle are connected).
  for (std::size_t ti = 0; ti < mesh.size(); ++ti) {
    const int tr = static_cast<int>(ti);
    ras.sample(mesh.vertex(tr, 0), mesh.vertex(tr, 1), mesh.vertex(tr, 2), 0);
  }
  // Circles that lie wholly inside the solid touch no surface: fill each unmarked run of a row
  // that a winding-number test at the row's height finds inside.
  std::vector<int> row_tris;
  for (int k = 0; k < nz; ++k) {
    const double z = z_lo + (k + 0.5) * cell;
    char* row = &ras.occ[static_cast<std::size_t>(k) * nr];
    row_tris.clear();
    int i = 0;
    while (i < nr) {
      if (row[i]) {
        ++i;
        continue;
      }
      int j = i;
      while (j < nr && !row[j]) ++j;
      if (row_tris.empty())
        for (std::size_t ti = 0; ti < mesh.size(); ++ti) {
          const int tr = static_cast<int>(ti);
          const double zmin = std::min({mesh.vertex(tr, 0).z, mesh.vertex(tr, 1).z, mesh.vertex(tr, 2).z});
          const double zmax = std::max({mesh.vertex(tr, 0).z, mesh.vertex(tr, 1).z, mesh.vertex(tr, 2).z});
          if (zmin <= z && zmax >= z) row_tris.push_back(tr);
        }
      const double r = r_lo + (0.5 * (i + j)) * cell;
      const double psi = 0.7071;  // any angle: the whole circle is either in or out
      if (!row_tris.empty() && inside(mesh, row_tris, Vec3{r * std::cos(psi), r * std::sin(psi), z}))
        for (int m = i; m < j; ++m) row[m] = 2;
      i = j;
    }
  }
  double vol = 0.0;
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nr; ++i)
      if (ras.occ[static_cast<std::size_t>(k) * nr + i]) {
        const double r0 = r_lo + i * cell, r1 = std::min(r_hi, r0 + cell);
        const double z0 = z_lo + k * cell, z1 = std::min(z_hi, z0 + cell);
        vol += std::numbers::pi * (r1 * r1 - r0 * r0) * (z1 - z0);
      }
  return vol;
}

}  // namespace ft4dem::ft4
