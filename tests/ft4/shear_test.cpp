// The rotational shear cell and the wall-friction test (protocol.method = "shear_cell",
// "wall_friction"; src/ft4/shear.*): configuration and bad input; the yield locus and its Mohr
// circles against a constructed exact case; a tiny shear-cell run that forms a rising locus;
// the wall friction angle of a flat disc against the particle-wall friction coefficient.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "ft4/config.hpp"
#include "ft4/shear.hpp"
#include "tiny_config.hpp"
#include "../common/input_error.hpp"
#include "../common/run_cli.hpp"
#include "../common/tmp_dir.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {
const std::string TMP = ft4test::tmp_dir();
using ft4test::slurp;

/// The tiny bed (420 spheres of 5 mm, split at 25 mm, no conditioning) under `method`: a
/// pre-shear at 4 kPa and points at 3, 2 and 1 kPa; `pw_friction` the particle-blade (head)
/// friction coefficient.
std::string tiny_shear(const std::string& method, const std::string& extra = "",
                       const std::string& pw_friction = "0.30") {
  std::string t = ft4test::tiny_config();
  t.replace(t.find("split_height = 0.030"), 20, "split_height = 0.025");
  const auto pb = t.find("materials = [\"particle\", \"blade\"]");
  const auto f = t.find("friction = 0.30", pb);
  t.replace(f, 15, "friction = " + pw_friction);
  const auto at = t.find("[protocol]\n");
  const auto end = t.find("[output]");
  return t.replace(at, end - at,
                   "[protocol]\nmethod = \"" + method + "\"\nconditioning = false\n\n[shear]\n"
                   "preshear_stress = 4000.0\nshear_stresses = [3000.0, 2000.0, 1000.0]\n" +
                       extra + "\n");
}

ft4dem::ft4::Ft4Config config_of(const std::string& name, const std::string& text) {
  return ft4dem::ft4::read_ft4_config(ft4test::write_text(TMP + "/" + name + ".toml", text));
}

json run_summary(const std::string& name, const std::string& text) {
  const fs::path d = fs::path(TMP) / name;
  fs::remove_all(d);
  const std::string cfg = ft4test::write_text(TMP + "/" + name + ".toml", text);
  const auto r = ft4test::run_cli({FT4DEM_BINARY, "run", cfg, "--out", d.string(), "--quiet",
                                   "--threads", "1"},
                                  d.string() + ".log");
  EXPECT_EQ(r.code, 0) << r.output;
  return json::parse(slurp((d / "summary.json").string()));
}

ft4dem::ft4::StepRecord point(const std::string& kind, double sigma, double tau) {
  ft4dem::ft4::StepRecord r;
  r.kind = "shear";
  r.shear.kind = kind;
  r.shear.sigma = sigma;
  r.shear.tau = tau;
  return r;
}
}  // namespace

TEST(Ft4Shear, ConfigurationDefaultsResolvedAndBadInput) {
  const auto c = config_of("sc", tiny_shear("shear_cell"));
  EXPECT_TRUE(c.shears());
  EXPECT_TRUE(c.stages.empty());
  EXPECT_DOUBLE_EQ(c.shear.preshear_stress, 4000.0);
  EXPECT_EQ(c.shear.vanes, 18);
  EXPECT_EQ(c.head_material(), "blade");
  const std::string r = ft4dem::ft4::resolved_toml(c);
  EXPECT_NE(r.find("[shear]"), std::string::npos) << r;
  EXPECT_EQ(ft4dem::ft4::resolved_toml(config_of("sc_again", r)), r);
  // The generated head: 72 plate triangles and 10 per vane; lowest point at z = 0, reach R.
  const auto head = ft4dem::ft4::shear_head_mesh(c);
  EXPECT_EQ(head.size(), 72u + 18u * 10u);
  ft4dem::Vec3 lo, hi;
  head.bounds(lo, hi);
  EXPECT_DOUBLE_EQ(lo.z, 0.0);
  EXPECT_NEAR(hi.x, 0.024, 1e-12);
  EXPECT_EQ(ft4dem::ft4::shear_head_mesh(config_of("wf", tiny_shear("wall_friction"))).size(), 0u);

  auto error = [&](const std::string& text) {
    return ft4test::input_error_of([&] { config_of("sc_bad", text); });
  };
  std::string t = tiny_shear("shear_cell");
  t.replace(t.find("shear_stresses = [3000.0, 2000.0, 1000.0]"), 41, "shear_stresses = [1000.0, 2000.0]");
  std::string m = error(t);
  EXPECT_NE(m.find("shear.shear_stresses"), std::string::npos) << m;
  EXPECT_NE(m.find("decreasing"), std::string::npos) << m;
  m = error(tiny_shear("compressibility"));
  EXPECT_NE(m.find("\"shear_cell\" or \"wall_friction\" only"), std::string::npos) << m;
  m = error(tiny_shear("shear_cell", "vanes = 1"));
  EXPECT_NE(m.find("shear.vanes"), std::string::npos) << m;
  m = error(tiny_shear("shear_cell", "head_material = \"wood\""));
  EXPECT_NE(m.find("is not a [materials] entry"), std::string::npos) << m;
  m = error(tiny_shear("shear_cell", "spinn = 1.0"));
  EXPECT_NE(m.find("unknown key"), std::string::npos) << m;
}

// An exact locus: failure points on tau = 500 + sigma tan 30 deg give c = 500 Pa (interval 0),
// phi = 30 deg, UYS = 2 c (1 + sin phi) / cos phi; the pre-shear point on the Mohr circle of
// centre 6000 Pa tangent to the locus (R = c cos phi + 6000 sin phi) gives MPS = 6000 + R.
TEST(Ft4Shear, YieldLocusAndMohrCirclesOfAnExactCase) {
  const double c = 500.0, phi = M_PI / 6.0, t = std::tan(phi);
  const double p = 6000.0, R = c * std::cos(phi) + p * std::sin(phi);
  std::vector<ft4dem::ft4::StepRecord> rec;
  rec.push_back(point("preshear", p - 1000.0, std::sqrt(R * R - 1000.0 * 1000.0)));
  for (double s : {1000.0, 2000.0, 3000.0, 4000.0}) rec.push_back(point("shear", s, c + s * t));
  const auto y = ft4dem::ft4::yield_locus(rec);
  EXPECT_EQ(y.points, 4);
  EXPECT_NEAR(y.cohesion, c, 1e-9);
  EXPECT_NEAR(y.cohesion_ci95, 0.0, 1e-6);
  EXPECT_NEAR(y.phi_deg, 30.0, 1e-9);
  EXPECT_NEAR(y.uys, 2.0 * c * (1.0 + std::sin(phi)) / std::cos(phi), 1e-9);
  EXPECT_NEAR(y.mps, p + R, 1e-6);
  EXPECT_FALSE(y.mps_through_tangent);
  ASSERT_TRUE(y.ffc.has_value());
  EXPECT_NEAR(*y.ffc, (p + R) / y.uys, 1e-9);
  // No cohesion: UYS 0, no FFC (free flowing).
  std::vector<ft4dem::ft4::StepRecord> free = {point("preshear", 5000.0, 2800.0)};
  for (double s : {1000.0, 2000.0, 3000.0}) free.push_back(point("shear", s, s * t));
  const auto f = ft4dem::ft4::yield_locus(free);
  EXPECT_NEAR(f.cohesion, 0.0, 1e-9);
  EXPECT_FALSE(f.ffc.has_value());
}

// The tiny bed through the whole shear-cell sequence (pre-shear before every point): each point
// is held within 3% of its normal stress while turning, the failure shear stresses rise with
// the normal stress (a locus of positive slope), and the summary forms the locus and its
// circles. The locus's cohesion on a bed this coarse (the head spans 10 sphere diameters) is
// not asserted: its 95% interval is several hundred Pa wide (docs/ft4.md).
TEST(Ft4Shear, TinyShearCellFormsARisingYieldLocus) {
  const json j = run_summary("sc_run", tiny_shear("shear_cell"));
  const json& s = j.at("shear_cell");
  ASSERT_EQ(s.at("points").size(), 7u);
  double tau_prev = 1e300;
  for (const json& p : s.at("points")) {
    SCOPED_TRACE(p.at("name").get<std::string>());
    const double set = p.at("set_stress_Pa"), sigma = p.at("normal_stress_Pa");
    EXPECT_NEAR(sigma, set, 0.03 * set);
    EXPECT_GT(p.at("shear_stress_Pa").get<double>(), 0.0);
    EXPECT_LT(p.at("inertial_number").get<double>(), 1e-2);
    if (p.at("kind") == "shear") {
      EXPECT_LT(p.at("shear_stress_Pa").get<double>(), tau_prev);
      tau_prev = p.at("shear_stress_Pa");
    }
  }
  const json& y = s.at("yield_locus");
  EXPECT_EQ(y.at("points").get<int>(), 3);
  EXPECT_GT(y.at("slope").get<double>(), 0.1);
  EXPECT_GT(y.at("major_principal_stress_Pa").get<double>(), 4000.0);
}

// A flat disc turned on the bed: tan(phi_w) follows the particle-wall friction coefficient
// while the spheres slide under it (mu_w 0.1: measured tan phi_w 0.0955), and the angle rises
// with it (mu_w 0.5: the spheres partly roll, tan phi_w ~0.3).
TEST(Ft4Shear, WallFrictionAngleRisesWithTheParticleWallFriction) {
  const json lo = run_summary("wf_lo", tiny_shear("wall_friction", "", "0.1"));
  const json hi = run_summary("wf_hi", tiny_shear("wall_friction", "", "0.5"));
  const double a_lo = lo.at("wall_friction").at("wall_yield_locus").at("wall_friction_angle_deg");
  const double a_hi = hi.at("wall_friction").at("wall_yield_locus").at("wall_friction_angle_deg");
  EXPECT_NEAR(std::tan(a_lo * M_PI / 180.0), 0.1, 0.02);
  EXPECT_GT(a_hi, a_lo + 3.0);
  for (const json& p : lo.at("wall_friction").at("points"))
    EXPECT_NEAR(std::tan(p.at("wall_friction_angle_deg").get<double>() * M_PI / 180.0), 0.1, 0.02);
}
