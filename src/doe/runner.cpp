#include "doe/runner.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#ifdef FT4DEM_HAVE_MPI
#include <mpi.h>
#endif

#include "core/error.hpp"
#include "io/config.hpp"
#include "io/file_lock.hpp"

extern char** environ;

namespace ft4dem::doe {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// The last few non-empty lines of a log, on one line.
std::string log_tail(const std::string& path, std::size_t lines = 5) {
  std::istringstream in(read_text(path));
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    last.push_back(line);
    if (last.size() > lines) last.pop_front();
  }
  std::string s;
  for (const auto& l : last) s += (s.empty() ? "" : " | ") + l;
  if (s.size() > 600) s = "..." + s.substr(s.size() - 600);
  return s;
}

std::string csv_cell(const std::string& s) {
  std::string t = s;
  for (auto& c : t)
    if (c == '\n' || c == '\r') c = ' ';
  if (t.find_first_of(",\"") == std::string::npos) return t;
  std::string q = "\"";
  for (char c : t) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

const char* status_name(PointStatus s) {
  switch (s) {
    case PointStatus::ok: return "ok";
    case PointStatus::failed: return "failed";
    default: return "pending";
  }
}

nlohmann::json result_json(const PointResult& r, int exit_code) {
  nlohmann::json j;
  j["status"] = status_name(r.status);
  j["exit_code"] = exit_code;
  if (r.status == PointStatus::ok) {
    j["BFE_J"] = r.bfe_j;
    j["SE_J"] = r.se_j;
    j["bed_mass_kg"] = r.bed_mass_kg;
    j["particles"] = r.particles;
    j["wall_time_s"] = r.wall_time_s;
  } else {
    j["error"] = r.error;
  }
  return j;
}

PointResult result_from_json(const nlohmann::json& j) {
  PointResult r;
  const std::string st = j.value("status", "");
  if (st == "ok") {
    r.status = PointStatus::ok;
    r.bfe_j = j.at("BFE_J").get<double>();
    r.se_j = j.at("SE_J").get<double>();
    r.bed_mass_kg = j.at("bed_mass_kg").get<double>();
    r.particles = j.value("particles", 0L);
    r.wall_time_s = j.value("wall_time_s", 0.0);
  } else if (st == "failed") {
    r.status = PointStatus::failed;
    r.error = j.value("error", std::string("failed"));
  }
  return r;
}

/// Path of the program a child runs and its arguments.
std::vector<std::string> point_argv(const std::string& runner, const std::string& dir, int threads) {
  return {runner, "run", dir + "/config.toml", "--out", dir, "--threads", std::to_string(threads),
          "--quiet"};
}

/// Starts one point's run with stdout and stderr in log.txt; the child dies with us.
pid_t spawn_point(const std::string& runner, const std::string& dir, int threads, int rank) {
  const auto args = point_argv(runner, dir, threads);
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string v(*e);
    // The point is a plain process, not part of the MPI job the study may run in.
    if (v.rfind("OMPI_", 0) == 0 || v.rfind("PMIX_", 0) == 0 || v.rfind("PMI_", 0) == 0 ||
        v.rfind("FT4DEM_STUDY_RANK=", 0) == 0)
      continue;
    env.push_back(v);
  }
  env.push_back("FT4DEM_STUDY_RANK=" + std::to_string(rank));
  std::vector<char*> argv, envp;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  const std::string log = dir + "/log.txt";
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(errno));
  if (pid == 0) {
    // Only async-signal-safe calls between fork and exec.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
      ::close(fd);
    }
    const int in = ::open("/dev/null", O_RDONLY);
    if (in >= 0) {
      ::dup2(in, 0);
      ::close(in);
    }
    ::execve(argv[0], argv.data(), envp.data());
    const char msg[] = "ft4dem study: cannot execute the point runner\n";
    [[maybe_unused]] auto n = ::write(2, msg, sizeof msg - 1);
    ::_exit(127);
  }
  return pid;
}

/// After the child ended: the point's result, recorded in result.json.
PointResult finish_point(const std::string& dir, int wait_status) {
  PointResult r = read_point_result(dir);
  int code = -1;
  std::string why;
  if (WIFEXITED(wait_status)) {
    code = WEXITSTATUS(wait_status);
    if (code == 0 && r.status == PointStatus::ok) {
      write_file_atomic(dir + "/result.json", result_json(r, 0).dump(2) + "\n");
      return r;
    }
    if (code == 0) why = "the run exited 0 but left no summary.json with status ok";
    else if (code == 2) why = "bad input (exit 2)";
    else if (code == 3) why = "simulation failed (exit 3)";
    else if (code == 5) why = "an output could not be written (exit 5)";
    else if (code == 127) why = "cannot execute the point runner (exit 127)";
    else why = "exit code " + std::to_string(code);
  } else if (WIFSIGNALED(wait_status)) {
    why = std::string("killed by signal ") + std::to_string(WTERMSIG(wait_status)) + " (" +
          ::strsignal(WTERMSIG(wait_status)) + ")";
  } else {
    why = "ended abnormally";
  }
  r = PointResult{};
  r.status = PointStatus::failed;
  const std::string tail = log_tail(dir + "/log.txt");
  r.error = why + (tail.empty() ? "" : ": " + tail);
  write_file_atomic(dir + "/result.json", result_json(r, code).dump(2) + "\n");
  return r;
}

std::string duration_text(double s) {
  const long t = static_cast<long>(s + 0.5);
  std::ostringstream os;
  if (t >= 3600) os << t / 3600 << "h" << (t % 3600) / 60 << "m";
  else if (t >= 60) os << t / 60 << "m" << t % 60 << "s";
  else os << t << "s";
  return os.str();
}

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  return std::atoi(v);
}

#ifdef FT4DEM_HAVE_MPI
constexpr int TAG_REQUEST = 1;  // worker -> 0: a slot is free (payload ignored)
constexpr int TAG_WORK = 2;     // 0 -> worker: point id, or 0 = no more
constexpr int TAG_DONE = 3;     // worker -> 0: point id, then result.json text
#endif

/// The points of a study in this output folder, and where each stands.
class StudyState {
 public:
  StudyState(const PointSet& set, std::string out_dir, bool write_results)
      : out_(std::move(out_dir)), write_results_(write_results), folder_points_(set.folder_points) {
    points_ = set.points;
    table_ = design_table(set.study, points_);
    results_.resize(points_.size());
    for (std::size_t i = 0; i < points_.size(); ++i) index_[points_[i].id] = i;
  }
  int size() const { return static_cast<int>(points_.size()); }
  std::string dir(int id) const { return out_ + "/points/" + point_folder(id, folder_points_ ? folder_points_ : id); }
  bool has(int id) const { return index_.count(id) > 0; }
  const std::vector<DesignPoint>& points() const { return points_; }
  const DesignTable& table() const { return table_; }
  PointResult& result(int id) { return results_[index_.at(id)]; }
  void save_results() const {
    if (write_results_) write_file_atomic(out_ + "/results.csv", results_csv(table_, results_));
  }
  StudyOutcome outcome() const {
    StudyOutcome o;
    o.total = size();
    for (const auto& r : results_) {
      if (r.status == PointStatus::ok) ++o.ok;
      else if (r.status == PointStatus::failed) ++o.failed;
      else ++o.pending;
    }
    return o;
  }

 private:
  std::string out_;
  bool write_results_;
  std::vector<DesignPoint> points_;
  DesignTable table_;
  std::vector<PointResult> results_;
  int folder_points_;
  std::map<int, std::size_t> index_;  ///< point id -> position
};

/// Writes the design and each point's configuration; returns the ids still to run.
std::vector<int> prepare(const PointSet& set, StudyState& state, const std::string& out_dir,
                         int only_point, bool verbose) {
  const Study& study = set.study;
  check_base_exists(study);
  const toml::table base = io::parse_toml_file(study.base);
  check_factor_keys(base, study);
  fs::create_directories(out_dir + "/points");
  if (!set.description.empty()) {
    write_file_atomic(out_dir + "/design.csv", design_csv(state.table(), set.description));
    write_file_atomic(out_dir + "/design.txt", set.description);
  }
  std::vector<int> todo;
  for (const auto& p : state.points()) {
    if (only_point && p.id != only_point) continue;
    const std::string dir = state.dir(p.id);
    fs::create_directories(dir);
    const std::string text = toml_text(point_config(base, study, p));
    const std::string cfg = dir + "/config.toml";
    if (read_text(cfg) != text) {
      if (fs::exists(cfg) && (fs::exists(dir + "/summary.json") || fs::exists(dir + "/result.json"))) {
        if (verbose)
          std::cerr << "study: point " << p.id
                    << ": its configuration changed since it ran: running it again\n";
      }
      fs::remove(dir + "/summary.json");
      fs::remove(dir + "/result.json");
      write_file_atomic(cfg, text);
    }
    state.result(p.id) = read_point_result(dir);
    if (state.result(p.id).status != PointStatus::ok) todo.push_back(p.id);
  }
  return todo;
}

/// Progress of the whole study on stderr.
class Progress {
 public:
  Progress(bool on, int total) : on_(on), total_(total), start_(Clock::now()) {}
  void finished(double seconds) {
    sum_ += seconds;
    ++count_;
  }
  void print(const StudyOutcome& o, int running, int concurrency) const {
    if (!on_) return;
    std::cerr << "study: " << o.ok << "/" << total_ << " done, " << running << " running, "
              << o.failed << " failed";
    const int left = o.pending;
    if (count_ > 0 && left > 0) {
      const double avg = sum_ / count_;
      const int c = std::max(1, concurrency);
      const double eta = avg * ((left + c - 1) / c);
      std::cerr << ", ETA " << duration_text(eta);
    } else if (left > 0) {
      std::cerr << ", ETA --";
    }
    std::cerr << " (" << duration_text(std::chrono::duration<double>(Clock::now() - start_).count())
              << " elapsed)\n";
  }

 private:
  bool on_;
  int total_;
  Clock::time_point start_;
  double sum_ = 0;
  int count_ = 0;
};

struct Running {
  int id = 0;
  Clock::time_point start;
};

/// The lock of a study's folder (OUT/study.lock): held exclusively by a driver (`study`
/// without --point, rank 0 under MPI; `calibrate`'s rounds), shared by array tasks (--point N),
/// so that a second driver is refused while either runs, and array tasks run side by side.
std::unique_ptr<io::FileLock> take_folder_lock(const std::string& out_dir, bool array_task,
                                               bool verbose) {
  fs::create_directories(out_dir);
  std::string holder, stale;
  auto lock = io::FileLock::try_take(
      out_dir + "/study.lock", array_task ? io::FileLock::Mode::shared : io::FileLock::Mode::exclusive,
      "ft4dem study", &holder, &stale);
  if (!lock) {
    std::string who = io::lock_holder_words(holder);
    if (who.empty()) {
      // Shared holders (array tasks) write their names into the points they lock.
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(out_dir + "/points", ec)) {
        std::ifstream f(e.path() / "point.lock");
        std::stringstream t;
        t << f.rdbuf();
        who = io::lock_holder_words(t.str());
        if (!who.empty()) {
          who = "array tasks (--point), such as " + who + " running " + e.path().string();
          break;
        }
      }
      if (who.empty()) who = "array tasks (--point)";
    }
    throw InputError(out_dir + ": this study folder is in use by " + who +
                     (array_task ? ", a driver running every point"
                                 : "; two drivers on one folder would both write its points") +
                     ": wait until it ends, or use another --out");
  }
  if (!stale.empty() && verbose)
    std::cerr << "study: " << out_dir << "/study.lock was left by " << io::lock_holder_words(stale)
              << ", which ended without releasing it: taken over\n";
  return lock;
}

/// The lock of one point (OUT/points/NNN/point.lock), held by whichever process runs it (a
/// driver, an MPI rank, an array task) while its run lasts.
std::unique_ptr<io::FileLock> take_point_lock(const std::string& dir, bool verbose) {
  fs::create_directories(dir);
  std::string holder, stale;
  auto lock = io::FileLock::try_take(dir + "/point.lock", io::FileLock::Mode::exclusive,
                                     "ft4dem study, running this point", &holder, &stale);
  if (!lock)
    throw InputError(dir + ": this point is being run by " +
                     (holder.empty() ? std::string("another process") : io::lock_holder_words(holder)) +
                     ": wait until it ends");
  if (!stale.empty() && verbose)
    std::cerr << "study: " << dir << "/point.lock was left by " << io::lock_holder_words(stale)
              << ", which ended without releasing it: taken over\n";
  return lock;
}

using PointLocks = std::map<int, std::unique_ptr<io::FileLock>>;

/// Reaps local children that ended; calls `done(id, result, seconds)` for each.
template <class Done>
bool reap(std::map<pid_t, Running>& running, const StudyState& state, Done done) {
  bool any = false;
  for (auto it = running.begin(); it != running.end();) {
    int status = 0;
    const pid_t r = ::waitpid(it->first, &status, WNOHANG);
    if (r == it->first) {
      const double secs = std::chrono::duration<double>(Clock::now() - it->second.start).count();
      const int id = it->second.id;
      it = running.erase(it);
      done(id, finish_point(state.dir(id), status), secs);
      any = true;
    } else {
      ++it;
    }
  }
  return any;
}

void clear_point(const std::string& dir) {
  fs::remove(dir + "/summary.json");
  fs::remove(dir + "/result.json");
}

/// Rank 0 (or the only process): runs points locally and hands points to other ranks.
void run_master(StudyState& state, std::deque<int> todo, const RunnerOptions& opt,
                [[maybe_unused]] const MpiSession& mpi) {
  const std::string runner = point_runner();
  const int threads = threads_per_point(opt.threads, opt.jobs);
  std::map<pid_t, Running> running;
  PointLocks locks;
  Progress progress(opt.progress, state.size());
  int remote_out = 0;
  int workers_left = mpi.size() - 1;
  auto concurrency = [&] { return opt.jobs + std::max(0, mpi.size() - 1) * opt.jobs; };
  auto on_done = [&](int id, const PointResult& r, double secs) {
    locks.erase(id);
    state.result(id) = r;
    state.save_results();
    progress.finished(secs);
    if (r.status == PointStatus::failed && opt.progress)
      std::cerr << "study: point " << id << " failed: " << r.error << "\n";
    progress.print(state.outcome(), static_cast<int>(running.size()) + remote_out, concurrency());
  };
  state.save_results();
  progress.print(state.outcome(), 0, concurrency());
  while (!todo.empty() || !running.empty() || remote_out > 0 || workers_left > 0) {
    bool any = false;
    while (static_cast<int>(running.size()) < opt.jobs && !todo.empty()) {
      const int id = todo.front();
      todo.pop_front();
      if (!opt.point) locks[id] = take_point_lock(state.dir(id), opt.progress);
      clear_point(state.dir(id));
      running[spawn_point(runner, state.dir(id), threads, mpi.rank())] = {id, Clock::now()};
      any = true;
    }
#ifdef FT4DEM_HAVE_MPI
    if (mpi.size() > 1) {
      int flag = 1;
      while (flag) {
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (!flag) break;
        any = true;
        int count = 0;
        MPI_Get_count(&st, MPI_CHAR, &count);
        std::string msg(static_cast<std::size_t>(count), '\0');
        MPI_Recv(msg.data(), count, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        if (st.MPI_TAG == TAG_REQUEST) {
          int id = 0;
          if (!todo.empty()) {
            id = todo.front();
            todo.pop_front();
            clear_point(state.dir(id));
            ++remote_out;
          } else {
            --workers_left;
          }
          MPI_Send(&id, 1, MPI_INT, st.MPI_SOURCE, TAG_WORK, MPI_COMM_WORLD);
          if (id) progress.print(state.outcome(), static_cast<int>(running.size()) + remote_out, concurrency());
        } else if (st.MPI_TAG == TAG_DONE) {
          const auto nl = msg.find('\n');
          const int id = std::atoi(msg.substr(0, nl).c_str());
          const auto j = nlohmann::json::parse(msg.substr(nl + 1));
          --remote_out;
          on_done(id, result_from_json(j), j.value("seconds", 0.0));
        }
      }
    }
#endif
    any = reap(running, state, on_done) || any;
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

#ifdef FT4DEM_HAVE_MPI
/// Ranks other than 0: ask for a point whenever a slot is free, run it, report it.
void run_worker(const StudyState& state, const RunnerOptions& opt, const MpiSession& mpi) {
  const std::string runner = point_runner();
  const int threads = threads_per_point(opt.threads, opt.jobs);
  std::map<pid_t, Running> running;
  PointLocks locks;
  bool stopped = false;
  while (!stopped || !running.empty()) {
    bool any = false;
    if (!stopped && static_cast<int>(running.size()) < opt.jobs) {
      char dummy = 0;
      MPI_Send(&dummy, 1, MPI_CHAR, 0, TAG_REQUEST, MPI_COMM_WORLD);
      int id = 0;
      MPI_Recv(&id, 1, MPI_INT, 0, TAG_WORK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (id == 0) stopped = true;
      else {
        locks[id] = take_point_lock(state.dir(id), opt.progress);
        running[spawn_point(runner, state.dir(id), threads, mpi.rank())] = {id, Clock::now()};
      }
      any = true;
    }
    any = reap(running, state,
               [&](int id, const PointResult& r, double secs) {
                 locks.erase(id);
                 auto j = result_json(r, 0);
                 j["seconds"] = secs;
                 std::string msg = std::to_string(id) + "\n" + j.dump();
                 MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_CHAR, 0, TAG_DONE,
                          MPI_COMM_WORLD);
               }) ||
          any;
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}
#endif

}  // namespace

PointResult read_point_result(const std::string& point_dir) {
  PointResult r;
  const std::string summary = point_dir + "/summary.json";
  if (fs::exists(summary)) {
    try {
      const auto j = nlohmann::json::parse(read_text(summary));
      const std::string st = j.value("status", "");
      if (st == "ok") {
        r.status = PointStatus::ok;
        r.bfe_j = j.at("BFE_J").get<double>();
        r.se_j = j.at("SE_J").get<double>();
        r.bed_mass_kg = j.at("bed_mass_kg").get<double>();
        r.particles = j.value("particles", 0L);
        r.wall_time_s = j.value("wall_time_s", 0.0);
        return r;
      }
      r.status = PointStatus::failed;
      r.error = "summary.json has status \"" + st + "\"" +
                (j.contains("error") ? ": " + j["error"].dump() : std::string());
      return r;
    } catch (const std::exception& e) {
      r.status = PointStatus::failed;
      r.error = std::string("summary.json cannot be read: ") + e.what();
    }
  }
  const std::string result = point_dir + "/result.json";
  if (fs::exists(result)) {
    try {
      const auto j = nlohmann::json::parse(read_text(result));
      if (j.value("status", "") == "failed") return result_from_json(j);
    } catch (const std::exception&) {
      // A damaged marker is a point to run again.
    }
  }
  if (r.status == PointStatus::failed) return r;
  return PointResult{};
}

std::string results_csv(const DesignTable& design, const std::vector<PointResult>& results) {
  std::ostringstream os;
  os << "# units:";
  for (std::size_t i = 0; i < design.names.size(); ++i)
    os << (i ? ", " : " ") << design.names[i] << " " << design.units[i];
  os << ", BFE J, SE J, bed_mass kg\npoint";
  for (const auto& n : design.names) os << "," << n;
  os << ",BFE,SE,bed_mass,status,error\n";
  for (std::size_t p = 0; p < design.points.size(); ++p) {
    const auto& pt = design.points[p];
    const PointResult r = p < results.size() ? results[p] : PointResult{};
    os << pt.id;
    for (double v : pt.natural) os << "," << number_text(v);
    if (r.status == PointStatus::ok)
      os << "," << number_text(r.bfe_j) << "," << number_text(r.se_j) << ","
         << number_text(r.bed_mass_kg);
    else
      os << ",,,";
    os << "," << status_name(r.status) << "," << csv_cell(r.error) << "\n";
  }
  return os.str();
}

std::string point_runner() {
  if (const char* r = std::getenv("FT4DEM_STUDY_RUNNER"); r && *r) return r;
  std::error_code ec;
  const auto self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find this executable in /proc/self/exe");
  return self.string();
}

int available_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (::sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

int threads_per_point(int threads, int jobs) {
  int total = threads;
  if (total <= 0) {
    // Ranks on one node share its CPUs.
    total = available_cpus() / std::max(1, env_int("OMPI_COMM_WORLD_LOCAL_SIZE", 1));
  }
  return std::max(1, total / std::max(1, jobs));
}

StudyOutcome run_study(const Study& study, const std::string& out_dir, const RunnerOptions& opt) {
  const MpiSession mpi;
  PointSet set;
  set.study = study;
  set.points = study.points();
  set.description = study.describe();
  set.folder_points = static_cast<int>(set.points.size());
  return run_points(set, out_dir, opt, mpi);
}

StudyOutcome run_points(const PointSet& set, const std::string& out_dir, const RunnerOptions& opt,
                        const MpiSession& mpi) {
  if (opt.jobs < 1) throw InputError("--jobs must be at least 1");
  try {
    if (opt.point && mpi.size() > 1)
      throw InputError("--point runs one point: start it without mpirun (one array task each)");
    StudyState state(set, out_dir, opt.point == 0);
    if (opt.point && !state.has(opt.point))
      throw InputError("--point " + std::to_string(opt.point) + ": " +
                       (set.points.empty() ? std::string("there are no points")
                                           : "there are points " + std::to_string(set.points.front().id) +
                                                 " to " + std::to_string(set.points.back().id)));
    if (mpi.rank() == 0) {
      const auto folder_lock = take_folder_lock(out_dir, opt.point != 0, opt.progress);
      const auto point_lock =
          opt.point ? take_point_lock(state.dir(opt.point), opt.progress) : nullptr;
      std::vector<int> todo = prepare(set, state, out_dir, opt.point, opt.progress);
      if (opt.prepare_only) {
        // The workers are not told anything: a prepare-only call is made without mpirun.
        StudyOutcome o = state.outcome();
        return o;
      }
      if (opt.progress && !opt.point) {
        std::cerr << "study: " << state.size() << " points, " << state.size() - static_cast<int>(todo.size())
                  << " already done; " << opt.jobs << " at once with "
                  << threads_per_point(opt.threads, opt.jobs) << " threads each";
        if (mpi.size() > 1) std::cerr << " on each of " << mpi.size() << " ranks";
        std::cerr << "\n";
      }
      if (opt.point && todo.empty() && opt.progress)
        std::cerr << "study: point " << opt.point << " is already done\n";
#ifdef FT4DEM_HAVE_MPI
      // Workers wait until the folders are ready.
      if (mpi.size() > 1) MPI_Barrier(MPI_COMM_WORLD);
#endif
      run_master(state, std::deque<int>(todo.begin(), todo.end()), opt, mpi);
      StudyOutcome o = state.outcome();
      if (opt.point) {
        o = StudyOutcome{};
        o.total = 1;
        const auto s = state.result(opt.point).status;
        o.ok = s == PointStatus::ok;
        o.failed = s == PointStatus::failed;
        o.pending = s == PointStatus::pending;
      }
      return o;
    }
#ifdef FT4DEM_HAVE_MPI
    MPI_Barrier(MPI_COMM_WORLD);
    run_worker(state, opt, mpi);
#endif
    return StudyOutcome{};
  } catch (const std::exception& e) {
    if (mpi.size() > 1) {
      std::cerr << "ft4dem study (rank " << mpi.rank() << "): error: " << e.what() << "\n";
      mpi.abort(dynamic_cast<const InputError*>(&e) ? 2 : dynamic_cast<const OutputError*>(&e) ? 5 : 1);
    }
    throw;
  }
}

bool select_results(const std::string& source_csv, const std::vector<DesignPoint>& selection,
                    const std::string& out_csv) {
  if (!fs::exists(source_csv)) return false;
  std::istringstream in(read_text(source_csv));
  std::string head;
  std::map<int, std::string> rows;  // source point id -> the rest of its row
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    const auto comma = line.find(',');
    if (line[0] == '#' || line.rfind("point,", 0) == 0) {
      head += line + "\n";
      continue;
    }
    if (comma == std::string::npos) throw InputError(source_csv + ": not a results.csv row: " + line);
    rows[std::atoi(line.substr(0, comma).c_str())] = line.substr(comma);
  }
  std::string out = head;
  for (const auto& p : selection) {
    const auto it = rows.find(p.source);
    if (it == rows.end())
      throw InputError(source_csv + ": has no row for point " + std::to_string(p.source));
    out += std::to_string(p.id) + it->second + "\n";
  }
  write_file_atomic(out_csv, out);
  return true;
}

StudyOutcome collect_results(const std::string& out_dir) {
  const DesignTable table = read_design_csv(out_dir + "/design.csv");
  std::vector<PointResult> results;
  StudyOutcome o;
  o.total = static_cast<int>(table.points.size());
  for (const auto& p : table.points) {
    const std::string dir =
        out_dir + "/points/" + point_folder(p.id, static_cast<int>(table.points.size()));
    results.push_back(read_point_result(dir));
    const auto s = results.back().status;
    if (s == PointStatus::ok) ++o.ok;
    else if (s == PointStatus::failed) ++o.failed;
    else ++o.pending;
  }
  write_file_atomic(out_dir + "/results.csv", results_csv(table, results));
  return o;
}

MpiSession::MpiSession() {
#ifdef FT4DEM_HAVE_MPI
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMIX_RANK") ||
                        std::getenv("PMI_SIZE");
  if (!launched) return;
  int already = 0;
  MPI_Initialized(&already);
  if (!already) MPI_Init(nullptr, nullptr);
  initialized_ = !already;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
#endif
}

MpiSession::~MpiSession() {
#ifdef FT4DEM_HAVE_MPI
  if (initialized_) MPI_Finalize();
#endif
}

std::string MpiSession::broadcast(const std::string& text) const {
#ifdef FT4DEM_HAVE_MPI
  if (size_ > 1) {
    long n = static_cast<long>(text.size());
    MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    std::string out = rank_ == 0 ? text : std::string(static_cast<std::size_t>(n), '\0');
    MPI_Bcast(out.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
    return out;
  }
#endif
  return text;
}

void MpiSession::abort(int code) const {
#ifdef FT4DEM_HAVE_MPI
  if (size_ > 1) MPI_Abort(MPI_COMM_WORLD, code);
#endif
  std::exit(code);
}

}  // namespace ft4dem::doe
