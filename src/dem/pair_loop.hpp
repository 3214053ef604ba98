#pragma once
/// Phase 1 of the force computation (Simulation::compute_forces): every particle pair of a run
/// of the sorted pair list once, its normal and tangential force stored per pair, its force and
/// torques stored per pair (for the per-particle loop to gather) or, with InPlace (one thread),
/// added to its two particles' sums at once, in pair order (PairLoop::sum_f). With W > 1 and a
/// law that has a lane form (contact/pair_lanes.hpp) the touching pairs are taken W at a time,
/// each group's law in lanes; the last, incomplete group and every pair with W = 1 one at a
/// time -- the same bits (tests/physics/lanes_test.cpp). W = 4 is built in pair_loop_avx2.cpp
/// for processors with AVX2 (pair_range_avx2).
#include <algorithm>
#include <cmath>

#include "dem/contact/law_registry.hpp"
#include "dem/contact/pair_lanes.hpp"
#include "dem/material.hpp"
#include "dem/neighbor/pair_list.hpp"

namespace ft4dem::dem {

/// The arrays and constants the pair loop reads and writes. The arrays alias nothing else the
/// loop touches (__restrict) and the bed's radius and PairEffective are values: a double stored
/// per pair may then not be one of them, so they are not reloaded after each store (1% fewer
/// instructions, +1.3%; BENCHMARKS.md, "Three levers of the evening").
struct PairLoop {
  const Vec3* __restrict x;
  const Vec3* __restrict v;
  const Vec3* __restrict w;
  const double* __restrict radius;
  const double* __restrict mass;
  const double* __restrict inertia;
  const int* __restrict material;
  const Pair* __restrict pairs;
  ContactHistory* __restrict history;
  Vec3* __restrict force;
  Vec3* __restrict torque_i;
  Vec3* __restrict torque_j;
  double* __restrict fn;   ///< signed normal force, N
  double* __restrict ft2;  ///< |tangential force|^2, N^2 (its root is taken in contacts())
  const PairParams* params;  ///< materials a, b: params[a * nmat + b]
  int nmat;
  /// A bed of one kind of sphere (the Uniform loop): its material, radius and PairEffective.
  int uniform_material;
  double r_one;
  PairEffective eff;
  WallConventions wc;
  double dt;
  double near_limit;  ///< overlaps / smaller radius beyond it are passed to `worst`
  /// The particles' force and torque sums, for pair_range<..., InPlace = true> (one thread takes
  /// every pair, in order): each touching pair's force and torques are added to its particles'
  /// sums here -- i's += F, T_i; j's -= F, += T_j -- instead of stored per pair (`force`,
  /// `torque_i`, `torque_j` are then not written): the additions the per-particle loop makes
  /// when it gathers, in the same order (a particle's pairs as j, then as i, each in pair
  /// order), so the same bits. A pair that does not touch adds nothing; the gather adds its
  /// +0.0, which changes no sum that starts from +0.0 (Simulation::set_gravity). A template
  /// parameter, not a test of these pointers: with the test in the loop two threads, which
  /// store per pair, were 5% slower (BENCHMARKS.md, "A pair's results added in place").
  Vec3* __restrict sum_f = nullptr;
  Vec3* __restrict sum_t = nullptr;
};

/// The pairs [k_begin, k_end); `worst` = the largest overlap / smaller radius beyond near_limit.
template <int W, class Law, bool Uniform, bool InPlace>
FT4DEM_KERNEL void pair_range(const Law& law, const PairLoop& a, int k_begin, int k_end,
                              double& worst) {
  const Pair* __restrict pairs = a.pairs;
  const Vec3* __restrict x = a.x;
  ContactHistory* __restrict history = a.history;
  Vec3* __restrict force = a.force;
  Vec3* __restrict torque_i = a.torque_i;
  Vec3* __restrict torque_j = a.torque_j;
  double* __restrict fn = a.fn;
  double* __restrict ft2 = a.ft2;
  const double r_one = a.r_one;
  const PairEffective eff = a.eff;
  const PairParams* uniform_params =
      Uniform ? &a.params[a.uniform_material * a.nmat + a.uniform_material] : nullptr;
  auto params_of = [&](int i, int j) -> const PairParams& {
    return Uniform ? *uniform_params : a.params[a.material[i] * a.nmat + a.material[j]];
  };
  Vec3* __restrict sum_f = a.sum_f;
  Vec3* __restrict sum_t = a.sum_t;
  auto gone = [&](int k) {  // a pair that does not touch: no force, its history reset
    history[k] = {};
    if constexpr (!InPlace) {
      force[k] = {};
      torque_i[k] = {};
      torque_j[k] = {};
    }
    fn[k] = ft2[k] = 0.0;
  };
  auto put = [&](int k, int i, int j, const Vec3& f, const Vec3& t_i, const Vec3& t_j) {
    if constexpr (InPlace) {
      sum_f[i] += f;
      sum_t[i] += t_i;
      sum_f[j] -= f;
      sum_t[j] += t_j;
    } else {
      force[k] = f;
      torque_i[k] = t_i;
      torque_j[k] = t_j;
    }
  };
  auto one = [&](int k) {  // a touching pair, alone
    const int i = pairs[k].i, j = pairs[k].j;
    const Vec3 d = x[i] - x[j];
    const double ri = Uniform ? r_one : a.radius[i];
    const double rj = Uniform ? r_one : a.radius[j];
    const double dist = std::sqrt(norm2(d));
    const double overlap = ri + rj - dist;
    if (overlap > a.near_limit * std::min(ri, rj))
      worst = std::max(worst, overlap / std::min(ri, rj));
    ContactPoint cp;
    if constexpr (Uniform) {  // mass and inertia are in eff: not read here
      const ContactBody bi{a.v[i], a.w[i], ri, 0.0, 0.0, {}};
      const ContactBody bj{a.v[j], a.w[j], rj, 0.0, 0.0, {}};
      cp = make_contact_from<Partner::particle>(eff, d / dist, overlap, x[i], bi, bj, a.wc, a.dt);
    } else {
      const ContactBody bi{a.v[i], a.w[i], ri, a.mass[i], a.inertia[i], {}};
      const ContactBody bj{a.v[j], a.w[j], rj, a.mass[j], a.inertia[j], {}};
      cp = make_contact_with<Partner::particle>(d / dist, overlap, x[i], bi, bj, a.wc, a.dt);
    }
    const ContactOutput out = law.apply(params_of(i, j), cp.state, history[k]);
    put(k, i, j, out.force, cross(cp.arm_i, out.force) + out.torque,
        cross(cp.arm_j, -out.force) - out.torque);
    fn[k] = out.f_normal;
    ft2[k] = out.f_tangential2;
  };
  auto touching = [&](int k) {
    const int i = pairs[k].i, j = pairs[k].j;
    const double ri = Uniform ? r_one : a.radius[i];
    const double rj = Uniform ? r_one : a.radius[j];
    return norm2(x[i] - x[j]) < (ri + rj) * (ri + rj);
  };
  if constexpr (W > 1 && lanes::has_lanes<Law>) {
    using R = lanes::Real<W>;
    using V = lanes::V3<W>;
    const lanes::Params<W> lane_params =
        Uniform ? lanes::Params<W>::of(*uniform_params) : lanes::Params<W>{};
    const lanes::Effective<W> lane_eff{lanes::broadcast<W>(eff.r_eff),
                                       lanes::broadcast<W>(eff.m_eff),
                                       lanes::broadcast<W>(eff.i_eff)};
    int group[W];
    int filled = 0;
    for (int k = k_begin; k < k_end; ++k) {
      if (!touching(k)) {
        gone(k);
        continue;
      }
      group[filled++] = k;
      if (filled < W) continue;
      filled = 0;
      int gi[W], gj[W];
      for (int l = 0; l < W; ++l) {
        gi[l] = pairs[group[l]].i;
        gj[l] = pairs[group[l]].j;
      }
      R ri, rj;
      lanes::Params<W> pp = lane_params;
      lanes::Effective<W> e = lane_eff;
      if constexpr (Uniform) {
        ri = rj = lanes::broadcast<W>(r_one);
      } else {
        auto of = [&](const double* field, const int* idx) {
          return lanes::lanes_of<W>([&](int l) { return field[idx[l]]; });
        };
        ri = of(a.radius, gi);
        rj = of(a.radius, gj);
        pp = lanes::Params<W>::of_lanes(
            [&](int l) -> const PairParams& { return params_of(gi[l], gj[l]); });
        e = {harmonic_finite(ri, rj), harmonic_finite(of(a.mass, gi), of(a.mass, gj)),
             harmonic_finite(of(a.inertia, gi), of(a.inertia, gj))};
      }
      const V d = lanes::gather<W>(x, gi) - lanes::gather<W>(x, gj);
      const R dist = lanes::sqrt(lanes::norm2(d));
      const R overlap = ri + rj - dist;
      const R smaller = lanes::min(ri, rj);
      if (lanes::any(overlap > a.near_limit * smaller))
        for (int l = 0; l < W; ++l)
          if (overlap[l] > a.near_limit * smaller[l])
            worst = std::max(worst, overlap[l] / smaller[l]);
      const lanes::Point<W> cp = lanes::make_pair_contact<W>(
          e, d / dist, overlap, ri, rj, lanes::gather<W>(a.v, gi), lanes::gather<W>(a.w, gi),
          lanes::gather<W>(a.v, gj), lanes::gather<W>(a.w, gj), a.dt);
      V shear = V::of([&](int l) -> const Vec3& { return history[group[l]].shear; });
      const lanes::Output<W> out = lanes::apply<W>(law, pp, cp.state, shear);
      const V t_i = lanes::cross(cp.arm_i, out.force) + out.torque;
      const V t_j = lanes::cross(cp.arm_j, -out.force) - out.torque;
      for (int l = 0; l < W; ++l) {
        const int k = group[l];
        history[k].shear = shear.lane(l);
        put(k, gi[l], gj[l], out.force.lane(l), t_i.lane(l), t_j.lane(l));
        fn[k] = out.f_normal[l];
        ft2[k] = out.f_tangential2[l];
      }
    }
    for (int l = 0; l < filled; ++l) one(group[l]);
  } else {
    for (int k = k_begin; k < k_end; ++k) {
      if (touching(k)) one(k);
      else gone(k);
    }
  }
}

/// pair_range<4, Law, Uniform, InPlace> built for AVX2 (pair_loop_avx2.cpp); call it only where
/// has_avx2() and lanes::has_lanes<Law>.
template <class Law, bool Uniform, bool InPlace>
void pair_range_avx2(const Law& law, const PairLoop& a, int k_begin, int k_end, double& worst);

/// Whether this processor has AVX2 (and the operating system saves its registers).
bool has_avx2();

}  // namespace ft4dem::dem
