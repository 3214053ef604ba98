// The pair loop computes touching pairs, and the wall law wall contacts, two or four at a time
// (dem/pair_loop.hpp, dem/wall_loop.hpp, dem/contact/pair_lanes.hpp): each lane must give the
// scalar law's bits. Checked on the kernels
// at two lanes, over random contacts that stick, slide, twist and roll, for every law with a lane
// form and every option of its slots; and on whole simulations (a box of settling spheres with a
// paddle, spheres of one radius and of several, each option of the law's slots) run one pair at a
// time, two and four (four where the processor has AVX2: the build for it is another copy of the
// same template, pair_loop_avx2.cpp).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <iostream>
#include <random>

#include "dem/contact/pair_lanes.hpp"
#include "dem/pair_loop.hpp"
#include "dem/wall_loop.hpp"
#include "physics_util.hpp"

namespace ft4dem::physics_test {
namespace {

using dem::ContactHistory;
using dem::ContactOutput;
using dem::PairParams;

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}
bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z);
}

struct RandomPair {
  PairParams params;
  double r_i, r_j, m_i, m_j, i_i, i_j, overlap;
  Vec3 normal, v_i, w_i, v_j, w_j, shear;
};

RandomPair random_pair(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.2, 1.0);
  auto vec = [&](double s) { return Vec3{u(rng) * s, u(rng) * s, u(rng) * s}; };
  RandomPair p;
  p.params.y_eff = 1e7 * pos(rng);
  p.params.g_eff = 4e6 * pos(rng);
  p.params.beta = -0.5 * pos(rng);
  p.params.mu_s = 0.6 * pos(rng);
  // Some pairs without rolling friction, some at rest in rotation, some sticking, some sliding.
  p.params.mu_r = rng() % 5 == 0 ? 0.0 : 0.3 * pos(rng);
  p.params.cohesion = 1e5 * pos(rng);
  p.r_i = 1e-3 * pos(rng);
  p.r_j = 1e-3 * pos(rng);
  p.m_i = 1e-5 * pos(rng);
  p.m_j = 1e-5 * pos(rng);
  p.i_i = 1e-12 * pos(rng);
  p.i_j = 1e-12 * pos(rng);
  p.overlap = 1e-5 * pos(rng);
  p.normal = normalized(vec(1.0));
  p.v_i = vec(rng() % 3 == 0 ? 1e-4 : 0.5);
  p.v_j = vec(0.5);
  p.w_i = vec(50.0);
  p.w_j = rng() % 5 == 0 ? p.w_i : vec(50.0);
  p.shear = vec(rng() % 2 ? 1e-7 : 1e-5);
  return p;
}

// The scalar law and the lanes on LANES random pairs: -1 at a bit that differs, else how many of
// the lanes slid (the Coulomb cap reached).
template <int W, class Law>
int lanes_match(const Law& law, std::mt19937_64& rng, double dt) {
  using namespace dem::lanes;
  RandomPair q[W];
  ContactOutput scalar[W];
  dem::ContactPoint scalar_cp[W];
  Vec3 scalar_shear[W];
  for (int l = 0; l < W; ++l) {
    q[l] = random_pair(rng);
    const dem::ContactBody bi{q[l].v_i, q[l].w_i, q[l].r_i, q[l].m_i, q[l].i_i, {}};
    const dem::ContactBody bj{q[l].v_j, q[l].w_j, q[l].r_j, q[l].m_j, q[l].i_j, {}};
    scalar_cp[l] = dem::make_contact_with<dem::Partner::particle>(
        q[l].normal, q[l].overlap, Vec3{}, bi, bj, dem::WallConventions{}, dt);
    ContactHistory h;
    h.shear = q[l].shear;
    scalar[l] = law.apply(q[l].params, scalar_cp[l].state, h);
    scalar_shear[l] = h.shear;
  }
  auto real = [&](double RandomPair::*f) { return lanes_of<W>([&](int l) { return q[l].*f; }); };
  auto vec = [&](Vec3 RandomPair::*f) {
    return V3<W>::of([&](int l) -> const Vec3& { return q[l].*f; });
  };
  const Params<W> pp = Params<W>::of_lanes([&](int l) -> const PairParams& { return q[l].params; });
  const Real<W> ri = real(&RandomPair::r_i), rj = real(&RandomPair::r_j);
  const Effective<W> e{dem::harmonic_finite(ri, rj),
                       dem::harmonic_finite(real(&RandomPair::m_i), real(&RandomPair::m_j)),
                       dem::harmonic_finite(real(&RandomPair::i_i), real(&RandomPair::i_j))};
  const Point<W> cp = make_pair_contact<W>(e, vec(&RandomPair::normal), real(&RandomPair::overlap),
                                           ri, rj, vec(&RandomPair::v_i), vec(&RandomPair::w_i),
                                           vec(&RandomPair::v_j), vec(&RandomPair::w_j), dt);
  V3<W> shear = vec(&RandomPair::shear);
  const Output<W> out = apply<W>(law, pp, cp.state, shear);
  int slid = 0;
  for (int l = 0; l < W; ++l) {
    const bool ok = same_bits(cp.arm_i.lane(l), scalar_cp[l].arm_i) &&
                    same_bits(cp.arm_j.lane(l), scalar_cp[l].arm_j) &&
                    same_bits(cp.state.v_rel.lane(l), scalar_cp[l].state.v_rel) &&
                    same_bits(out.force.lane(l), scalar[l].force) &&
                    same_bits(out.torque.lane(l), scalar[l].torque) &&
                    same_bits(out.f_normal[l], scalar[l].f_normal) &&
                    same_bits(out.f_tangential2[l], scalar[l].f_tangential2) &&
                    same_bits(shear.lane(l), scalar_shear[l]);
    if (!ok) return -1;
    Vec3 s = q[l].shear;  // the tangential slot alone, on the elastic-and-damped normal force
    const double f_n = dem::kernels::hertz_normal(q[l].params, scalar_cp[l].state, false).f_total;
    slid += dem::kernels::mindlin_tangential(q[l].params, scalar_cp[l].state, f_n, s).sliding;
  }
  return slid;
}

template <class Rolling, class Cohesion>
void check_law(const Rolling& rolling, const Cohesion& cohesion, std::uint64_t seed) {
  for (bool clamp : {false, true}) {
    SCOPED_TRACE(std::string(Rolling::name) + " + " + std::string(Cohesion::name) +
                 (clamp ? ", clamped" : ""));
    dem::ContactLaw<dem::NormalHertz, dem::TangentialMindlin, Rolling, Cohesion> law{
        dem::NormalHertz{clamp}, {}, rolling, cohesion};
    std::mt19937_64 rng(seed);
    constexpr int GROUPS = 4000;
    int sliding = 0;
    for (int n = 0; n < GROUPS; ++n) {
      const int slid = lanes_match<2>(law, rng, 1e-6);
      ASSERT_GE(slid, 0) << "group " << n << " differs in a bit from the scalar law";
      sliding += slid;
    }
    // Both branches of the tangential slot are taken often.
    EXPECT_GT(sliding, GROUPS * 2 / 10);
    EXPECT_LT(sliding, GROUPS * 2 * 9 / 10);
  }
}

// The wall law (wall_loop.hpp) at width W against one contact at a time, on `count` random
// contacts of `np` particles (several contacts per particle, some particles in more than one
// group): -1 at a bit that differs, else how many contacts slid.
template <int W, class Law>
int walls_match(const Law& law, const dem::WallConventions& wc, std::mt19937_64& rng,
                int count) {
  constexpr int np = 16;
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.2, 1.0);
  auto vec = [&](double s) { return Vec3{u(rng) * s, u(rng) * s, u(rng) * s}; };
  std::vector<Vec3> x(np), v(np), w(np);
  std::vector<double> radius(np), mass(np), inertia(np);
  for (int i = 0; i < np; ++i) {
    x[i] = vec(1e-2);
    v[i] = vec(rng() % 3 == 0 ? 1e-4 : 0.5);
    w[i] = vec(50.0);
    radius[i] = 1e-3 * pos(rng);
    mass[i] = 1e-5 * pos(rng);
    inertia[i] = 1e-12 * pos(rng);
  }
  std::vector<PairParams> params(4);
  for (PairParams& p : params) {
    p.y_eff = 1e7 * pos(rng);
    p.g_eff = 4e6 * pos(rng);
    p.beta = -0.5 * pos(rng);
    p.mu_s = 0.6 * pos(rng);
    p.mu_r = rng() % 4 == 0 ? 0.0 : 0.3 * pos(rng);
    p.cohesion = 1e5 * pos(rng);
  }
  std::vector<dem::WallItem> items(count);
  std::vector<ContactHistory> hist(count);
  for (int k = 0; k < count; ++k) {
    dem::WallItem& it = items[k];
    it.i = static_cast<int>(rng() % np);
    it.wall = static_cast<int>(rng() % 3);
    it.params = &params[rng() % params.size()];
    it.normal = normalized(vec(1.0));
    it.overlap = 1e-5 * pos(rng);
    it.point = x[it.i] - it.normal * (radius[it.i] - it.overlap);
    it.wall_v = rng() % 2 ? Vec3{} : vec(0.5);
    it.wall_w = rng() % 2 ? Vec3{} : vec(20.0);
    hist[k].shear = vec(rng() % 2 ? 1e-7 : 1e-5);
  }
  dem::PairLoop a{};  // the wall law reads the particles' arrays, wc and dt
  a.x = x.data();
  a.v = v.data();
  a.w = w.data();
  a.radius = radius.data();
  a.mass = mass.data();
  a.inertia = inertia.data();
  a.wc = wc;
  a.dt = 1e-6;
  std::vector<Vec3> shear0(count);
  for (int k = 0; k < count; ++k) shear0[k] = hist[k].shear;
  std::vector<ContactHistory> hist_one = hist;
  std::vector<dem::WallItem> items_one = items;
  for (int k = 0; k < count; ++k) {
    items[k].history = &hist[k];
    items_one[k].history = &hist_one[k];
  }
  std::vector<dem::WallResult> one(count), lanes(count);
  dem::wall_range<1>(law, a, items_one.data(), count, one.data());
  if constexpr (W == 4) dem::wall_range_avx2(law, a, items.data(), count, lanes.data());
  else dem::wall_range<W>(law, a, items.data(), count, lanes.data());
  int slid = 0;
  for (int k = 0; k < count; ++k) {
    const dem::WallResult &p = one[k], &q = lanes[k];
    if (!(same_bits(p.force, q.force) && same_bits(p.torque, q.torque) &&
          same_bits(p.particle_torque, q.particle_torque) && same_bits(p.f_normal, q.f_normal) &&
          same_bits(p.f_tangential2, q.f_tangential2) &&
          same_bits(hist[k].shear, hist_one[k].shear)))
      return -1;
    // The tangential slot alone, on the elastic-and-damped normal force: did it slide?
    const dem::WallItem& it = items[k];
    dem::ContactBody wall;
    wall.v = it.wall_v;
    wall.w = it.wall_w;
    wall.point = it.point;
    const dem::ContactBody body{v[it.i], w[it.i], radius[it.i], mass[it.i], inertia[it.i], {}};
    const dem::ContactPoint cp = dem::make_contact_with<dem::Partner::wall>(
        it.normal, it.overlap, x[it.i], body, wall, wc, 1e-6);
    Vec3 s0 = shear0[k];
    const double f_n = dem::kernels::hertz_normal(*it.params, cp.state, false).f_total;
    slid += dem::kernels::mindlin_tangential(*it.params, cp.state, f_n, s0).sliding;
  }
  return slid;
}

}  // namespace

TEST(PhysicsLanes, TheWallLawGivesTheScalarBitsInEachLaneForEveryWallConvention) {
  using Law = dem::ContactLaw<dem::NormalHertz, dem::TangentialMindlin, dem::RollingCdt,
                              dem::CohesionSjkr2>;
  std::mt19937_64 rng(7);
  constexpr int COUNT = 4003;  // not a multiple of the width: the last contacts go alone
  for (int arm = 0; arm < 2; ++arm)
    for (bool spin : {false, true})
      for (bool scale : {false, true})
        for (bool torsion : {false, true}) {
          dem::WallConventions wc;
          wc.lever_arm = arm ? dem::WallLeverArm::surface_point : dem::WallLeverArm::half_overlap;
          wc.wall_spin_in_rolling = spin;
          wc.scale_rolling_rate = scale;
          wc.cohesion_radius_factor = spin ? 0.5 : 1.0;
          SCOPED_TRACE("lever arm " + std::to_string(arm) + ", spin " + std::to_string(spin) +
                       ", scale " + std::to_string(scale) + ", torsion " +
                       std::to_string(torsion));
          const Law law{dem::NormalHertz{torsion}, {}, dem::RollingCdt{!torsion, torsion},
                        dem::CohesionSjkr2{spin}};
          const int slid = walls_match<2>(law, wc, rng, COUNT);
          ASSERT_GE(slid, 0) << "a contact at two lanes differs in a bit from the scalar law";
          EXPECT_GT(slid, COUNT / 10);
          EXPECT_LT(slid, COUNT * 9 / 10);
          if (dem::has_avx2()) {
            ASSERT_GE(walls_match<4>(law, wc, rng, COUNT), 0)
                << "a contact at four lanes differs in a bit from the scalar law";
          }
        }
  // A law without rolling resistance or cohesion.
  const dem::ContactLaw<dem::NormalHertz, dem::TangentialMindlin, dem::RollingNone,
                        dem::CohesionNone>
      plain{};
  EXPECT_GE(walls_match<2>(plain, dem::WallConventions{}, rng, COUNT), 0);
  if (dem::has_avx2()) {
    EXPECT_GE(walls_match<4>(plain, dem::WallConventions{}, rng, COUNT), 0);
  }
}

TEST(PhysicsLanes, EveryLawWithALaneFormGivesTheScalarBitsInEachLane) {
  static_assert(dem::lanes::has_lanes<
                dem::ContactLaw<dem::NormalHertz, dem::TangentialMindlin, dem::RollingCdt,
                                dem::CohesionSjkr2>>);
  static_assert(!dem::lanes::has_lanes<
                dem::ContactLaw<dem::NormalHertz, dem::TangentialMindlin, dem::RollingEpsd2,
                                dem::CohesionNone>>);
  std::uint64_t seed = 1;
  for (bool reduce : {false, true})
    for (bool stop : {false, true})
      for (bool torsion : {false, true}) {
        const dem::RollingCdt cdt{stop, torsion};
        const dem::CohesionSjkr2 sjkr{reduce};
        check_law(cdt, sjkr, ++seed);
        check_law(cdt, dem::CohesionNone{}, ++seed);
        check_law(dem::RollingNone{}, sjkr, ++seed);
      }
}

TEST(PhysicsLanes, ASimulationGivesTheSameBitsOnePairAtATimeTwoFourAndEight) {
  if (!dem::has_avx2()) std::cout << "this processor has no AVX2: four lanes run as two\n";
  if (!dem::has_avx512()) std::cout << "this processor has no AVX-512: eight lanes run as four\n";
  // The law's options one at a time (paddle_box's law: hertz, mindlin, cdt, sjkr2).
  for (int option = 0; option < 5; ++option)
    for (bool one_radius : {true, false}) {
      SCOPED_TRACE("option " + std::to_string(option) +
                   (one_radius ? ", spheres of one radius" : ", radii 0.8-1.0 mm"));
      auto make = [&](int lanes) {
        SimulationOptions opt;
        opt.threads = 1;
        opt.pair_lanes = lanes;
        opt.law.get<dem::NormalHertz>().clamp = option == 1;
        opt.law.get<dem::RollingCdt>().stop_limit = option == 2;
        opt.law.get<dem::RollingCdt>().torsion_torque = option == 3;
        opt.law.get<dem::CohesionSjkr2>().tangential_reduce = option == 4;
        PaddleBoxSpheres spheres;
        if (one_radius) spheres.r_lo = spheres.r_hi = 0.9e-3;
        PaddleBox b = paddle_box(opt, 0.1 * dem::rayleigh_time(0.8e-3, soft()), 0.03, 1200,
                                 0.01, 200.0, 5, spheres);
        b.sim.run(option == 0 ? 6000 : 2000);
        EXPECT_EQ(b.sim.uniform_bed(), one_radius);
        return b;
      };
      PaddleBox scalar = make(1);
      EXPECT_GT(scalar.sim.contacts().size(), option == 0 ? 50u : 10u)
          << "the spheres must touch one another";
      for (int lanes : {2, 4, 8}) {
        SCOPED_TRACE(std::to_string(lanes) + " lanes");
        PaddleBox b = make(lanes);
        EXPECT_TRUE(same_state(scalar.sim, b.sim, scalar.paddle));
      }
    }
}

TEST(PhysicsLanes, AWidthThatIsNotOneTwoFourOrEightIsRefused) {
  for (int bad : {3, 16, -1}) {
    SimulationOptions opt;
    opt.pair_lanes = bad;
    PaddleBox b = paddle_box(opt, 1e-6, 0.03, 50, 0.01, 0.0, 5);
    try {
      b.sim.run(1);
      FAIL() << "pair_lanes = " << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("pair_lanes must be 0, 1, 2, 4 or 8, not " +
                                           std::to_string(bad)),
                std::string::npos)
          << e.what();
    }
  }
}

}  // namespace ft4dem::physics_test
