// The pair loop computes touching pairs two or four at a time (dem/pair_loop.hpp,
// dem/contact/pair_lanes.hpp): each lane must give the scalar law's bits. Checked on the kernels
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

}  // namespace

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

TEST(PhysicsLanes, ASimulationGivesTheSameBitsOnePairAtATimeTwoAndFour) {
  if (!dem::has_avx2()) std::cout << "this processor has no AVX2: four lanes run as two\n";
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
      for (int lanes : {2, 4}) {
        SCOPED_TRACE(std::to_string(lanes) + " lanes");
        PaddleBox b = make(lanes);
        EXPECT_TRUE(same_state(scalar.sim, b.sim, scalar.paddle));
      }
    }
}

TEST(PhysicsLanes, AWidthThatIsNotOneTwoOrFourIsRefused) {
  SimulationOptions opt;
  opt.pair_lanes = 3;
  PaddleBox b = paddle_box(opt, 1e-6, 0.03, 50, 0.01, 0.0, 5);
  try {
    b.sim.run(1);
    FAIL() << "pair_lanes = 3 was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pair_lanes must be 0, 1, 2 or 4"), std::string::npos)
        << e.what();
  }
}

}  // namespace ft4dem::physics_test
