#pragma once
// The scratch folder of one test process, TEST_TMP_BASE/run.<pid> (tmp_dir), and a folder that
// the test processes of one build share (shared_dir). CTest runs the tests of a binary as
// separate processes in parallel (`ctest -j`), so a folder shared by two tests would let one
// truncate a file the other is reading. Folders of processes that have ended are removed when
// a new process first asks for its own.
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace ft4test {

inline const std::string& tmp_dir() {
  static const std::string dir = [] {
    namespace fs = std::filesystem;
    const fs::path base = TEST_TMP_BASE;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(base, ec)) {
      const std::string name = e.path().filename().string();
      if (name.rfind("run.", 0) != 0) continue;
      const pid_t pid = static_cast<pid_t>(std::atol(name.c_str() + 4));
      if (pid > 0 && ::kill(pid, 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
    }
    const fs::path mine = base / ("run." + std::to_string(::getpid()));
    fs::create_directories(mine);
    return mine.string();
  }();
  return dir;
}

/// TEST_TMP_BASE/<name>.<build>, where <build> is the modification time of `built_from` (the
/// binary whose output the folder holds): a result computed once and shared by the test
/// processes of one build, never reused after a rebuild. The caller fills it by renaming a
/// finished folder into place; folders of other builds are removed here.
inline std::filesystem::path shared_dir(const std::string& name, const std::string& built_from) {
  namespace fs = std::filesystem;
  const auto built = fs::last_write_time(built_from).time_since_epoch().count();
  const fs::path d = fs::path(TEST_TMP_BASE) / (name + "." + std::to_string(built));
  if (fs::exists(d)) return d;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(TEST_TMP_BASE, ec))
    if (e.path().filename().string().rfind(name + ".", 0) == 0 && e.path() != d)
      fs::remove_all(e.path(), ec);
  return d;
}

}  // namespace ft4test
