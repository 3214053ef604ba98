// A stand-in for `ft4dem run CONFIG --out DIR --threads T --quiet` behind the study runner in
// the calibration command's tests: DIR/summary.json holds the stand-in's two quantities
// (tests/calibrate/stand_in.hpp, function smooth2, replicate 0) at the configuration's
// interactions[0].friction and rolling_friction, with the bed noise of its bed.seed; its
// "programme" object holds the second quantity again as "SI" (a nested key to measure).
//   CALIB_FAKE_SLEEP=0.2     sleep before finishing (s)
//   CALIB_FAKE_FAIL=003,005  fail (exit 3) in those point folders
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#include "stand_in.hpp"

int main(int argc, char** argv) {
  if (argc < 5 || std::string(argv[1]) != "run" || std::string(argv[3]) != "--out") {
    std::cerr << "calib_fake_runner: usage: run CONFIG --out DIR --threads T --quiet\n";
    return 2;
  }
  const std::string config = argv[2], dir = argv[4];
  toml::table t;
  try {
    t = toml::parse_file(config);
  } catch (const std::exception& e) {
    std::cerr << "calib_fake_runner: " << e.what() << "\n";
    return 2;
  }
  const auto mu_s = t["interactions"][0]["friction"].value<double>();
  const auto mu_r = t["interactions"][0]["rolling_friction"].value<double>();
  const auto seed = t["bed"]["seed"].value<long>();
  if (!mu_s || !mu_r || !seed) {
    std::cerr << "calib_fake_runner: " << config << " lacks interactions[0].friction, rolling_friction or bed.seed\n";
    return 2;
  }
  if (const char* s = std::getenv("CALIB_FAKE_SLEEP"))
    std::this_thread::sleep_for(std::chrono::duration<double>(std::atof(s)));
  const std::string folder = std::filesystem::path(dir).filename().string();
  if (const char* fail = std::getenv("CALIB_FAKE_FAIL")) {
    std::stringstream ss(fail);
    for (std::string f; std::getline(ss, f, ',');)
      if (f == folder) {
        std::cerr << "calib_fake_runner: simulation unstable: particle 7 left the vessel\n";
        return 3;
      }
  }
  const auto y = standin::simulate(standin::Function::smooth2, {*mu_s, *mu_r}, *seed, 0);
  const double mass_kg = 0.1;
  nlohmann::json j;
  j["status"] = "ok";
  j["BFE_mJ_per_g"] = y[0];
  j["SE_mJ_per_g"] = y[1];
  j["BFE_J"] = y[0] * mass_kg;  // mJ/g x 100 g / 1000
  j["SE_J"] = y[1] * mass_kg;
  j["bed_mass_kg"] = mass_kg;
  j["programme"] = {{"method", "stability_vfr"}, {"SI", y[1]}, {"not_formed", nlohmann::json::object()}};
  j["particles"] = 1000;
  j["wall_time_s"] = 0.0;
  const std::string tmp = dir + "/summary.json.tmp";
  std::ofstream(tmp) << j.dump(2) << "\n";
  std::filesystem::rename(tmp, dir + "/summary.json");
  return 0;
}
