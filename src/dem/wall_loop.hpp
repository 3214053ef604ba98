#pragma once
/// The wall contacts' law (Simulation::compute_forces): the contacts of a chunk of particles
/// with the walls, found and matched to their history first (WallItem), then their law, then
/// summed into each particle in order. With W > 1 and a law that has a lane form
/// (contact/pair_lanes.hpp) the contacts are taken W at a time, each group's law in lanes; the
/// last, incomplete group and every contact with W = 1 one at a time -- the same bits
/// (tests/physics/lanes_test.cpp). W = 4 is built in pair_loop_avx2.cpp for processors with
/// AVX2 (wall_range_avx2).
#include "dem/pair_loop.hpp"

namespace ft4dem::dem {

/// One contact of a particle with a wall, as the law reads it. World frame, SI.
struct WallItem {
  int i;                     ///< the particle
  int wall;                  ///< the wall's index
  ContactHistory* history;   ///< its slot's history (read and written by the law)
  const PairParams* params;  ///< particle material with the wall's
  Vec3 normal;               ///< unit, from the wall to the particle's centre
  Vec3 point;                ///< the wall's surface point nearest the centre, m
  Vec3 wall_v;               ///< the wall's velocity at `point`, m/s
  Vec3 wall_w;               ///< the wall's angular velocity, rad/s
  double overlap;            ///< m (> 0)
};

/// What the law gives a wall contact.
struct WallResult {
  Vec3 force;            ///< on the particle, N
  Vec3 torque;           ///< the law's extra torque on the particle (rolling), N m
  Vec3 particle_torque;  ///< cross(lever arm, force) + torque: all the contact's torque, N m
  double f_normal;       ///< signed normal force, N
  double f_tangential2;  ///< |tangential force|^2, N^2
};

/// The law of items[0, n), results to out[0, n); of `a` it reads the particles' x, v, w,
/// radius, mass and inertia, and wc and dt (the pair loop's arrays and constants).
template <int W, class Law>
FT4DEM_KERNEL void wall_range(const Law& law, const PairLoop& a, const WallItem* items, int n,
                              WallResult* out) {
  auto one = [&](int k) {
    const WallItem& it = items[k];
    const int i = it.i;
    const ContactBody particle{a.v[i], a.w[i], a.radius[i], a.mass[i], a.inertia[i], {}};
    ContactBody wall;
    wall.v = it.wall_v;
    wall.w = it.wall_w;
    wall.point = it.point;
    const ContactPoint cp = make_contact_with<Partner::wall>(it.normal, it.overlap, a.x[i],
                                                             particle, wall, a.wc, a.dt);
    const ContactOutput o = law.apply(*it.params, cp.state, *it.history);
    out[k] = {o.force, o.torque, cross(cp.arm_i, o.force) + o.torque, o.f_normal,
              o.f_tangential2};
  };
  int k = 0;
  if constexpr (W > 1 && lanes::has_lanes<Law>) {
    using R = lanes::Real<W>;
    using V = lanes::V3<W>;
    for (; k + W <= n; k += W) {
      const WallItem* g = items + k;
      int gi[W];
      for (int l = 0; l < W; ++l) gi[l] = g[l].i;
      auto of = [&](const double* field) {
        return lanes::lanes_of<W>([&](int l) { return field[gi[l]]; });
      };
      auto item_vec = [&](Vec3 WallItem::*f) {
        return V::of([&](int l) -> const Vec3& { return g[l].*f; });
      };
      // make_contact_from<Partner::wall>: the wall's radius, mass and inertia are infinite, so
      // the effective ones are the particle's (harmonic(x, INFINITE) = x).
      const R r = of(a.radius);
      const V normal = item_vec(&WallItem::normal);
      const R overlap = lanes::lanes_of<W>([&](int l) { return g[l].overlap; });
      const V x = lanes::gather<W>(a.x, gi);
      const V vi = lanes::gather<W>(a.v, gi);
      const V wi = lanes::gather<W>(a.w, gi);
      lanes::State<W> c;
      c.normal = normal;
      c.overlap = overlap;
      c.r_eff = r;
      c.m_eff = of(a.mass);
      c.i_eff = of(a.inertia);
      c.cohesion_radius = a.wc.cohesion_radius_factor * r;
      const V arm = a.wc.lever_arm == WallLeverArm::surface_point
                        ? item_vec(&WallItem::point) - x
                        : normal * -(r - 0.5 * overlap);
      c.v_rel = (vi + lanes::cross(wi, arm)) - item_vec(&WallItem::wall_v);
      c.w_rel = a.wc.wall_spin_in_rolling ? wi - item_vec(&WallItem::wall_w) : wi;
      if (a.wc.scale_rolling_rate) c.w_rel = c.w_rel * ((r - 0.5 * overlap) / (r - overlap));
      c.dt = a.dt;
      const lanes::Params<W> pp =
          lanes::Params<W>::of_lanes([&](int l) -> const PairParams& { return *g[l].params; });
      V shear = V::of([&](int l) -> const Vec3& { return g[l].history->shear; });
      const lanes::Output<W> o = lanes::apply<W>(law, pp, c, shear);
      const V t = lanes::cross(arm, o.force) + o.torque;
      for (int l = 0; l < W; ++l) {
        g[l].history->shear = shear.lane(l);
        out[k + l] = {o.force.lane(l), o.torque.lane(l), t.lane(l), o.f_normal[l],
                      o.f_tangential2[l]};
      }
    }
  }
  for (; k < n; ++k) one(k);
}

/// wall_range<4, Law> built for AVX2 (pair_loop_avx2.cpp); call it only where has_avx2() and
/// lanes::has_lanes<Law>.
template <class Law>
void wall_range_avx2(const Law& law, const PairLoop& a, const WallItem* items, int n,
                     WallResult* out);

}  // namespace ft4dem::dem
