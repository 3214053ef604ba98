// A stand-in for `ft4dem run CONFIG --out DIR --threads T --quiet` in the runner tests:
// writes DIR/summary.json whose BFE is a fixed function of the configuration's numbers.
//   [fake] sleep_s = 0.2     in the configuration: sleep before finishing
//   FAKE_FAIL=003,005        fail (exit 3) in those point folders
//   FAKE_LOG=path            append "folder rank threads running" for each run, where
//                            `running` counts the fake runs alive at its start (each one
//                            holds a file in path.running/ while it runs)
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

namespace {
double weight = 0;
int count = 0;
void walk(const toml::node& n) {
  if (const auto* t = n.as_table()) {
    for (const auto& [k, v] : *t) walk(v);
  } else if (const auto* a = n.as_array()) {
    for (const auto& v : *a) walk(v);
  } else if (auto d = n.value<double>()) {
    ++count;
    weight += count * std::log10(1.0 + std::fabs(*d)) * 0.01;
  }
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 5 || std::string(argv[1]) != "run" || std::string(argv[3]) != "--out") {
    std::cerr << "fake_runner: usage: run CONFIG --out DIR --threads T --quiet\n";
    return 2;
  }
  const std::string config = argv[2], dir = argv[4];
  int threads = 0;
  for (int i = 5; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--threads") threads = std::atoi(argv[i + 1]);
  toml::table t;
  try {
    t = toml::parse_file(config);
  } catch (const std::exception& e) {
    std::cerr << "fake_runner: " << e.what() << "\n";
    return 2;
  }
  const std::string folder = std::filesystem::path(dir).filename().string();
  std::cout << "fake run of " << folder << " with " << threads << " threads\n";
  std::filesystem::path alive;
  if (const char* log = std::getenv("FAKE_LOG")) {
    // Mark this run alive, then count the marks: a mark seen belongs to a run that was
    // alive at the same moment as this one, so the count never exceeds the true concurrency.
    const std::filesystem::path running = std::string(log) + ".running";
    std::error_code ec;
    std::filesystem::create_directories(running, ec);
    alive = running / (folder + "." + std::to_string(::getpid()));
    std::ofstream(alive) << "alive\n";
    int alive_now = 0;
    for (const auto& e : std::filesystem::directory_iterator(running, ec))
      alive_now += e.is_regular_file(ec);
    const char* rank = std::getenv("FT4DEM_STUDY_RANK");
    const std::string line = folder + " " + (rank ? rank : "-") + " " + std::to_string(threads) +
                             " " + std::to_string(alive_now) + "\n";
    const int fd = ::open(log, O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      [[maybe_unused]] auto n = ::write(fd, line.data(), line.size());
      ::close(fd);
    }
  }
  const double sleep_s = t["fake"]["sleep_s"].value_or(0.0);
  std::this_thread::sleep_for(std::chrono::duration<double>(sleep_s));
  if (!alive.empty()) {
    std::error_code ec;
    std::filesystem::remove(alive, ec);
  }
  if (const char* fail = std::getenv("FAKE_FAIL")) {
    std::stringstream ss(fail);
    for (std::string f; std::getline(ss, f, ',');)
      if (f == folder) {
        std::cerr << "fake_runner: simulation unstable: particle 7 left the vessel\n";
        return 3;
      }
  }
  walk(t);
  nlohmann::json j;
  j["status"] = "ok";
  j["BFE_J"] = 0.1 + weight;
  j["SE_J"] = (0.1 + weight) / 3;
  j["bed_mass_kg"] = 0.0123;
  j["particles"] = 1000;
  j["wall_time_s"] = sleep_s;
  j["threads"] = threads;
  const std::string tmp = dir + "/summary.json.tmp";
  std::ofstream(tmp) << j.dump(2) << "\n";
  std::filesystem::rename(tmp, dir + "/summary.json");
  return 0;
}
