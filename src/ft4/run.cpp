#include "ft4/run.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"
#include "dem/state_file.hpp"
#include "ft4/bed_prep.hpp"
#include "ft4/energy_gradient.hpp"
#include "ft4/piston.hpp"
#include "ft4/shear.hpp"
#include "ft4/state_io.hpp"
#include "io/vtk.hpp"

namespace ft4dem::ft4 {

namespace fs = std::filesystem;
using dem::Simulation;
using dem::Wall;

namespace {

std::atomic<bool> g_stop_requested{false};
extern "C" void request_stop(int) { g_stop_requested = true; }

/// Installs SIGTERM/SIGINT handlers for the duration of a run: the run saves a checkpoint at the
/// next trace boundary and stops with Interrupted (exit code 4); rerunning resumes it.
struct StopOnSignal {
  using Handler = void (*)(int);
  Handler old_term, old_int;
  StopOnSignal() {
    g_stop_requested = false;
    old_term = std::signal(SIGTERM, request_stop);
    old_int = std::signal(SIGINT, request_stop);
  }
  ~StopOnSignal() {
    std::signal(SIGTERM, old_term);
    std::signal(SIGINT, old_int);
  }
};

std::string config_hash(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a, stable across platforms
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  std::ostringstream s;
  s << std::hex << std::setw(16) << std::setfill('0') << h;
  return s.str();
}

double mesh_zmin(const dem::TriangleMesh& m) {
  Vec3 lo, hi;
  m.bounds(lo, hi);
  return lo.z;
}

using Steps = std::vector<std::unique_ptr<Step>>;

/// A checkpoint: the one header (dem/state_file.hpp, with the payload's size and CRC-32), then as
/// its payload the configuration's hash, the RunState, the number of steps and each step's own
/// state, then the simulation's state; written atomically.
void save_checkpoint(const std::string& path, const std::string& hash, const RunState& st,
                     const Steps& steps, const Simulation& sim) {
  std::ostringstream f(std::ios::binary);
  f.write(hash.data(), 16);
  put(f, st.phase); put(f, st.step_begin); put(f, st.particles_inserted);
  put(f, st.bed.height); put(f, st.bed.mass); put(f, st.bed.top);
  put(f, st.test_start); put(f, st.blade_start); put(f, st.blade_origin0);
  put(f, st.next_trace); put(f, st.next_vtk); put(f, st.vtk_count);
  put(f, st.trace_bytes); put(f, st.wall_time);
  put(f, static_cast<std::uint64_t>(steps.size()));
  for (const auto& s : steps) s->save(f);
  sim.save_state(f);
  dem::write_state_file(path, dem::current_header(dem::StateKind::checkpoint, sim.law_spec()),
                        f.str());
}

}  // namespace

bool read_checkpoint(std::istream& f, const dem::StateHeader& h0, const std::string& hash,
                     const dem::LawSpec& law, RunState& st, Steps& steps) {
  if (!dem::same_history(h0.law, law)) return false;
  std::string h(16, ' ');
  f.read(h.data(), 16);
  if (!f || h != hash) return false;
  get(f, st.phase); get(f, st.step_begin); get(f, st.particles_inserted);
  get(f, st.bed.height); get(f, st.bed.mass); get(f, st.bed.top);
  get(f, st.test_start); get(f, st.blade_start); get(f, st.blade_origin0);
  get(f, st.next_trace); get(f, st.next_vtk); get(f, st.vtk_count);
  get(f, st.trace_bytes); get(f, st.wall_time);
  std::uint64_t n = 0;
  get(f, n);
  if (n != steps.size() || st.phase < 0 || st.phase > static_cast<int>(n))
    throw InputError("the run state's phase (" + std::to_string(st.phase) + ") or its " +
                     std::to_string(n) + " steps do not fit the configuration's " +
                     std::to_string(steps.size()) + " steps");
  for (auto& s : steps) s->load(f);
  return true;
}

namespace {

std::string duration_text(double s) {
  char buf[32];
  if (s < 0 || !std::isfinite(s)) return "?";
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
  else std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, (int(s) % 3600) / 60);
  return buf;
}

}  // namespace

std::vector<std::unique_ptr<Step>> make_steps(const Ft4Config& c, const dem::TriangleMesh& blade,
                                              int& first_test) {
  Steps steps;
  const bool split_later = c.split_after_conditioning();
  if (c.bed_load.empty()) steps.push_back(std::make_unique<SettleStep>(c, !split_later));
  first_test = static_cast<int>(steps.size());
  auto group = std::make_shared<BladeGroup>();
  group->mesh = blade;
  group->zmin = mesh_zmin(blade);
  group->stages = c.stages;
  for (std::size_t k = 0; k < c.stages.size(); ++k)
    steps.push_back(std::make_unique<BladeTraverse>(c, c.stages[k], group, k == 0));
  if (c.protocol_method == "compressibility") {
    std::shared_ptr<const BladeGroup> before = c.stages.empty() ? nullptr : group;
    if (split_later) steps.push_back(std::make_unique<SplitStep>(c, before));
    auto piston = std::make_shared<PistonGroup>();
    piston->mesh = piston_mesh(c);
    piston->zmin = piston->mesh.size() ? mesh_zmin(piston->mesh) : 0.0;
    piston->blade = before;
    for (std::size_t k = 0; k < c.compression.stresses.size(); ++k)
      steps.push_back(std::make_unique<PistonStep>(c, static_cast<int>(k), piston));
  }
  if (c.shears()) {
    std::shared_ptr<const BladeGroup> before = c.stages.empty() ? nullptr : group;
    if (split_later) steps.push_back(std::make_unique<SplitStep>(c, before));
    auto head = std::make_shared<ShearGroup>();
    head->mesh = shear_head_mesh(c);
    head->zmin = head->mesh.size() ? mesh_zmin(head->mesh) : 0.0;
    head->blade = before;
    using K = ShearStep::Kind;
    const ShearParams& q = c.shear;
    int k = 0;
    auto add = [&](K kind, double stress) {
      steps.push_back(std::make_unique<ShearStep>(c, k++, kind, stress, head));
    };
    // Shear cell (ASTM D7891): a pre-shear at the consolidation stress before each shear point.
    // Wall friction: one pre-shear, then each lower stress sheared to a steady state.
    add(K::preshear, q.preshear_stress);
    for (double s : q.shear_stresses) {
      if (c.protocol_method == "shear_cell") {
        add(K::shear, s);
        add(K::preshear, q.preshear_stress);
      } else {
        add(K::preshear, s);
      }
    }
  }
  return steps;
}

RunSummary run_ft4(const Ft4Config& c, const std::string& out_dir, const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  auto wall_now = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  };
  fs::create_directories(out_dir);
  const std::string resolved = resolved_toml(c);
  const std::string hash = config_hash(resolved);
  io::write_file_atomic((fs::path(out_dir) / "config.resolved.toml").string(), resolved);
  const std::string ckpt_path = (fs::path(out_dir) / "checkpoint.bin").string();
  const std::string trace_path = (fs::path(out_dir) / "trace.csv").string();
  if (options.threads > 0) omp_set_num_threads(options.threads);

  // The fill's lattice sizes the domain and the vessel wall (also for a binary bed, whose
  // state was saved in a simulation of the same size).
  const long count = loads_table(c) ? 0 : particles_for(c);
  const double fill_top = count > 0 ? fill_top_for(c, count) : 0.0;
  const dem::TriangleMesh blade = blade_mesh(c);

  Simulation sim = make_vessel_simulation(c, fill_top, options.threads);
  int first_test = 0;
  Steps steps = make_steps(c, blade, first_test);
  const int nsteps = static_cast<int>(steps.size());
  RunState st;
  std::ofstream trace;
  auto write_vtk = [&] {
    if (c.vtk_interval <= 0.0) return;
    if (sim.time() + 0.5 * sim.time_step() < st.next_vtk) return;
    const auto& P = sim.particles();
    char name[64];
    std::snprintf(name, sizeof name, "particles_%05ld.vtk", st.vtk_count);
    io::write_vtk_particles((fs::path(out_dir) / "vtk" / name).string(), sim.time(), P.id, P.x,
                            P.radius, P.v, P.w);
    const int bw = sim.wall_index("blade");
    if (bw >= 0) {
      const Wall& w = sim.walls()[bw];
      std::vector<Vec3> verts;
      verts.reserve(w.mesh.vertices.size());
      for (const Vec3& v : w.mesh.vertices) verts.push_back(w.to_world(v));
      std::snprintf(name, sizeof name, "blade_%05ld.vtk", st.vtk_count);
      io::write_vtk_mesh((fs::path(out_dir) / "vtk" / name).string(), sim.time(), verts,
                         w.mesh.triangles);
    }
    ++st.vtk_count;
    st.next_vtk += c.vtk_interval;
  };
  RunContext ctx{c, sim, st, trace, write_vtk};

  bool resumed = false;
  if (options.resume && fs::exists(ckpt_path)) {
    const dem::StateFile sf = dem::read_state_file(
        ckpt_path, dem::current_header(dem::StateKind::checkpoint, sim.law_spec()), false);
    dem::parse_state_payload(sf, ckpt_path, [&](std::istream& f) {
      if (!read_checkpoint(f, sf.header, hash, sim.law_spec(), st, steps)) {
        f.seekg(0, std::ios::end);
        return;
      }
      // The walls of the current step (or, when all are done, of the last) exist before the
      // simulation state, which carries their contact history, is read.
      steps[std::min(st.phase, nsteps - 1)]->restore(ctx);
      sim.load_state(f);
      resumed = true;
    });
    if (resumed) {
      std::error_code ec;
      const std::uintmax_t have = fs::file_size(trace_path, ec);
      if (ec || have < st.trace_bytes)
        throw InputError(trace_path + ": cannot resume: the checkpoint expects " +
                         std::to_string(st.trace_bytes) + " bytes of trace, the file has " +
                         (ec ? ec.message() : std::to_string(have) + " bytes") +
                         ": run again with --fresh");
      fs::resize_file(trace_path, st.trace_bytes, ec);
      if (ec) throw InputError(trace_path + ": cannot resume: " + ec.message());
      if (options.progress)
        std::fprintf(stderr, "run: resuming from %s at t = %.4f s\n", ckpt_path.c_str(), sim.time());
    } else {
      st = RunState{};
      if (options.progress)
        std::fprintf(stderr, "run: %s is from another configuration; starting afresh\n",
                     ckpt_path.c_str());
    }
  }
  if (!resumed) {
    if (c.bed_load.empty()) {
      fill_bed(c, sim, count);
      st.particles_inserted = count;
      sim.set_time_step(c.time_step > 0.0 ? c.time_step : sim.rayleigh_time_step(c.time_step_fraction));
    } else {
      st.bed = load_bed(c, sim, st.particles_inserted);
    }
    st.phase = 0;
    st.step_begin = sim.time();
    io::write_file_atomic(trace_path,
                          "# ft4dem trace. units: t s; blade_height m (lowest point of the "
                          "blade above the vessel base); F N (axial force resisting the "
                          "blade's motion); T N m (torque resisting its rotation); E J "
                          "(Eq. 13, cumulative within the stroke); F and T are averages "
                          "over each trace interval" +
                              std::string(c.protocol_method == "compressibility"
                                              ? "; in the piston_ phases blade_height is the "
                                                "piston face's height (m), F the normal force "
                                                "on it (N), T its torque (N m), E its work on "
                                                "the bed within the phase (J)"
                                              : "") +
                              std::string(c.shears()
                                              ? "; in the preshear_ and shear_ phases "
                                                "blade_height is the shear head's lowest point "
                                                "(m), F the normal force on it (N), T the torque "
                                                "resisting its turn (N m), E the angle turned "
                                                "in the phase (rad)"
                                              : "") +
                              "\nt,phase,blade_height,F,T,E\n");
  }
  trace.open(trace_path, std::ios::app);
  if (!trace) io::throw_write_error(trace_path, errno ? errno : EIO);
  trace.precision(10);
  const double dt = sim.time_step();
  if (c.vtk_interval > 0.0) fs::create_directories(fs::path(out_dir) / "vtk");

  double last_ckpt = wall_now();
  double last_progress = -1.0;
  const long step0 = sim.step_count();
  double total_sim = 0.0;
  for (int k = st.phase; k < nsteps; ++k) total_sim += steps[k]->planned_time();

  const StopOnSignal stop_on_signal;
  auto checkpoint = [&](bool force) {
    const bool stop = g_stop_requested;
    if (!stop && c.checkpoint_interval <= 0.0) return;
    if (!stop && !force && wall_now() - last_ckpt < c.checkpoint_interval) return;
    trace.flush();
    if (!trace) io::throw_write_error(trace_path, errno ? errno : EIO);
    if (io::fault_point("checkpoint", ckpt_path)) io::throw_write_error(ckpt_path, ENOSPC);
    st.trace_bytes = static_cast<std::uint64_t>(fs::file_size(trace_path));
    RunState copy = st;
    copy.wall_time = st.wall_time + wall_now();
    save_checkpoint(ckpt_path, hash, copy, steps, sim);
    last_ckpt = wall_now();
    if (stop)
      throw Interrupted("run stopped by a signal at t = " + std::to_string(sim.time()) +
                        " s; checkpoint saved in " + ckpt_path +
                        "; run the same command again to resume");
  };
  double done_before = 0.0;  // planned s of the steps finished in this process
  auto progress = [&](const Step& s) {
    if (!options.progress) return;
    const double now = wall_now();
    const double frac_phase = s.fraction(ctx);
    if (now - last_progress < 0.5 && frac_phase < 1.0) return;
    last_progress = now;
    const long steps_done = sim.step_count() - step0;
    const double rate = steps_done > 0 ? now / steps_done : 0.0;  // s per step
    const double sim_done = done_before + frac_phase * s.planned_time();
    const double eta = rate * std::max(0.0, total_sim - sim_done) / dt;
    const int width = 30;
    const int fill = static_cast<int>(std::clamp(frac_phase, 0.0, 1.0) * width);
    std::fprintf(stderr, "\r%-26s [%s%s] %3.0f%%  t = %.3f s  %.2e steps/s  ETA %s   ",
                 s.label(ctx).c_str(), std::string(fill, '#').c_str(),
                 std::string(width - fill, '.').c_str(), 100.0 * frac_phase, sim.time(),
                 rate > 0 ? 1.0 / rate : 0.0, duration_text(eta).c_str());
  };
  // A step begins at st.step_begin. The programme's first step starts the test clock and the
  // trace; the VTK snapshots restart with the settling and with the programme.
  auto begin_step = [&](int k) {
    if (k == first_test) {
      st.test_start = st.step_begin;
      st.next_trace = st.test_start + c.trace_interval;
    }
    const bool snapshot = k == 0 || k == first_test;
    if (snapshot) st.next_vtk = st.step_begin;
    steps[k]->start(ctx);
    if (snapshot) write_vtk();
  };

  // --- The run loop: every step driven and checkpointed the same way.
  if (!resumed) begin_step(0);
  while (st.phase < nsteps) {
    Step& s = *steps[st.phase];
    while (!s.advance(ctx)) {
      progress(s);
      checkpoint(false);
    }
    done_before += s.planned_time();
    ++st.phase;
    if (st.phase < nsteps) begin_step(st.phase);
    checkpoint(true);
  }
  trace.flush();
  if (!trace) io::throw_write_error(trace_path, errno ? errno : EIO);
  if (options.progress) std::fprintf(stderr, "\n");

  std::vector<StepRecord> records;
  for (const auto& s : steps) records.push_back(s->result());
  RunSummary out = summarize(records);
  out.bed_mass = st.bed.mass;
  out.bed_height = st.bed.height;
  out.particles = static_cast<long>(sim.particles().size());
  out.particles_inserted = st.particles_inserted;
  out.time_step = dt;
  out.steps = sim.step_count();
  out.wall_time = st.wall_time + wall_now();
  out.threads = sim.threads();
  out.blade_triangles = static_cast<long>(blade.size());
  constexpr double gradient_bin = 0.001;  // m of blade height
  io::write_file_atomic((fs::path(out_dir) / "energy_gradient.csv").string(),
                        energy_gradient_csv(energy_gradient(trace_path, gradient_bin), gradient_bin));
  io::write_file_atomic((fs::path(out_dir) / "summary.json").string(), summary_json(c, hash, out));
  std::error_code ec;
  if (!options.keep_checkpoint) fs::remove(ckpt_path, ec);
  return out;
}

}  // namespace ft4dem::ft4
