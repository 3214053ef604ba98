// The contact-law registry: every combination of its models runs through the same checks,
// each where it applies (no rolling torque at mu_r = 0; the law is antisymmetric under swapping
// the partners, so the rolling torques on i and j are equal and opposite; the tangential spring
// lies in the tangent plane; damping never adds energy; rolling resistance and twist), and the
// registry's names are what parsing, messages and file headers use.
#include <gtest/gtest.h>

#include <set>

#include "core/rng.hpp"
#include "dem/contact/law_registry.hpp"
#include "physics_util.hpp"

namespace ft4dem::physics_test {
namespace {

using dem::ContactHistory;
using dem::ContactOutput;
using dem::kernels::ContactState;

template <class Law>
std::string law_name() {
  return std::string(Law::NormalType::name) + "+" + std::string(Law::TangentialType::name) +
         "+" + std::string(Law::RollingType::name) + "+" + std::string(Law::CohesionType::name);
}

/// A random particle-particle contact of the FT4 bed's scale (R 2 mm, Y 2e7 Pa): overlap up to
/// 2e-5 m, relative velocity up to 0.05 m/s and rotation up to 20 rad/s in every direction.
ContactState random_state(Rng& rng) {
  ContactState c{};
  c.normal = normalized(Vec3{rng.normal(), rng.normal(), rng.normal()});
  c.overlap = rng.uniform(1e-7, 2e-5);
  c.r_eff = 1e-3;
  c.m_eff = 0.5 * sphere_mass({"p", 2e7, 0.2, 2500.0}, 2e-3);
  c.i_eff = 0.4 * c.m_eff * 4e-6;
  c.roll_inertia = c.m_eff * 4e-6;
  c.cohesion_radius = 2.0 * c.r_eff;
  c.v_rel = Vec3{rng.normal(), rng.normal(), rng.normal()} * 0.05;
  c.w_rel = Vec3{rng.normal(), rng.normal(), rng.normal()} * 20.0;
  c.dt = 1.2e-5;
  return c;
}

/// The same contact seen from j: normal, velocities and rotation reversed.
ContactState swapped(ContactState c) {
  c.normal = -c.normal;
  c.v_rel = -c.v_rel;
  c.w_rel = -c.w_rel;
  return c;
}

dem::PairParams params(double e, double mu_s, double mu_r, double k, double eta_r = 0.0) {
  const Material m{"p", 2e7, 0.2, 2500.0};
  Interaction in = interaction(e, mu_s, mu_r, "cdt", k);
  in.rolling_damping = eta_r;
  return dem::make_pair_params(m, m, in);
}

/// Options with every switch set as given (torsion on or off for every rolling model).
dem::LawOptions options(bool torsion, bool stop_limit = false) {
  dem::LawOptions o;
  o.get<dem::RollingCdt>().torsion_torque = torsion;
  o.get<dem::RollingCdt>().stop_limit = stop_limit;
  o.get<dem::RollingEpsd>().torsion_torque = torsion;
  o.get<dem::RollingEpsd2>().torsion_torque = torsion;
  return o;
}

int count_laws() {
  int n = 0;
  dem::for_each_law(dem::LawOptions{}, [&](const auto&) { ++n; });
  return n;
}

TEST(PhysicsLawRegistry, NamesAreUniqueAndMakeTheirModel) {
  auto check = [](auto tag) {
    using Slot = typename decltype(tag)::type;
    std::set<std::string_view> seen;
    std::size_t index = 0;
    for (std::string_view n : dem::model_names<Slot>()) {
      EXPECT_TRUE(seen.insert(n).second) << "duplicate name " << n;
      const auto m = dem::make_model<Slot>(n, dem::LawOptions{});
      ASSERT_TRUE(m.has_value()) << n;
      EXPECT_EQ(m->index(), index++);
      EXPECT_TRUE(dem::has_model<Slot>(n));
      std::string quoted = "\"";
      quoted.append(n).append("\"");
      EXPECT_NE(dem::model_name_list<Slot>().find(quoted), std::string::npos);
    }
    EXPECT_FALSE(dem::make_model<Slot>("frobnicate", dem::LawOptions{}).has_value());
  };
  check(std::type_identity<dem::NormalModel>{});
  check(std::type_identity<dem::TangentialModel>{});
  check(std::type_identity<dem::RollingModel>{});
  check(std::type_identity<dem::CohesionModel>{});
  EXPECT_EQ(count_laws(), 8);  // 1 normal x 1 tangential x 4 rolling x 2 cohesion
  EXPECT_EQ(dem::model_name_list<dem::RollingModel>(), "\"none\", \"cdt\", \"epsd\", \"epsd2\"");
}

TEST(PhysicsLawRegistry, OptionsReachTheChosenModel) {
  dem::LawOptions o;
  o.get<dem::RollingCdt>().stop_limit = false;
  o.get<dem::CohesionSjkr2>().tangential_reduce = true;
  const auto r = dem::make_model<dem::RollingModel>("cdt", o);
  ASSERT_TRUE(r && std::holds_alternative<dem::RollingCdt>(*r));
  EXPECT_FALSE(std::get<dem::RollingCdt>(*r).stop_limit);
  const auto c = dem::make_model<dem::CohesionModel>("sjkr2", o);
  EXPECT_TRUE(std::get<dem::CohesionSjkr2>(*c).tangential_reduce);
  const dem::LawChoice law{dem::NormalHertz{}, dem::TangentialMindlin{}, *r, *c};
  const dem::LawSpec spec = dem::law_spec(law);
  EXPECT_EQ(spec.text(), "hertz + mindlin + cdt + sjkr2");
  EXPECT_EQ(spec.history[1], 3);
  EXPECT_EQ(spec.history[2], 0);
}

// mu_r = 0: no rolling torque from any law, in 200 random contacts.
TEST(PhysicsLawRegistry, NoRollingTorqueWithoutRollingFriction) {
  for (bool torsion : {false, true})
    dem::for_each_law(options(torsion), [&](const auto& law) {
      using Law = std::decay_t<decltype(law)>;
      SCOPED_TRACE(law_name<Law>());
      Rng rng(11);
      const dem::PairParams p = params(0.45, 0.3, 0.0, 1000.0, 0.3);
      for (int k = 0; k < 200; ++k) {
        ContactHistory h;
        const ContactOutput out = law.apply(p, random_state(rng), h);
        EXPECT_EQ(out.torque, Vec3{});
      }
    });
}

// Swapping i and j reverses force and rolling torque: the torques on i and j are equal and
// opposite (and so are the forces), for every law, fresh history, 200 random contacts; to
// 1e-12 of the largest component.
TEST(PhysicsLawRegistry, SwappingPartnersReversesForceAndTorque) {
  for (bool torsion : {false, true})
    dem::for_each_law(options(torsion, true), [&](const auto& law) {
      using Law = std::decay_t<decltype(law)>;
      SCOPED_TRACE(law_name<Law>());
      Rng rng(12);
      const dem::PairParams p = params(0.45, 0.3, 0.25, 1000.0, 0.3);
      for (int k = 0; k < 200; ++k) {
        const ContactState c = random_state(rng);
        ContactHistory hi, hj;
        const ContactOutput a = law.apply(p, c, hi);
        const ContactOutput b = law.apply(p, swapped(c), hj);
        const double fs = std::max(norm(a.force), 1e-300), ts = std::max(norm(a.torque), 1e-300);
        EXPECT_LE(norm(a.force + b.force), 1e-12 * fs);
        EXPECT_LE(norm(a.torque + b.torque), 1e-12 * ts);
        EXPECT_EQ(a.f_normal, b.f_normal);
      }
    });
}

// The tangential spring and force stay in the tangent plane while the normal turns: 2000 steps
// of a contact whose normal rotates by up to 0.05 rad a step; |shear . n| <= 1e-12 |shear| and
// |F_t . n| <= 1e-12 |F_t| after every step.
TEST(PhysicsLawRegistry, TangentialSpringStaysInTheTangentPlane) {
  dem::for_each_law(options(false), [&](const auto& law) {
    using Law = std::decay_t<decltype(law)>;
    SCOPED_TRACE(law_name<Law>());
    Rng rng(13);
    const dem::PairParams p = params(0.45, 0.5, 0.25, 1000.0, 0.3);
    ContactHistory h;
    ContactState c = random_state(rng);
    for (int k = 0; k < 2000; ++k) {
      const Vec3 axis = normalized(Vec3{rng.normal(), rng.normal(), rng.normal()});
      c.normal = normalized(rotate(c.normal, axis, rng.uniform(0.0, 0.05)));
      c.v_rel = Vec3{rng.normal(), rng.normal(), rng.normal()} * 0.01;
      const ContactOutput out = law.apply(p, c, h);
      const Vec3 f_t = out.force - c.normal * out.f_normal;
      ASSERT_LE(std::fabs(dot(h.shear, c.normal)), 1e-12 * norm(h.shear) + 1e-300);
      ASSERT_LE(std::fabs(dot(f_t, c.normal)), 1e-12 * norm(f_t) + 1e-300);
    }
  });
}

// Damping never adds energy: against the same law without damping (e = 1, eta_r = 0) and the
// same history, the normal damping force opposes v_n, the tangential damping force (while
// sticking in both) opposes the slip, and the rolling dashpot (while below its cap) opposes
// the relative rotation. 500 random contacts per law.
TEST(PhysicsLawRegistry, DampingNeverAddsEnergy) {
  dem::for_each_law(options(false), [&](const auto& law) {
    using Law = std::decay_t<decltype(law)>;
    SCOPED_TRACE(law_name<Law>());
    Rng rng(14);
    const dem::PairParams damped = params(0.45, 0.5, 0.25, 1000.0, 0.5);
    const dem::PairParams elastic = params(1.0, 0.5, 0.25, 1000.0, 0.0);
    int sticking = 0;
    for (int k = 0; k < 500; ++k) {
      ContactState c = random_state(rng);
      c.v_rel *= 0.02;  // small slips, so that many contacts stick
      ContactHistory h0;
      h0.shear = (c.v_rel - c.normal * dot(c.v_rel, c.normal)) * 1e-4;
      ContactHistory ha = h0, hb = h0;
      const ContactOutput a = law.apply(damped, c, ha);
      const ContactOutput b = law.apply(elastic, c, hb);
      const double v_n = dot(c.v_rel, c.normal);
      EXPECT_LE((a.f_normal - b.f_normal) * v_n, 0.0);
      const Vec3 v_t = c.v_rel - c.normal * v_n;
      const Vec3 fa = a.force - c.normal * a.f_normal, fb = b.force - c.normal * b.f_normal;
      const bool stick = ha.shear == hb.shear;  // neither was truncated to its cap
      if (stick) {
        ++sticking;
        EXPECT_LE(dot(fa - fb, v_t), 1e-18);
      }
      if (ha.roll == hb.roll) {
        EXPECT_LE(dot(a.torque - b.torque, c.w_rel), 1e-18);
      }
    }
    EXPECT_GT(sticking, 50);
  });
}

// Rolling resistance resists rolling, not twisting: a pure spin about the normal gets no
// rolling torque unless torsion_torque is on; a rotation about a tangent axis gets the same
// torque either way (CDT: mu_r k_n delta R*; EPSD, EPSD2: their spring after one step).
TEST(PhysicsLawRegistry, TwistGetsNoRollingTorqueUnlessTorsionIsOn) {
  const dem::PairParams p = params(0.45, 0.3, 0.25, 0.0, 0.0);
  for (bool torsion : {false, true})
    dem::for_each_law(options(torsion), [&](const auto& law) {
      using Law = std::decay_t<decltype(law)>;
      if constexpr (requires { law.rolling.torsion_torque; }) {
      SCOPED_TRACE(law_name<Law>() + (torsion ? " torsion on" : " torsion off"));
      Rng rng(15);
      for (int k = 0; k < 50; ++k) {
        ContactState c = random_state(rng);
        c.v_rel = {};
        c.w_rel = c.normal * 30.0;  // twist only
        ContactHistory h;
        const ContactOutput twist = law.apply(p, c, h);
        if (torsion) EXPECT_GT(norm(twist.torque), 0.0);
        else EXPECT_LE(norm(twist.torque), 1e-15 * p.mu_r * 1e-2);
        // A rotation about a tangent axis: projection changes nothing.
        const Vec3 t_axis = normalized(cross(c.normal, Vec3{rng.normal(), rng.normal(), rng.normal()}));
        c.w_rel = t_axis * 30.0;
        ContactHistory h1, h2;
        const ContactOutput roll = law.apply(p, c, h1);
        const ContactOutput roll_ref = [&] {
          auto other = law;
          other.rolling.torsion_torque = !torsion;
          return other.apply(p, c, h2);
        }();
        EXPECT_NEAR(norm(roll.torque - roll_ref.torque), 0.0, 1e-12 * norm(roll.torque));
        EXPECT_LT(dot(roll.torque, t_axis), 0.0);  // it resists the rotation
      }
      }
    });
}

// Two spheres collide obliquely with spin, for every law: their kinetic energy after the
// contact is below the energy before (restitution 0.45, friction, rolling friction, cohesion).
TEST(PhysicsLawRegistry, CollisionNeverGainsEnergy) {
  const Material mat = soft();
  for (const std::string rolling : {"none", "cdt", "epsd", "epsd2"})
    for (double k : {0.0, 1000.0}) {
      SCOPED_TRACE(rolling + (k > 0 ? " cohesive" : ""));
      const double r = 2e-3;
      Simulation sim = make_sim(0.05 * dem::rayleigh_time(r, mat));
      const int ms = sim.add_material(mat);
      Interaction in = interaction(0.45, 0.4, 0.25, rolling, k);
      if (rolling == "epsd") in.rolling_damping = 0.3;
      sim.set_interaction(ms, ms, in);
      sim.add_particle(ms, r, {0, 0, 0}, {0.2, 0.05, 0}, {10, -20, 30});
      sim.add_particle(ms, r, {2 * r + 1e-6, 0.6 * r, 0.3 * r}, {-0.2, 0, 0.02}, {-5, 40, 0});
      const double e0 = sim.kinetic_energy();
      run_impact(sim);
      EXPECT_LT(sim.kinetic_energy(), e0);
      EXPECT_GT(sim.kinetic_energy(), 0.05 * e0);
    }
}

// LIGGGHTS' tangential_reduce (cohesion_model_sjkr2.h:101): off, the friction cap is mu_s times
// the damped Hertz force alone; on, the cohesion force reduces it. A sliding contact's
// tangential force shows which.
TEST(PhysicsLawRegistry, CohesionReducesTheFrictionCapOnlyWithTangentialReduce) {
  const dem::PairParams p = params(0.45, 0.3, 0.0, 1e5);
  ContactState c{};
  Rng rng(16);
  c = random_state(rng);
  c.normal = {0, 0, 1};
  c.overlap = 1e-5;
  c.v_rel = {0.05, 0, 0};  // a large slip: the spring is far above the cap
  for (bool reduce : {false, true}) {
    dem::ContactLaw<dem::NormalHertz, dem::TangentialMindlin, dem::RollingNone, dem::CohesionSjkr2>
        law{};
    law.cohesion.tangential_reduce = reduce;
    ContactHistory h;
    h.shear = {1e-3, 0, 0};
    const ContactOutput out = law.apply(p, c, h);
    const auto hertz = dem::kernels::hertz_normal(p, c, false);
    const double coh = dem::kernels::cohesion_sjkr(p, c);
    const double cap = p.mu_s * std::fabs(reduce ? hertz.f_total + coh : hertz.f_total);
    EXPECT_NEAR(out.f_tangential(), cap, 1e-12 * cap) << reduce;
    EXPECT_NEAR(out.f_normal, hertz.f_total + coh, 1e-15);
    EXPECT_LT(coh, -0.05 * hertz.f_total);  // cohesion large enough to tell the two apart
  }
}

// EPSD and EPSD2 as LIGGGHTS 3.8 has them (rolling_model_epsd.h, rolling_model_epsd2.h): one step
// of a rotation w about a tangent axis from a fresh contact gives the spring torque -k_r w dt,
// k_r = 2.25 k_n mu_r^2 R*^2 (epsd) or k_t R*^2 (epsd2); epsd adds its dashpot
// -eta_r 2 sqrt(1.4 I_r k_r) w below the cap; the stored torque is the spring alone, and it is
// not turned when the normal turns; a large stored torque is capped at mu_r R* |F_n|.
TEST(PhysicsLawRegistry, EpsdAndEpsd2SpringsDashpotAndCap) {
  const double eta = 0.3;
  const dem::PairParams p = params(0.45, 0.3, 0.25, 0.0, eta);
  Rng rng(17);
  ContactState c = random_state(rng);
  c.normal = {0, 0, 1};
  c.overlap = 1e-5;
  c.v_rel = {};
  c.w_rel = {0, 5.0, 0};
  const auto n = dem::kernels::hertz_normal(p, c, false);
  const double k_t = 8.0 * p.g_eff * std::sqrt(c.r_eff * c.overlap);
  const double r2 = c.r_eff * c.r_eff;
  const double kr_epsd = 2.25 * n.k_n * p.mu_r * p.mu_r * r2, kr_epsd2 = k_t * r2;
  {
    dem::ContactLaw<dem::NormalHertz, dem::TangentialMindlin, dem::RollingEpsd, dem::CohesionNone> law{};
    ContactHistory h;
    const ContactOutput out = law.apply(p, c, h);
    const double spring = -kr_epsd * 5.0 * c.dt;
    const double dash = -eta * 2.0 * std::sqrt(1.4 * c.roll_inertia * kr_epsd) * 5.0;
    EXPECT_NEAR(h.roll.y, spring, 1e-12 * std::fabs(spring));
    EXPECT_NEAR(out.torque.y, spring + dash, 1e-12 * std::fabs(spring + dash));
  }
  {
    dem::ContactLaw<dem::NormalHertz, dem::TangentialMindlin, dem::RollingEpsd2, dem::CohesionNone> law{};
    ContactHistory h;
    const ContactOutput out = law.apply(p, c, h);
    const double spring = -kr_epsd2 * 5.0 * c.dt;
    EXPECT_NEAR(out.torque.y, spring, 1e-12 * std::fabs(spring));
    EXPECT_EQ(h.roll, out.torque);
    // The stored torque is not turned with a turning normal: a second step with a tilted normal
    // and no rotation leaves it as it was.
    ContactState tilted = c;
    tilted.normal = normalized(Vec3{0.1, 0, 1});
    tilted.w_rel = {};
    const Vec3 before = h.roll;
    law.apply(p, tilted, h);
    EXPECT_EQ(h.roll, before);
    // A stored torque beyond the cap is cut to mu_r R* |F_n| (the damped Hertz force).
    h.roll = {0, 1.0, 0};
    const ContactOutput capped = law.apply(p, c, h);
    const double f_cap = std::fabs(n.f_total);
    EXPECT_NEAR(norm(capped.torque), p.mu_r * c.r_eff * f_cap, 1e-12 * p.mu_r * c.r_eff * f_cap);
  }
  EXPECT_GT(kr_epsd2 / kr_epsd, 2.0);  // the two forms differ: EPSD2 is stiffer here
}

// The contact of a sphere with a wall, as LIGGGHTS 3.8 forms it: R* = R, m* = m, lever arm
// R - delta/2 (surface_model_default.h:174-180), rolling rate w_i (R - delta/2)/(R - delta),
// the wall's spin left out, cohesion radius R; a pair: arms R_i - delta/2 and R_j - delta/2.
TEST(PhysicsContactState, WallAndPairAsLiggghts) {
  const double r = 2e-3, m = 8e-5, inertia = 0.4 * m * r * r, overlap = 1e-5;
  const Vec3 n{0, 0, 1}, x{0, 0, r - overlap};
  dem::ContactBody sphere{{0.1, 0, 0}, {0, 3, 4}, r, m, inertia, {}};
  dem::ContactBody wall;
  wall.v = {0.01, 0, 0};
  wall.w = {0, 0, 7};
  wall.point = {0, 0, 0};
  const dem::WallConventions liggghts;
  const dem::ContactPoint c = dem::make_contact(n, overlap, x, sphere, wall, liggghts, 1e-5);
  EXPECT_EQ(c.state.r_eff, r);
  EXPECT_EQ(c.state.m_eff, m);
  EXPECT_EQ(c.state.i_eff, inertia);
  EXPECT_EQ(c.state.cohesion_radius, r);
  EXPECT_NEAR(norm(c.arm_i + n * (r - 0.5 * overlap)), 0.0, 1e-18);
  const double scale = (r - 0.5 * overlap) / (r - overlap);
  EXPECT_NEAR(norm(c.state.w_rel - Vec3{0, 3, 4} * scale), 0.0, 1e-12);
  // Slip at the contact: v - v_wall + w x arm, arm = -(R - delta/2) n.
  const Vec3 slip = Vec3{0.09, 0, 0} + cross(Vec3{0, 3, 4}, n * -(r - 0.5 * overlap));
  EXPECT_NEAR(norm(c.state.v_rel - slip), 0.0, 1e-15);
  // The other conventions, one setting away.
  dem::WallConventions other;
  other.lever_arm = dem::WallLeverArm::surface_point;
  other.scale_rolling_rate = false;
  other.wall_spin_in_rolling = true;
  const dem::ContactPoint d = dem::make_contact(n, overlap, x, sphere, wall, other, 1e-5);
  EXPECT_NEAR(norm(d.arm_i + n * (r - overlap)), 0.0, 1e-18);
  EXPECT_EQ(d.state.w_rel, (Vec3{0, 3, -3}));
  // A pair of unequal spheres.
  dem::ContactBody j{{0, 0, 0}, {1, 0, 0}, 3e-3, 2 * m, 0.4 * 2 * m * 9e-6, {}};
  const dem::ContactPoint e = dem::make_contact(n, overlap, x, sphere, j, liggghts, 1e-5);
  EXPECT_DOUBLE_EQ(e.state.r_eff, r * 3e-3 / (r + 3e-3));
  EXPECT_DOUBLE_EQ(e.state.m_eff, m * 2 * m / (3 * m));
  EXPECT_DOUBLE_EQ(e.state.cohesion_radius, 2 * e.state.r_eff);
  EXPECT_NEAR(norm(e.arm_j - n * (3e-3 - 0.5 * overlap)), 0.0, 1e-18);
  EXPECT_EQ(e.state.w_rel, (Vec3{-1, 3, 4}));
}

}  // namespace
}  // namespace ft4dem::physics_test
