#pragma once
/// Particle state as structure-of-arrays; indices are plain integers. `id` is the stable
/// identity written to output (indices change when particles are removed).
#include <cmath>
#include <vector>

#include "core/vec3.hpp"

namespace ft4dem::dem {

struct Particles {
  std::vector<long> id;
  std::vector<int> material;
  std::vector<double> radius;       ///< m
  std::vector<double> mass;         ///< kg
  std::vector<double> inertia;      ///< 2/5 m R^2, kg m2
  std::vector<Vec3> x, v, w;        ///< position m, velocity m/s, angular velocity rad/s
  std::vector<Vec3> f, t;           ///< force N, torque N m (of the last force evaluation)

  std::size_t size() const { return x.size(); }

  void add(long id_, int material_, double radius_, double density, const Vec3& x_,
           const Vec3& v_, const Vec3& w_) {
    const double m = density * 4.0 / 3.0 * M_PI * radius_ * radius_ * radius_;
    id.push_back(id_);
    material.push_back(material_);
    radius.push_back(radius_);
    mass.push_back(m);
    inertia.push_back(0.4 * m * radius_ * radius_);
    x.push_back(x_);
    v.push_back(v_);
    w.push_back(w_);
    f.emplace_back();
    t.emplace_back();
  }

  /// Keeps particles with keep[i] true, in order; returns old index -> new index (-1 removed).
  std::vector<int> compact(const std::vector<bool>& keep) {
    std::vector<int> map(size(), -1);
    std::size_t n = 0;
    for (std::size_t i = 0; i < size(); ++i) {
      if (!keep[i]) continue;
      map[i] = static_cast<int>(n);
      id[n] = id[i]; material[n] = material[i]; radius[n] = radius[i]; mass[n] = mass[i];
      inertia[n] = inertia[i]; x[n] = x[i]; v[n] = v[i]; w[n] = w[i]; f[n] = f[i]; t[n] = t[i];
      ++n;
    }
    id.resize(n); material.resize(n); radius.resize(n); mass.resize(n); inertia.resize(n);
    x.resize(n); v.resize(n); w.resize(n); f.resize(n); t.resize(n);
    return map;
  }
};

}  // namespace ft4dem::dem
