// The stability and variable flow rate method (protocol.method = "stability_vfr"): its stages,
// its bad input, its indices from their definitions, and a tiny run whose summary forms them
// from the run's own stage energies.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/trace_phase.hpp"
#include "ft4/config.hpp"
#include "ft4/energy_gradient.hpp"
#include "ft4/indices.hpp"
#include "ft4/run.hpp"
#include "tiny_config.hpp"
#include "../common/input_error.hpp"
#include "../common/tmp_dir.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using ft4dem::ft4::read_ft4_config;

namespace {
const std::string TMP = ft4test::tmp_dir();

/// The tiny bed with `protocol` in place of its [protocol] table.
std::string tiny_with_protocol(const std::string& protocol, double clearance = 0.001) {
  std::string t = ft4test::tiny_config(clearance);
  const auto at = t.find("[protocol]\n");
  const auto end = t.find("[output]");
  return t.replace(at, end - at, "[protocol]\n" + protocol + "\n");
}

ft4dem::ft4::Ft4Config config_of(const std::string& name, const std::string& text) {
  return read_ft4_config(ft4test::write_text(TMP + "/" + name + ".toml", text));
}
}  // namespace

TEST(Ft4Programme, FullMethodIsElevenConditionedTestsOfThreeHundredSeconds) {
  const auto c = config_of("full", tiny_with_protocol("method = \"stability_vfr\"\nstroke_duration = 4.5"));
  ASSERT_EQ(c.stages.size(), 44u);  // 11 tests, each a conditioning cycle and a test cycle
  double total = 0.0;
  for (const auto& s : c.stages) total += s.duration;
  // 11 x 9 s of conditioning, 8 x 9 s at 100 mm/s, 2 x 6.43 s, 2 x 11.25 s, 2 x 45 s.
  EXPECT_NEAR(total, 99.0 + 72.0 + 9.0 / 0.7 + 22.5 + 90.0, 1e-9);
  EXPECT_EQ(c.stages[0].name, "condition_1_down");
  EXPECT_LT(c.stages[0].helix_angle_deg, 0.0);
  EXPECT_EQ(c.stages[2].name, "test_1_down");
  EXPECT_EQ(c.stages[2].test, 1);
  EXPECT_GT(c.stages[2].helix_angle_deg, 0.0);
  const auto& t11 = c.stages[42];
  EXPECT_EQ(t11.name, "test_11_down");
  EXPECT_DOUBLE_EQ(t11.tip_speed, 0.01);
  EXPECT_NEAR(t11.duration, 45.0, 1e-12);
  EXPECT_EQ(c.stages[26].name, "test_7_down");
  EXPECT_EQ(c.stages[26].record, "BFE");
  EXPECT_EQ(c.stages[23].name, "test_6_up");
  EXPECT_EQ(c.stages[23].record, "SE");
  EXPECT_EQ(c.stages[27].record, "SE");
  int bfe = 0, se = 0;
  for (const auto& s : c.stages) {
    bfe += s.record == "BFE";
    se += s.record == "SE";
  }
  EXPECT_EQ(bfe, 1);
  EXPECT_EQ(se, 2);
  // The resolved configuration names the method and reads back to itself.
  const std::string r = ft4dem::ft4::resolved_toml(c);
  EXPECT_NE(r.find("method = \"stability_vfr\""), std::string::npos);
  EXPECT_EQ(ft4dem::ft4::resolved_toml(config_of("full_again", r)), r);
}

TEST(Ft4Programme, ShortenedMethodAndItsBadInput) {
  const auto c = config_of("short", tiny_with_protocol(
                                        "method = \"stability_vfr\"\nconditioning = false\n"
                                        "stability_tests = 2\nflow_rate_tip_speeds = [0.1, 0.01]"));
  ASSERT_EQ(c.stages.size(), 8u);
  EXPECT_EQ(c.stages[2].record, "BFE");  // test 2, the last stability test
  EXPECT_EQ(c.stages[1].record, "SE");
  EXPECT_EQ(c.stages[3].record, "SE");
  EXPECT_EQ(c.stages[6].test, 4);
  EXPECT_DOUBLE_EQ(c.stages[6].tip_speed, 0.01);

  auto error = [&](const std::string& protocol) {
    return ft4test::input_error_of([&] { config_of("bad", tiny_with_protocol(protocol)); });
  };
  std::string m = error("method = \"stability_vfr\"\nstability_tests = 8");
  EXPECT_NE(m.find("protocol.stability_tests"), std::string::npos) << m;
  EXPECT_NE(m.find("1 to 7"), std::string::npos) << m;
  m = error("stability_tests = 3");
  EXPECT_NE(m.find("stability_vfr"), std::string::npos) << m;
  m = error("flow_rate_tip_speeds = [0.1]");
  EXPECT_NE(m.find("protocol.flow_rate_tip_speeds"), std::string::npos) << m;
  m = error("method = \"stability_vfr\"\nflow_rate_tip_speeds = [0.1, -0.01]");
  EXPECT_NE(m.find("> 0"), std::string::npos) << m;
  m = error("method = \"stablity\"");
  EXPECT_NE(m.find("protocol.method"), std::string::npos) << m;
  m = error("method = \"stability_vfr\"\n[[protocol.stages]]\nname = \"a\"\nhelix_angle_deg = 5.0\n"
            "duration = 1.0");
  EXPECT_NE(m.find("one or the other"), std::string::npos) << m;
  // A stage named like the piston's or the shear head's phases would vanish from the energy
  // gradient and the report (core/trace_phase.hpp): refused.
  for (const char* name : {"piston_fast", "preshear_a", "shear_1"}) {
    m = error(std::string("[[protocol.stages]]\nname = \"") + name +
              "\"\nhelix_angle_deg = 5.0\nduration = 1.0");
    EXPECT_NE(m.find("protocol.stages[0].name"), std::string::npos) << m;
    EXPECT_NE(m.find("must not begin with piston_, preshear_ or shear_"), std::string::npos) << m;
  }
  EXPECT_TRUE(ft4dem::is_traverse_phase("shearing_down"));
  EXPECT_FALSE(ft4dem::is_traverse_phase("shear_3000Pa"));
}

TEST(Ft4Programme, IndicesAProgrammeCannotFormAreKnownFromItsConfiguration) {
  // What `ft4dem calibrate` checks before it runs a measurement that is one of the indices.
  EXPECT_TRUE(ft4dem::ft4::indices_not_formed(
                  config_of("full", tiny_with_protocol("method = \"stability_vfr\"")))
                  .empty());
  const auto stages = ft4dem::ft4::indices_not_formed(config_of("stages", ft4test::tiny_config()));
  ASSERT_EQ(stages.size(), 5u);
  EXPECT_NE(stages.at("SI").find("method = \"stages\""), std::string::npos) << stages.at("SI");
  EXPECT_NE(stages.at("CBD").find("stability_vfr"), std::string::npos);
  const auto two = ft4dem::ft4::indices_not_formed(
      config_of("two", tiny_with_protocol("method = \"stability_vfr\"\nstability_tests = 2\n"
                                          "flow_rate_tip_speeds = [0.1, 0.04]")));
  EXPECT_EQ(two.size(), 4u);  // BFE, SI, SE and FRI; CBD is always formed
  EXPECT_EQ(two.count("CBD"), 0u);
  EXPECT_NE(two.at("SI").find("stability_tests = 2"), std::string::npos) << two.at("SI");
  EXPECT_NE(two.at("FRI").find("ends at 0.01 m/s"), std::string::npos) << two.at("FRI");
}

TEST(Ft4Programme, IndicesFollowTheirDefinitions) {
  const auto c = config_of("ix", tiny_with_protocol("method = \"stability_vfr\"\nconditioning = false"));
  ASSERT_EQ(c.stages.size(), 22u);
  std::vector<ft4dem::ft4::StageResult> r(c.stages.size());
  for (std::size_t k = 0; k < r.size(); ++k) {
    r[k].name = c.stages[k].name;
    r[k].energy = 0.01 * (k + 1) + (c.stages[k].direction > 0 ? 0.5 : 0.0);
  }
  auto down = [&](int t) { return r[2 * (t - 1)].energy; };
  auto up = [&](int t) { return r[2 * (t - 1) + 1].energy; };
  const double mass = 0.05, volume = 2e-5;
  const auto ix = ft4dem::ft4::stability_vfr_indices(c, r, mass, volume);
  ASSERT_TRUE(ix.bfe && ix.si && ix.fri && ix.se && ix.se_per_mass);
  EXPECT_EQ(*ix.bfe, down(7));
  EXPECT_EQ(*ix.si, down(7) / down(1));
  EXPECT_EQ(*ix.fri, down(11) / down(8));
  EXPECT_EQ(*ix.se, 0.5 * (up(6) + up(7)));
  EXPECT_NEAR(*ix.se_per_mass, 0.5 * (up(6) + up(7)) * 1000.0 / (mass * 1000.0), 1e-15);
  EXPECT_DOUBLE_EQ(ix.cbd, mass / volume);
  EXPECT_TRUE(ix.not_formed.empty());
  ASSERT_EQ(ix.tests.size(), 11u);
  EXPECT_EQ(ix.tests[9].series, "flow_rate");
  EXPECT_DOUBLE_EQ(ix.tests[9].tip_speed, 0.04);

  // Shortened: three stability tests and no 10 mm/s test form none of BFE, SI, SE, FRI.
  const auto s = config_of("ix_short", tiny_with_protocol(
      "method = \"stability_vfr\"\nconditioning = false\nstability_tests = 3\n"
      "flow_rate_tip_speeds = [0.1, 0.04]"));
  std::vector<ft4dem::ft4::StageResult> rs(s.stages.size());
  for (std::size_t k = 0; k < rs.size(); ++k) rs[k].energy = 1.0 + k;
  const auto is = ft4dem::ft4::stability_vfr_indices(s, rs, mass, volume);
  EXPECT_FALSE(is.bfe || is.si || is.fri || is.se || is.se_per_mass);
  for (const char* k : {"BFE", "SI", "SE", "FRI"}) EXPECT_EQ(is.not_formed.count(k), 1u) << k;
  EXPECT_NE(is.not_formed.at("SI").find("3 stability tests"), std::string::npos);
  EXPECT_NE(is.not_formed.at("FRI").find("0.01 m/s"), std::string::npos);
  // Shortened the other way: the flow rate series 100 -> 10 mm/s alone still forms FRI.
  const auto f = config_of("ix_fri", tiny_with_protocol(
      "method = \"stability_vfr\"\nconditioning = false\nstability_tests = 1\n"
      "flow_rate_tip_speeds = [0.1, 0.01]"));
  std::vector<ft4dem::ft4::StageResult> rf(f.stages.size());
  for (std::size_t k = 0; k < rf.size(); ++k) rf[k].energy = 1.0 + k;
  const auto fi = ft4dem::ft4::stability_vfr_indices(f, rf, mass, volume);
  ASSERT_TRUE(fi.fri.has_value());
  EXPECT_EQ(*fi.fri, rf[4].energy / rf[2].energy);
}

TEST(Ft4Programme, TinyRunFormsTheIndicesFromItsOwnStageEnergies) {
  // Seven stability tests and the 100 -> 10 mm/s flow rate pair, no conditioning, a steep helix
  // so that short strokes go deep (20 deg, 0.4 s at 100 mm/s: 13.7 mm of travel, as deep as the
  // tiny reference run's strokes; strokes of 2-4 mm at 5 deg only scrape the surface once).
  const std::string text = tiny_with_protocol(
      "method = \"stability_vfr\"\nconditioning = false\nhelix_angle_deg = 20.0\n"
      "stroke_duration = 0.4\n"
      "flow_rate_tip_speeds = [0.1, 0.01]", 0.0);
  const fs::path d = fs::path(TMP) / "programme";
  fs::remove_all(d);
  ft4dem::ft4::RunOptions o;
  o.progress = false;
  o.threads = 1;
  ft4dem::ft4::run_ft4(config_of("programme", text), d.string(), o);
  const json s = json::parse(ft4test::slurp((d / "summary.json").string()));
  std::map<std::string, double> e;
  for (const auto& st : s["stages"]) e[st["name"]] = st["energy_J"];
  ASSERT_EQ(e.size(), 18u);
  for (const auto& [name, energy] : e) {
    EXPECT_TRUE(std::isfinite(energy)) << name;
    if (name.find("_down") != std::string::npos) {
      EXPECT_GT(energy, 0.0) << name;
    }
  }
  const json& p = s["programme"];
  EXPECT_EQ(p["SI"].get<double>(), e["test_7_down"] / e["test_1_down"]);
  EXPECT_EQ(p["FRI"].get<double>(), e["test_9_down"] / e["test_8_down"]);
  EXPECT_EQ(p["BFE_J"].get<double>(), e["test_7_down"]);
  EXPECT_EQ(p["SE_J"].get<double>(), 0.5 * (e["test_6_up"] + e["test_7_up"]));
  const double grams = s["bed_mass_kg"].get<double>() * 1000.0;
  EXPECT_EQ(p["SE_mJ_per_g"].get<double>(), p["SE_J"].get<double>() * 1000.0 / grams);
  EXPECT_EQ(p["CBD_kg_per_m3"].get<double>(), s["bulk_density_kg_per_m3"].get<double>());
  // The top-level numbers are the programme's.
  EXPECT_EQ(s["BFE_J"].get<double>(), p["BFE_J"].get<double>());
  EXPECT_EQ(s["SE_J"].get<double>(), p["SE_J"].get<double>());
  EXPECT_TRUE(p["not_formed"].empty());
  ASSERT_EQ(p["tests"].size(), 9u);
  EXPECT_EQ(p["tests"][8]["tip_speed_m_per_s"].get<double>(), 0.01);
  EXPECT_EQ(p["tests"][8]["down_J"].get<double>(), e["test_9_down"]);
  // The energy gradient of every stroke, from trace.csv.
  const auto g = ft4dem::ft4::energy_gradient((d / "trace.csv").string());
  EXPECT_EQ(ft4test::slurp((d / "energy_gradient.csv").string()),
            ft4dem::ft4::energy_gradient_csv(g, 0.001));
  std::map<std::string, int> bins;
  for (const auto& x : g) ++bins[x.stage];
  EXPECT_EQ(bins.size(), 18u);
}

TEST(Ft4EnergyGradient, QuadraticEnergyGivesTheLinearGradientAtEachBinCentre) {
  // A down stroke from h = 30 mm at 0.1 mm per trace row against a force rising linearly with
  // depth, F = k (h0 - h): E = k (h0 - h)^2 / 2, so over a bin dE/dh is k (h0 - h_centre)
  // exactly; then an up stroke at a constant 2 N.
  const double h0 = 0.030, k = 500.0, dh = 1e-4;
  std::ostringstream t;
  t.precision(17);
  t << "# units\nt,phase,blade_height,F,T,E\n";
  for (int i = 1; i <= 100; ++i) {
    const double h = h0 - i * dh;
    t << i * 1e-3 << ",down," << h << ",0,0," << 0.5 * k * (h0 - h) * (h0 - h) << '\n';
  }
  for (int i = 1; i <= 50; ++i)
    t << 0.1 + i * 1e-3 << ",up," << h0 - 100 * dh + i * dh << ",2,0," << 2.0 * i * dh << '\n';
  const std::string path = ft4test::write_text(TMP + "/synthetic_trace.csv", t.str());
  const auto g = ft4dem::ft4::energy_gradient(path, 0.001);
  ASSERT_EQ(g.size(), 15u);  // 10 bins down, 5 up
  for (int b = 0; b < 10; ++b) {
    EXPECT_EQ(g[b].stage, "down");
    EXPECT_NEAR(g[b].height, 0.0295 - 0.001 * b, 1e-12);
    EXPECT_NEAR(g[b].gradient, k * (h0 - g[b].height), 1e-9) << b;
  }
  for (int b = 10; b < 15; ++b) {
    EXPECT_EQ(g[b].stage, "up");
    EXPECT_NEAR(g[b].gradient, 2.0, 1e-9);
  }
  const std::string csv = ft4dem::ft4::energy_gradient_csv(g, 0.001);
  EXPECT_NE(csv.find("mJ/mm"), std::string::npos);
  EXPECT_NE(csv.find("\nstage,blade_height,energy_gradient\n"), std::string::npos);
  // A malformed row is named with its line.
  const std::string bad = ft4test::write_text(TMP + "/bad_trace.csv",
                                              "t,phase,blade_height,F,T,E\n0.001,down,x,0,0,0\n");
  const std::string m = ft4test::input_error_of([&] { ft4dem::ft4::energy_gradient(bad); });
  EXPECT_NE(m.find("bad_trace.csv:2"), std::string::npos) << m;
}
