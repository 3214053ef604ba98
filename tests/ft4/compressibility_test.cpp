// The compressibility test (protocol.method = "compressibility", src/ft4/piston.*): its
// configuration and bad input, a tiny conditioned and split bed pressed by the stress-controlled
// piston to three set points (each held within 2% of its set point with an overshoot below 10%,
// the compressibility rising with the stress), and a run killed in the piston's hold that
// resumes to the uninterrupted run's results.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "ft4/config.hpp"
#include "tiny_config.hpp"
#include "../common/input_error.hpp"
#include "../common/run_cli.hpp"
#include "../common/tmp_dir.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {
const std::string TMP = ft4test::tmp_dir();
using ft4test::slurp;

/// The tiny bed (420 spheres of 5 mm, split at 30 mm) with the compressibility method: one
/// conditioning cycle of 1.5 s strokes, the split, then set points of 1, 2 and 4 kPa.
std::string tiny_compressibility(const std::string& extra = "", bool conditioning = true,
                                 const std::string& stresses = "[1000.0, 2000.0, 4000.0]") {
  std::string t = ft4test::tiny_config();
  // Split lower than the other tiny runs: the conditioning settles this bed below 30 mm.
  t.replace(t.find("split_height = 0.030"), 20, "split_height = 0.025");
  const auto at = t.find("[protocol]\n");
  const auto end = t.find("[output]");
  return t.replace(at, end - at,
                   "[protocol]\nmethod = \"compressibility\"\nstroke_duration = 1.5\n"
                   "conditioning = " + std::string(conditioning ? "true" : "false") +
                       "\n\n[compressibility]\nstresses = " + stresses + "\n" + extra +
                       "\n");
}

ft4dem::ft4::Ft4Config config_of(const std::string& name, const std::string& text) {
  return ft4dem::ft4::read_ft4_config(ft4test::write_text(TMP + "/" + name + ".toml", text));
}

std::vector<std::string> run_args(const std::string& cfg, const fs::path& out) {
  return {FT4DEM_BINARY, "run", cfg, "--out", out.string(), "--quiet", "--threads", "1"};
}

std::string summary_sans_wall(const fs::path& dir) {
  json j = json::parse(slurp((dir / "summary.json").string()));
  j.erase("wall_time_s");
  return j.dump();
}
}  // namespace

TEST(Ft4Compressibility, ConfigurationDefaultsResolvedAndBadInput) {
  const auto c = config_of("cps", tiny_compressibility());
  EXPECT_EQ(c.protocol_method, "compressibility");
  ASSERT_EQ(c.stages.size(), 2u);  // the conditioning cycle
  EXPECT_EQ(c.stages[0].name, "conditioning_down");
  EXPECT_LT(c.stages[0].helix_angle_deg, 0.0);
  EXPECT_TRUE(c.split_after_conditioning());
  EXPECT_EQ(c.compression.stresses, (std::vector<double>{1000.0, 2000.0, 4000.0}));
  EXPECT_DOUBLE_EQ(c.compression.band, 0.1);
  EXPECT_EQ(c.piston_material(), "blade");
  const std::string r = ft4dem::ft4::resolved_toml(c);
  EXPECT_NE(r.find("[compressibility]"), std::string::npos) << r;
  EXPECT_EQ(ft4dem::ft4::resolved_toml(config_of("cps_again", r)), r);
  EXPECT_FALSE(config_of("cps_nocond", tiny_compressibility("", false)).split_after_conditioning());

  auto error = [&](const std::string& extra) {
    return ft4test::input_error_of([&] { config_of("cps_bad", tiny_compressibility(extra)); });
  };
  std::string m = ft4test::input_error_of(
      [&] { config_of("cps_bad1", tiny_compressibility("", true, "[2000.0, 1000.0]")); });
  EXPECT_NE(m.find("compressibility.stresses"), std::string::npos) << m;
  EXPECT_NE(m.find("increasing"), std::string::npos) << m;
  m = ft4test::input_error_of([&] {
    config_of("cps_bad2", "[compressibility]\nstresses = [1000.0]\n" + ft4test::tiny_config());
  });
  EXPECT_NE(m.find("method = \"compressibility\" only"), std::string::npos) << m;
  m = error("band = 0.0");
  EXPECT_NE(m.find("compressibility.band"), std::string::npos) << m;
  m = error("hold_time_min = 1.0\nhold_time_max = 0.5");
  EXPECT_NE(m.find("hold_time_max"), std::string::npos) << m;
  m = error("piston_material = \"unobtainium\"");
  EXPECT_NE(m.find("is not a [materials] entry"), std::string::npos) << m;
  m = error("max_speeed = 0.01");
  EXPECT_NE(m.find("unknown key"), std::string::npos) << m;
}

// The whole method on the tiny bed. Each set point: the mean normal stress over the last window
// within 2% of it, the largest 1 ms mean stress (overshoot) below 110% of it; the later set
// points held by the creep criterion (this soft cohesive bed still creeps after 2 s at the
// first); the bed's height falls and its compressibility rises with the stress; the reference
// height is the split height (the split came after the conditioning: spheres were removed);
// the mean contact overlap grows with the stress (Hertz).
TEST(Ft4Compressibility, TinyBedHoldsEachSetPointAndCompressesMoreUnderMoreStress) {
  const fs::path d = fs::path(TMP) / "cps_run";
  fs::remove_all(d);
  const std::string cfg = ft4test::write_text(TMP + "/cps_run.toml", tiny_compressibility());
  const auto r = ft4test::run_cli(run_args(cfg, d), d.string() + ".log");
  ASSERT_EQ(r.code, 0) << r.output;
  const json j = json::parse(slurp((d / "summary.json").string()));
  const json& c = j.at("compressibility");
  EXPECT_DOUBLE_EQ(c.at("reference_height_m").get<double>(), 0.025);
  EXPECT_DOUBLE_EQ(j.at("bed_height_m").get<double>(), 0.025);
  EXPECT_LT(j.at("particles").get<long>(), j.at("particles_inserted").get<long>());
  const double hs = c.at("surface_height_m");
  EXPECT_GT(hs, 0.025 - 0.0025);
  EXPECT_LT(hs, 0.025 + 0.0025 + 0.001);
  ASSERT_EQ(c.at("points").size(), 3u);
  double previous_cps = -1e300, previous_h = 1e300, previous_overlap = 0.0;
  for (const json& p : c.at("points")) {
    const double set = p.at("set_stress_Pa"), s = p.at("normal_stress_Pa");
    SCOPED_TRACE(p.at("name").get<std::string>());
    if (set > 1000.0) {
      EXPECT_TRUE(p.at("converged").get<bool>());
    }
    EXPECT_NEAR(s, set, 0.02 * set);
    EXPECT_LT(p.at("peak_stress_Pa").get<double>(), 1.10 * set);
    EXPECT_LT(p.at("overshoot_percent").get<double>(), 10.0);
    EXPECT_GT(p.at("compressibility_percent").get<double>(), previous_cps);
    EXPECT_GT(p.at("compressibility_from_surface_percent").get<double>(), 0.0);
    EXPECT_LT(p.at("height_m").get<double>(), previous_h);
    EXPECT_GT(p.at("mean_overlap_m").get<double>(), previous_overlap);
    EXPECT_GT(p.at("work_J").get<double>(), 0.0);
    previous_cps = p.at("compressibility_percent");
    previous_h = p.at("height_m");
    previous_overlap = p.at("mean_overlap_m");
  }
  // The trace has the conditioning strokes and the piston's phases; the energy gradient only
  // the strokes.
  const std::string trace = slurp((d / "trace.csv").string());
  for (const char* phase : {",conditioning_down,", ",conditioning_up,", ",piston_1000Pa,",
                            ",piston_4000Pa,"})
    EXPECT_NE(trace.find(phase), std::string::npos) << phase;
  EXPECT_NE(trace.find("piston face's height"), std::string::npos);
  const std::string gradient = slurp((d / "energy_gradient.csv").string());
  EXPECT_NE(gradient.find("conditioning_down"), std::string::npos);
  EXPECT_EQ(gradient.find("piston"), std::string::npos);
}

// Killed (SIGKILL) while the piston holds its second and then its third set point, and
// resumed each time: trace.csv and summary.json (wall time aside) equal the uninterrupted run's.
TEST(Ft4Compressibility, KilledDuringThePistonAndResumedGivesTheUninterruptedRun) {
  const fs::path dir = fs::path(TMP) / "cps_kill";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::string text = tiny_compressibility("", false);
  text.replace(text.find("checkpoint_interval = "), std::string("checkpoint_interval = ").size(),
               "checkpoint_interval = 0.02 #");
  const std::string cfg = ft4test::write_text((dir / "c.toml").string(), text);
  const fs::path ref = dir / "ref";
  const auto r = ft4test::run_cli(run_args(cfg, ref), (dir / "ref.log").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string trace = slurp((ref / "trace.csv").string()), summary = summary_sans_wall(ref);
  const fs::path out = dir / "killed";
  int kills = 0;
  for (const char* phase : {",piston_2000Pa,", ",piston_4000Pa,"}) {
    const pid_t pid = ft4test::spawn_cli(run_args(cfg, out), out.string() + ".log");
    ASSERT_GT(pid, 0);
    bool seen = false;
    for (int k = 0; k < 6000 && !seen; ++k) {  // up to 120 s
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      seen = fs::exists(out / "checkpoint.bin") &&
             slurp((out / "trace.csv").string()).find(phase) != std::string::npos;
    }
    ASSERT_TRUE(seen) << phase << " never reached";
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // a few checkpoints into it
    kill(pid, SIGKILL);
    const int code = ft4test::wait_code(pid);
    if (code == 128 + 9) ++kills;
  }
  EXPECT_GE(kills, 1) << "the run finished before it could be killed";
  // Without --quiet, so that the log says it resumed (a fresh start would give the same files).
  std::vector<std::string> args = run_args(cfg, out);
  args.erase(std::find(args.begin(), args.end(), "--quiet"));
  const auto again = ft4test::run_cli(args, out.string() + ".log");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("resuming from"), std::string::npos) << again.output;
  EXPECT_EQ(slurp((out / "trace.csv").string()), trace);
  EXPECT_EQ(summary_sans_wall(out), summary);
}
