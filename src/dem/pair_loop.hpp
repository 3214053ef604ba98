#pragma once
/// Phase 1 of the force computation (Simulation::compute_forces): each particle pair of a list
/// (Walk: the pair list, or a list of PairRef -- the two particles and the pair's index), once:
/// its normal and tangential force stored per pair, its force and torques added to its two
/// particles' sums at once (Put::in_place), or to j's with i's share stored per pair for i's
/// thread to add later (Put::j_in_place), in the pairs' order (PairLoop::sum_f). With W > 1 and a
/// law that has a lane form (contact/pair_lanes.hpp) the touching pairs are taken W at a time,
/// each group's law in lanes; the last, incomplete group and every pair with W = 1 one at a
/// time -- the same bits (tests/physics/lanes_test.cpp). W = 4 is built in pair_loop_avx2.cpp
/// for processors with AVX2 (pair_range_avx2), W = 8 in pair_loop_avx512.cpp for those with
/// AVX-512 (pair_range_avx512).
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
  const Pair* __restrict pairs;  ///< the pair list (Walk::pairs)
  const double* __restrict radius;
  const double* __restrict mass;
  const double* __restrict inertia;
  const int* __restrict material;
  ContactHistory* __restrict history;
  Vec3* __restrict force;     ///< Put::j_in_place: i's share of the force, per pair
  Vec3* __restrict torque_i;  ///< Put::j_in_place: i's torque, per pair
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
  /// The particles' force and torque sums, which each touching pair's results are added to
  /// at once -- i's += F, T_i; j's -= F, += T_j -- in the pairs' order: a particle's pairs as j,
  /// then as i, each in pair order (pairs are sorted by (i, j)), the same additions in the same
  /// order whichever threads take the pairs (Simulation::compute_forces). A pair that does not
  /// touch adds nothing (a stored share of it is +0.0, which changes no sum that starts from
  /// +0.0: Simulation::set_gravity). How a pair is put is a template parameter, not a test in
  /// the loop: with a test of pointers there, two threads ran 5% slower (BENCHMARKS.md, "A
  /// pair's results added in place").
  Vec3* __restrict sum_f = nullptr;
  Vec3* __restrict sum_t = nullptr;
};

/// How pair_range puts a pair's results.
enum class Put {
  in_place,    ///< into both particles' sums
  j_in_place,  ///< into j's sum; i's share stored per pair (PairLoop::force, torque_i)
};

/// Which pairs pair_range takes.
enum class Walk {
  list,         ///< refs[0, count)
  renew,        ///< refs[0, count), and those within near->skin of touching listed into `near`
  pairs,        ///< the pair list itself, PairLoop::pairs[0, count) (refs is not read)
  pairs_renew,  ///< the pair list itself, and its near list into `near`
};

/// A walk that renews the near list (Simulation::start_near) also lists, in order, each pair it
/// takes that is within `skin` of touching: into refs[0, count).
struct NearOut {
  PairRef* refs = nullptr;
  int count = 0;
  double skin = 0.0;  ///< m
};

/// The pairs refs[0, count) or pairs[0, count) (Walk); `worst` = the largest overlap / smaller
/// radius beyond near_limit. With Walk::renew or pairs_renew, also their near list into `near`.
template <int W, class Law, bool Uniform, Put P, Walk L>
FT4DEM_KERNEL void pair_range(const Law& law, const PairLoop& a, const PairRef* __restrict refs,
                              int count, double& worst, NearOut* near) {
  constexpr bool Renew = L == Walk::renew || L == Walk::pairs_renew;
  const Pair* __restrict pairs = a.pairs;
  auto ref_at = [&](int q) -> PairRef {
    if constexpr (L == Walk::pairs || L == Walk::pairs_renew) return {pairs[q].i, pairs[q].j, q};
    else return refs[q];
  };
  const Vec3* __restrict x = a.x;
  PairRef* __restrict near_refs = Renew ? near->refs : nullptr;
  int near_count = 0;
  const double near_skin = Renew ? near->skin : 0.0;
  auto list_near = [&](const PairRef& r) {  // Renew: r into the near list if within its skin
    const double ri = Uniform ? a.r_one : a.radius[r.i];
    const double rj = Uniform ? a.r_one : a.radius[r.j];
    const double reach = ri + rj + near_skin;
    near_refs[near_count] = r;
    near_count += norm2(x[r.i] - x[r.j]) < reach * reach;
  };
  ContactHistory* __restrict history = a.history;
  Vec3* __restrict force = a.force;
  Vec3* __restrict torque_i = a.torque_i;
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
    if constexpr (P == Put::j_in_place) {
      force[k] = {};
      torque_i[k] = {};
    }
    fn[k] = ft2[k] = 0.0;
  };
  auto put = [&](int k, int i, int j, const Vec3& f, const Vec3& t_i, const Vec3& t_j) {
    if constexpr (P == Put::in_place) {
      sum_f[i] += f;
      sum_t[i] += t_i;
    } else {
      force[k] = f;
      torque_i[k] = t_i;
    }
    sum_f[j] -= f;
    sum_t[j] += t_j;
  };
  auto one = [&](const PairRef& r) {  // a touching pair, alone
    const int i = r.i, j = r.j, k = r.k;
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
  auto touching = [&](const PairRef& r) {
    const int i = r.i, j = r.j;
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
    int group[W];  // the group's places in the walk (q): its pairs read again from there
    int filled = 0;
    for (int q = 0; q < count; ++q) {
      const PairRef r = ref_at(q);
      if constexpr (Renew) list_near(r);
      if (!touching(r)) {
        gone(r.k);
        continue;
      }
      group[filled++] = q;
      if (filled < W) continue;
      filled = 0;
      int gi[W], gj[W], gk[W];
      for (int l = 0; l < W; ++l) {
        const PairRef g = ref_at(group[l]);
        gi[l] = g.i;
        gj[l] = g.j;
        gk[l] = g.k;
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
      V shear = V::of([&](int l) -> const Vec3& { return history[gk[l]].shear; });
      const lanes::Output<W> out = lanes::apply<W>(law, pp, cp.state, shear);
      const V t_i = lanes::cross(cp.arm_i, out.force) + out.torque;
      const V t_j = lanes::cross(cp.arm_j, -out.force) - out.torque;
      for (int l = 0; l < W; ++l) {
        const int k = gk[l];
        history[k].shear = shear.lane(l);
        put(k, gi[l], gj[l], out.force.lane(l), t_i.lane(l), t_j.lane(l));
        fn[k] = out.f_normal[l];
        ft2[k] = out.f_tangential2[l];
      }
    }
    for (int l = 0; l < filled; ++l) one(ref_at(group[l]));
  } else {
    for (int q = 0; q < count; ++q) {
      const PairRef r = ref_at(q);
      if constexpr (Renew) list_near(r);
      if (touching(r)) one(r);
      else gone(r.k);
    }
  }
  if constexpr (Renew) near->count = near_count;
}

/// pair_range<4, Law, Uniform, P, L> built for AVX2 (pair_loop_avx2.cpp); call it only where
/// has_avx2() and lanes::has_lanes<Law>.
template <class Law, bool Uniform, Put P, Walk L>
void pair_range_avx2(const Law& law, const PairLoop& a, const PairRef* refs, int count,
                     double& worst, NearOut* near);

/// pair_range<8, Law, Uniform, P, L> built for AVX-512 (pair_loop_avx512.cpp); call it only
/// where has_avx512() and lanes::has_lanes<Law>.
template <class Law, bool Uniform, Put P, Walk L>
void pair_range_avx512(const Law& law, const PairLoop& a, const PairRef* refs, int count,
                       double& worst, NearOut* near);

/// Whether this processor has AVX2 (and the operating system saves its registers).
bool has_avx2();
/// Whether this processor has AVX-512 F (and the operating system saves its registers).
bool has_avx512();

}  // namespace ft4dem::dem
