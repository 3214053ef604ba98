// `ft4dem calibrate` end to end, the binary run as a user runs it, with calib_fake_runner (the
// stand-in's smooth2 function plus its bed noise) in place of `ft4dem run` behind the study
// runner: a calibration that writes calibration.json and a best estimate that reads as a run
// configuration; one killed (SIGKILL) part-way and resumed, one run as array tasks
// (--prepare, --point), one under mpirun: each ends with the same posterior as the
// uninterrupted run. And --surrogate eq14 on a finished folder runs nothing.
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "../common/run_cli.hpp"
#include "../common/tmp_dir.hpp"
#include "../ft4/tiny_config.hpp"
#include "ft4/config.hpp"
#include "stand_in.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string RUNNER_ENV = std::string("FT4DEM_STUDY_RUNNER=") + CALIB_FAKE_RUNNER;

/// A calibration of the stand-in (replicate 0's truth and measurement) on the tiny FT4 base:
/// 2 parameters, 16 simulations, 8 of them the initial design, batches of 4.
std::string make_calibration(const std::string& name, const std::string& extra = "") {
  const std::string dir = ft4test::tmp_dir() + "/" + name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  ft4test::write_text(dir + "/base.toml", ft4test::tiny_config());
  const auto y = standin::measure(standin::Function::smooth2, standin::truth_of(standin::Function::smooth2, 0), 0);
  std::ostringstream os;
  os.precision(17);
  os << "description = \"stand-in, replicate 0\"\nbase = \"base.toml\"\n"
     << "[[parameters]]\nname = \"mu_s\"\nkey = \"interactions[0].friction\"\nlow = 0.05\nhigh = 0.5\n"
     << "[[parameters]]\nname = \"mu_r\"\nkey = \"interactions[0].rolling_friction\"\nlow = 0.05\nhigh = 0.45\n"
     << "[[measurements]]\nkey = \"BFE_mJ_per_g\"\nvalue = " << y[0] << "\nsd = " << standin::MEASUREMENT_SD[0] << "\n"
     << "[[measurements]]\nkey = \"SE_mJ_per_g\"\nvalue = " << y[1] << "\nsd = " << standin::MEASUREMENT_SD[1] << "\n"
     << "[budget]\ntotal = 16\ninitial = 8\nbatch = 4\n"
     << "[mcmc]\nwarmup = 500\nsamples = 1000\n"
     << extra;
  ft4test::write_text(dir + "/cal.toml", os.str());
  return dir;
}

std::vector<std::string> calibrate_args(const std::string& dir, const std::vector<std::string>& more = {},
                                        const std::string& file = "cal.toml") {
  std::vector<std::string> a = {FT4DEM_EXE, "calibrate", dir + "/" + file, "--out", dir + "/out"};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

json read_json(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  if (!in.good()) return json();
  return json::parse(in);
}

int summaries(const std::string& out) {
  int n = 0;
  if (!fs::exists(out + "/points")) return 0;
  for (const auto& d : fs::directory_iterator(out + "/points")) n += fs::exists(d.path() / "summary.json");
  return n;
}

/// What must not depend on how the calibration was run: the simulations' parameters, seeds and
/// results, the rounds and the posterior (folders, paths, wall times and the acquisition's
/// shares of rounds proposed by an earlier process may differ).
json outcome(const json& c) {
  json o;
  o["simulations"] = json::array();
  for (const auto& s : c.at("simulations"))
    o["simulations"].push_back({s.at("id"), s.at("round"), s.at("parameters"), s.at("seed"), s.value("results", json())});
  // A round's acquisition shares are known only to the process that proposed its next batch.
  o["rounds"] = c.at("rounds");
  for (auto& r : o["rounds"]) {
    r.erase("surrogate_share_before_next");
    r.erase("surrogate_share_after_next");
  }
  o["posterior"] = c.at("posterior");
  o["surrogates"] = c.at("surrogates");
  o["stop_reason"] = c.at("stop_reason");
  return o;
}

/// The first place two JSON values differ ("" when equal), for short failure messages.
std::string first_difference(const json& a, const json& b, const std::string& path = "") {
  if (a.type() != b.type()) return path + ": " + a.dump().substr(0, 200) + " vs " + b.dump().substr(0, 200);
  if (a.is_object()) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      if (!b.contains(it.key())) return path + "." + it.key() + ": missing in the second";
      const std::string d = first_difference(it.value(), b.at(it.key()), path + "." + it.key());
      if (!d.empty()) return d;
    }
    for (auto it = b.begin(); it != b.end(); ++it)
      if (!a.contains(it.key())) return path + "." + it.key() + ": missing in the first";
    return "";
  }
  if (a.is_array()) {
    if (a.size() != b.size()) return path + ": " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + " items";
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string d = first_difference(a[i], b[i], path + "[" + std::to_string(i) + "]");
      if (!d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : path + ": " + a.dump() + " vs " + b.dump();
}

/// The uninterrupted calibration of `dir` (--jobs 2).
json reference(const std::string& dir) {
  const auto r = ft4test::run_cli(calibrate_args(dir, {"--jobs", "2"}), dir + "/reference.log", {RUNNER_ENV});
  EXPECT_EQ(r.code, 0) << r.output;
  return read_json(dir + "/out/calibration.json");
}

}  // namespace

TEST(CalibrateCommand, RunsThroughTheStudyRunnerAndWritesARunnableBestEstimate) {
  const std::string dir = make_calibration("command");
  const auto r = ft4test::run_cli(calibrate_args(dir, {"--jobs", "2"}), dir + "/log.txt", {RUNNER_ENV});
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("Posterior ("), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("best.toml"), std::string::npos) << r.output;
  const json c = read_json(dir + "/out/calibration.json");
  ASSERT_TRUE(c.is_object());
  EXPECT_TRUE(c.at("finished").get<bool>());
  const auto& sims = c.at("simulations");
  EXPECT_GE(sims.size(), 8u);
  EXPECT_LE(sims.size(), 16u);
  EXPECT_EQ(summaries(dir + "/out"), static_cast<int>(sims.size()));
  for (const auto& s : sims) {
    ASSERT_EQ(s.at("status"), "ok") << s.dump();
    const json sum = read_json(s.at("folder").get<std::string>() + "/summary.json");
    EXPECT_EQ(s.at("results").at("BFE_mJ_per_g").get<double>(), sum.at("BFE_mJ_per_g").get<double>());
    EXPECT_EQ(s.at("results").at("SE_mJ_per_g").get<double>(), sum.at("SE_mJ_per_g").get<double>());
  }
  // The truth in each 95% interval, the estimates near it.
  const auto truth = standin::truth_of(standin::Function::smooth2, 0);
  const auto& est = c.at("posterior").at("estimates");
  ASSERT_EQ(est.size(), 2u);
  for (std::size_t j = 0; j < 2; ++j) {
    SCOPED_TRACE(est[j].dump());
    EXPECT_LE(est[j].at("lo95_u").get<double>(), truth[j]);
    EXPECT_GE(est[j].at("hi95_u").get<double>(), truth[j]);
    EXPECT_LT(std::fabs(est[j].at("map_u").get<double>() - truth[j]), 0.1);
  }
  // The best estimate is a run configuration ft4dem reads, with the posterior mode set.
  const std::string best = dir + "/out/best.toml";
  ASSERT_TRUE(fs::exists(best));
  const ft4dem::ft4::Ft4Config cfg = ft4dem::ft4::read_ft4_config(best);
  (void)cfg;
  const toml::table t = toml::parse_file(best);
  const auto map = c.at("posterior").at("map");
  EXPECT_DOUBLE_EQ(*t["interactions"][0]["friction"].value<double>(), map[0].get<double>());
  EXPECT_DOUBLE_EQ(*t["interactions"][0]["rolling_friction"].value<double>(), map[1].get<double>());

  // Again: everything is done, nothing runs, the same posterior.
  const auto again = ft4test::run_cli(calibrate_args(dir), dir + "/again.txt", {RUNNER_ENV});
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(first_difference(outcome(read_json(dir + "/out/calibration.json")), outcome(c)), "");

  // --surrogate eq14 from the finished folder: the Eq. 14 answer, no simulation.
  std::ifstream in(dir + "/cal.toml");
  std::stringstream text;
  text << in.rdbuf();
  ft4test::write_text(dir + "/eq14.toml", text.str() + "[design]\nreuse = \"out\"\n");
  const std::vector<std::string> eq14 = {FT4DEM_EXE, "calibrate", dir + "/eq14.toml", "--out", dir + "/eq14",
                                         "--surrogate", "eq14"};
  const auto e = ft4test::run_cli(eq14, dir + "/eq14.txt", {"FT4DEM_STUDY_RUNNER=/bin/false"});
  ASSERT_EQ(e.code, 0) << e.output;
  EXPECT_FALSE(fs::exists(dir + "/eq14/points"));
  const json ce = read_json(dir + "/eq14/calibration.json");
  EXPECT_EQ(ce.at("simulations").size(), sims.size());
  for (const auto& s : ce.at("simulations")) EXPECT_EQ(s.at("origin"), "reused");
  for (const auto& s : ce.at("surrogates")) EXPECT_EQ(s.at("kind"), "eq14");
}

TEST(CalibrateCommand, AProgrammeIndexIsReadFromTheRunsNestedSummary) {
  // The stand-in's second quantity measured as programme.SI (the fake runner writes it there as
  // well) on a stability_vfr base: the same numbers as SE_mJ_per_g at the top level, so the same
  // simulations and the same posterior.
  const std::string top = make_calibration("index_top");
  const std::string nested = make_calibration("index_nested");
  std::string base = ft4test::tiny_config();
  base.replace(base.find("[protocol]\n"), 11, "[protocol]\nmethod = \"stability_vfr\"\n");
  ft4test::write_text(nested + "/base.toml", base);
  std::string cal = ft4test::slurp(nested + "/cal.toml");
  const std::string se = "key = \"SE_mJ_per_g\"";
  cal.replace(cal.find(se), se.size(), "key = \"programme.SI\"");
  ft4test::write_text(nested + "/cal.toml", cal);
  const json a = reference(top), b = reference(nested);
  ASSERT_TRUE(b.is_object());
  EXPECT_EQ(b.at("simulations").size(), a.at("simulations").size());
  for (const auto& s : b.at("simulations")) EXPECT_TRUE(s.at("results").contains("programme.SI")) << s.dump();
  EXPECT_EQ(first_difference(a.at("posterior").at("estimates"), b.at("posterior").at("estimates")), "");
  EXPECT_EQ(a.at("posterior").at("map"), b.at("posterior").at("map"));
  // A stages base cannot form SI: refused before anything runs.
  ft4test::write_text(nested + "/base.toml", ft4test::tiny_config());
  const auto r = ft4test::run_cli(calibrate_args(nested, {}, "cal.toml"), nested + "/refused.log", {RUNNER_ENV});
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("\"programme.SI\" is an index that the base configuration"), std::string::npos)
      << r.output;
}

TEST(CalibrateCommand, KilledAndResumedEndsWithTheSamePosterior) {
  const std::string dir = make_calibration("killed");
  const json ref = reference(dir);
  fs::remove_all(dir + "/out");
  // Slow runs, killed (the whole process group) once the first sequential round has begun.
  const pid_t pid = ft4test::spawn_cli(calibrate_args(dir, {"--jobs", "2"}), dir + "/killed.txt",
                                       {RUNNER_ENV, "CALIB_FAKE_SLEEP=0.3"});
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (summaries(dir + "/out") < 10 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ::kill(pid, SIGKILL);
  ft4test::wait_code(pid);
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // its orphaned runs end
  const int done = summaries(dir + "/out");
  EXPECT_GE(done, 10);
  EXPECT_LT(done, static_cast<int>(ref.at("simulations").size())) << "killed too late to test a resume";
  const auto r = ft4test::run_cli(calibrate_args(dir, {"--jobs", "2"}), dir + "/resumed.txt", {RUNNER_ENV});
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(first_difference(outcome(read_json(dir + "/out/calibration.json")), outcome(ref)), "");
}

TEST(CalibrateCommand, ArrayTasksAndMpirunGiveTheSamePosterior) {
  const std::string dir = make_calibration("array");
  const json ref = reference(dir);
  fs::remove_all(dir + "/out");
  // The Slurm way: --prepare prints the round's points, array tasks run them (--point), again.
  int rounds = 0;
  for (; rounds < 10; ++rounds) {
    const auto p = ft4test::run_cli(calibrate_args(dir, {"--prepare", "--quiet"}), dir + "/prepare.txt", {RUNNER_ENV});
    ASSERT_EQ(p.code, 0) << p.output;
    std::istringstream ids(p.output);
    std::string list;
    std::getline(ids, list);
    if (list.empty()) break;
    // "a-b" or "a,b,c-d"
    std::vector<int> points;
    std::stringstream ls(list);
    for (std::string part; std::getline(ls, part, ',');) {
      const auto dash = part.find('-');
      const int a = std::stoi(part.substr(0, dash));
      const int b = dash == std::string::npos ? a : std::stoi(part.substr(dash + 1));
      for (int i = a; i <= b; ++i) points.push_back(i);
    }
    ASSERT_FALSE(points.empty()) << p.output;
    for (int i : points) {
      const auto t = ft4test::run_cli(calibrate_args(dir, {"--point", std::to_string(i), "--quiet"}),
                                      dir + "/task.txt", {RUNNER_ENV});
      ASSERT_EQ(t.code, 0) << t.output;
    }
  }
  EXPECT_GE(rounds, 2);
  EXPECT_EQ(first_difference(outcome(read_json(dir + "/out/calibration.json")), outcome(ref)), "");

  if (std::string(MPIRUN).empty()) GTEST_SKIP() << "no mpirun";
  fs::remove_all(dir + "/out");
  std::vector<std::string> a = {MPIRUN, "--allow-run-as-root", "--oversubscribe", "-np", "2", "-x", "FT4DEM_STUDY_RUNNER"};
  for (const auto& x : calibrate_args(dir, {"--jobs", "1"})) a.push_back(x);
  const auto m = ft4test::run_cli(a, dir + "/mpi.txt", {RUNNER_ENV});
  ASSERT_EQ(m.code, 0) << m.output;
  EXPECT_EQ(first_difference(outcome(read_json(dir + "/out/calibration.json")), outcome(ref)), "");
}
