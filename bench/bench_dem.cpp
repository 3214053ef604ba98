// DEM engine benchmarks: see bench/CMakeLists.txt and BENCHMARKS.md.
//
// Box bed: spheres of 2 mm DIAMETER (radius 1 mm; "4 mm spheres" in the FT4 bed is a diameter
// too), Y = 2e7 Pa, nu = 0.2, rho = 2500 kg/m3, the FT4 default interaction (e 0.45, mu_s 0.275,
// mu_r 0.25 CDT, cohesion 1000 J/m3), time step 0.1 of the Rayleigh time, gravity, in a box of
// five planes. The bed starts as a jittered simple-cubic stack (spacing 1.01 d) and settles under
// gravity until its kinetic energy is below 1/2 M (1 mm/s)^2 (or a step cap); it is settled once
// per size and kept in memory; each benchmark copies it and times steps of the settled bed.
//
// Blade bed: the FT4 default bed (about 1,700 spheres of 4 mm in the 50 mm vessel, base disc and
// cylinder wall) settled once; the blade is put into the bed (spheres touching any of the three
// blades removed, so every blade sees the same bed) and turns and descends at the test's rates.
//
// FT4 run (BM_Ft4): the default deck itself (examples/ft4_default.toml), its bed prepared by
// run_ft4 (filled, settled, split; saved with bed.save and loaded once), the blade placed at full
// depth -- it ends the benchmark where the BFE stroke ends -- with the spheres it would cut
// removed, then turning and descending at the stroke's rates: FT4_WARM_STEPS steps (at least
// FT4_WARM_TIME) to engage the bed, then FT4_ITERS x FT4_STEPS_PER_ITER timed steps (a fixed
// count: the same work every run, so callgrind's instruction counts compare builds). Coarse
// generated blade, and the reference STL when present (FT4DEM_REFERENCE_STL, default
// /work/shared/reference/ft4-blade-48mm.stl; the project does not ship it, so the case is
// skipped with a message when it is absent). Beside
// the default deck, three variants with the coarse blade (ft4_deck_doc): spheres of 2 mm (13,600
// inserted), and the particles' Y at 2e9 and 2e11 Pa (the rate at each stiffness of the paper's
// design; the stiffest bed's settling takes ~2 million steps, most of `make bench`'s time).
// FT4DEM_BENCH_BED=FILE keeps the prepared beds in FILE (the default deck) and FILE-2mm,
// FILE-Y2e9, FILE-Y2e11, and reuses them (profiles start faster).
//
// Cache-line round trip (BM_CacheLineRoundTrip): one atomic passed back and forth between two
// threads pinned to the first two CPUs, nanoseconds a round trip. What two threads of a step pay
// for each line one writes and the other reads, and a barrier; on a shared virtual machine it
// changes with where the host puts the two CPUs (BENCHMARKS.md, "Two threads and the host"), so
// it is measured beside every figure of two threads.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
#include <pthread.h>
#include <unistd.h>

#include <omp.h>

#include "core/rng.hpp"
#include "dem/geometry/mesh_grid.hpp"
#include "dem/geometry/stl.hpp"
#include "dem/simulation.hpp"
#include "ft4/bed_prep.hpp"
#include "ft4/blade.hpp"
#include "ft4/blade_traverse.hpp"
#include "ft4/config.hpp"
#include "ft4/run.hpp"

#if __has_include(<valgrind/callgrind.h>)
#include <valgrind/callgrind.h>
#define FT4DEM_CALLGRIND 1
#endif

namespace {

using namespace ft4dem;
using dem::Simulation;
using dem::Wall;
using dem::WallType;

dem::Material particle_material() { return {"particle", 2.0e7, 0.2, 2500.0}; }
dem::Interaction ft4_interaction() {
  return {.restitution = 0.45, .friction = 0.275, .rolling_friction = 0.25,
          .rolling_model = "cdt", .cohesion_energy_density = 1000.0};
}

Wall plane(const std::string& name, int m, const Vec3& p, const Vec3& n) {
  Wall w;
  w.name = name;
  w.type = WallType::plane;
  w.material = m;
  w.point = p;
  w.normal = n;
  return w;
}

double total_mass(const Simulation& s) {
  double m = 0.0;
  for (double v : s.particles().mass) m += v;
  return m;
}

/// Runs until the kinetic energy is below 1/2 M v^2 or `cap` steps; returns the steps taken.
long settle(Simulation& sim, double v_settle, long cap) {
  const double ke_limit = 0.5 * total_mass(sim) * v_settle * v_settle;
  long steps = 0;
  while (steps < cap) {
    sim.run(200);
    steps += 200;
    if (sim.kinetic_energy() < ke_limit) break;
  }
  return steps;
}

struct BoxBed {
  std::unique_ptr<Simulation> sim;
  long settle_steps = 0;
};

const Simulation& box_bed(long n) {
  static std::map<long, BoxBed> cache;
  auto it = cache.find(n);
  if (it != cache.end()) return *it->second.sim;
  const double d = 2.0e-3, r = 0.5 * d, s = 1.01 * d;
  const int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n))));
  const double L = side * s;
  dem::SimulationOptions opt;
  opt.domain_lo = {-0.01 * L, -0.01 * L, -0.01 * L};
  opt.domain_hi = {1.01 * L, 1.01 * L, 1.2 * L};
  auto sim = std::make_unique<Simulation>(opt);
  const int m = sim->add_material(particle_material());
  sim->set_interaction(m, m, ft4_interaction());
  sim->add_wall(plane("floor", m, {0, 0, 0}, {0, 0, 1}));
  for (int a = 0; a < 2; ++a) {
    Vec3 nn{};
    nn[a] = 1.0;
    sim->add_wall(plane("lo" + std::to_string(a), m, {0, 0, 0}, nn));
    sim->add_wall(plane("hi" + std::to_string(a), m, {L, L, L}, -nn));
  }
  Rng rng(7);
  long placed = 0;
  for (int k = 0; placed < n; ++k)
    for (int j = 0; j < side && placed < n; ++j)
      for (int i = 0; i < side && placed < n; ++i, ++placed)
        sim->add_particle(m, r,
                          {(i + 0.5) * s + rng.uniform(-0.004, 0.004) * d,
                           (j + 0.5) * s + rng.uniform(-0.004, 0.004) * d, (k + 0.5) * s});
  sim->set_gravity({0, 0, -9.81});
  sim->set_time_step(sim->rayleigh_time_step(0.1));  // settled with the automatic thread count
  BoxBed b;
  b.settle_steps = settle(*sim, 1.0e-3, 6000);
  b.sim = std::move(sim);
  return *cache.emplace(n, std::move(b)).first->second.sim;
}

/// CPU seconds of the whole process (all threads, spin-waiting included).
double process_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

long rss_bytes() {
  long pages = 0, resident = 0;
  if (FILE* f = std::fopen("/proc/self/statm", "r")) {
    if (std::fscanf(f, "%ld %ld", &pages, &resident) != 2) resident = 0;
    std::fclose(f);
  }
  return resident * sysconf(_SC_PAGESIZE);
}

void BM_BoxBed(benchmark::State& state) {
  const long n = state.range(0);
  const int threads = static_cast<int>(state.range(1));
  const Simulation& bed = box_bed(n);
  Simulation sim = bed;  // the settled bed, copied
  sim.set_threads(threads);  // the engine's option: omp_set_num_threads would be overridden
  sim.run(20);  // warm caches and buffers
  const long s0 = sim.step_count();
  const double c0 = process_cpu_s();
  for (auto _ : state) sim.run(10);
  const double cpu = process_cpu_s() - c0;
  const double steps = static_cast<double>(sim.step_count() - s0);
  const double np = static_cast<double>(sim.particles().size());
  // Per CPU-second of the process: on a shared machine, wall time counts other jobs' load.
  state.counters["per_cpu_s"] = steps * np / cpu;
  state.counters["particles"] = np;
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["particle_steps_per_s"] = benchmark::Counter(steps * np, benchmark::Counter::kIsRate);
  state.counters["per_core"] =
      benchmark::Counter(steps * np / threads, benchmark::Counter::kIsRate);
  state.counters["pairs_per_particle"] = static_cast<double>(sim.pair_count()) / np;
  state.counters["threads"] = sim.threads();
}

void BM_Memory(benchmark::State& state) {
  const long n = state.range(0);
  const Simulation& bed = box_bed(n);
  double rss_delta = 0.0, engine = 0.0;
  for (auto _ : state) {
    const long before = rss_bytes();
    auto copy = std::make_unique<Simulation>(bed);
    copy->run(1);
    rss_delta = static_cast<double>(rss_bytes() - before);
    engine = static_cast<double>(copy->memory_bytes());
    benchmark::DoNotOptimize(copy.get());
  }
  const double np = static_cast<double>(bed.particles().size());
  state.counters["particles"] = np;
  state.counters["bytes_per_particle"] = engine / np;
  state.counters["rss_bytes_per_particle"] = rss_delta / np;
}

// ---- FT4 bed with the blade ------------------------------------------------------------------

constexpr double VESSEL_R = 0.025, D = 0.004, BED_N = 1700;

std::string reference_stl() {
  const char* e = std::getenv("FT4DEM_REFERENCE_STL");
  return e && *e ? e : "/work/shared/reference/ft4-blade-48mm.stl";
}

dem::TriangleMesh blade_mesh(int kind) {
  dem::TriangleMesh m;
  if (kind == 0) m = ft4::make_blade(ft4::BladeParams{});
  else if (kind == 1) m = ft4::make_blade(ft4::BladeParams::fine());
  else {
    dem::MeshTransform tr;
    tr.scale = 1e-3;
    m = dem::read_stl(reference_stl(), tr);
  }
  // Axis through the xy centre of the bounds, lowest point at z = 0.
  Vec3 lo, hi;
  m.bounds(lo, hi);
  dem::MeshTransform tr;
  tr.translation = {-0.5 * (lo.x + hi.x), -0.5 * (lo.y + hi.y), -lo.z};
  dem::apply_transform(m, tr);
  return m;
}

bool reference_available() {
  return std::filesystem::exists(reference_stl());
}

struct Ft4Bed {
  std::unique_ptr<Simulation> sim;
  dem::TriangleMesh meshes[3];
  bool have[3] = {false, false, false};
  double blade_z = 0.0;
};

const Ft4Bed& ft4_bed() {
  static Ft4Bed bed;
  if (bed.sim) return bed;
  dem::SimulationOptions opt;
  opt.domain_lo = {-VESSEL_R - 0.005, -VESSEL_R - 0.005, -0.005};
  opt.domain_hi = {VESSEL_R + 0.005, VESSEL_R + 0.005, 0.2};
  auto sim = std::make_unique<Simulation>(opt);
  const int mp = sim->add_material(particle_material());
  const int mv = sim->add_material({"vessel", 6.4e10, 0.25, 2230.0});
  const int mb = sim->add_material({"blade", 1.9e11, 0.30, 8000.0});
  sim->set_interaction(mp, mp, ft4_interaction());
  const dem::Interaction wall_in{.restitution = 0.7, .friction = 0.30, .rolling_friction = 0.05,
                                 .rolling_model = "cdt", .cohesion_energy_density = 50.0};
  sim->set_interaction(mp, mv, wall_in);
  sim->set_interaction(mp, mb, wall_in);
  Wall base;
  base.name = "base";
  base.type = WallType::disc;
  base.material = mv;
  base.radius = VESSEL_R;
  sim->add_wall(base);
  Wall side;
  side.name = "side";
  side.type = WallType::cylinder;
  side.material = mv;
  side.radius = VESSEL_R;
  side.z_lo = 0.0;
  side.z_hi = 0.19;
  sim->add_wall(side);
  // Jittered square lattice, layer by layer from the bottom (as the FT4 fill: index grows with z).
  Rng rng(1);
  const double s = 1.1 * D, reach = VESSEL_R - 0.5 * D - 0.1 * D;
  long placed = 0;
  for (int k = 0; placed < BED_N; ++k)
    for (int j = -7; j <= 7 && placed < BED_N; ++j)
      for (int i = -7; i <= 7 && placed < BED_N; ++i) {
        const double x = i * s + (k % 2) * 0.5 * s, y = j * s + (k % 2) * 0.5 * s;
        if (x * x + y * y > reach * reach) continue;
        sim->add_particle(mp, 0.5 * D, {x, y, 0.5 * s + k * s},
                          {rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), -0.1 * rng.uniform()});
        ++placed;
      }
  sim->set_gravity({0, 0, -9.81});
  sim->set_time_step(sim->rayleigh_time_step(0.1));  // settled with the automatic thread count
  settle(*sim, 0.005, 150000);
  double top = 0.0;
  for (const Vec3& x : sim->particles().x) top = std::max(top, x.z);
  bed.blade_z = 0.4 * top;
  // Remove the spheres touching any blade (same bed for every blade).
  std::vector<bool> keep(sim->particles().size(), true);
  for (int kind = 0; kind < 3; ++kind) {
    if (kind == 2 && !reference_available()) continue;
    bed.meshes[kind] = blade_mesh(kind);
    bed.have[kind] = true;
    const dem::MeshGrid grid(bed.meshes[kind], D);
    std::vector<int> cand;
    for (std::size_t i = 0; i < keep.size(); ++i) {
      cand.clear();
      const Vec3 xb = sim->particles().x[i] - Vec3{0, 0, bed.blade_z};
      grid.candidates_within(bed.meshes[kind], xb, 0.5 * D + 2e-4, cand);
      if (!cand.empty()) keep[i] = false;
    }
  }
  sim->remove_particles(keep);
  sim->run(500);
  bed.sim = std::move(sim);
  return bed;
}

void BM_Blade(benchmark::State& state) {
  const int kind = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const Ft4Bed& bed = ft4_bed();
  if (!bed.have[kind]) {
    state.SkipWithError("reference STL absent");
    for (auto _ : state) {
    }
    return;
  }
  Simulation sim = *bed.sim;
  Wall blade;
  blade.name = "blade";
  blade.type = WallType::mesh;
  blade.material = sim.material_index("blade");
  blade.mesh = bed.meshes[kind];
  blade.grid = dem::MeshGrid(blade.mesh, D);
  blade.motion.origin0 = {0, 0, bed.blade_z};
  // The BFE test's rates: tip speed 0.1 m/s, helix 5 deg, down.
  const double tip = 0.1, a = 5.0 * M_PI / 180.0;
  blade.motion.segments.push_back(
      {sim.time(), sim.time() + 10.0, {0, 0, -tip * std::sin(a)}, tip * std::cos(a) / 0.024});
  sim.add_wall(std::move(blade));
  // The engine's option: omp_set_num_threads alone is overridden by the automatic thread count
  // when the simulation initialises (so from 62499a9 to here every row ran on one thread).
  sim.set_threads(threads);
  sim.run(50);
  const long s0 = sim.step_count();
  const double c0 = process_cpu_s();
  for (auto _ : state) sim.run(50);
  const double cpu = process_cpu_s() - c0;
  const double steps = static_cast<double>(sim.step_count() - s0);
  state.counters["cpu_per_step"] = cpu / steps;
  state.counters["particles"] = static_cast<double>(sim.particles().size());
  state.counters["triangles"] = static_cast<double>(bed.meshes[kind].size());
  state.counters["threads"] = sim.threads();
  state.counters["steps_per_s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["time_per_step"] =
      benchmark::Counter(steps, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(kind == 0 ? "coarse" : kind == 1 ? "fine" : "reference-stl");
}

// ---- The FT4 run: the default deck, blade at full depth ---------------------------------------

constexpr long FT4_WARM_STEPS = 2000;
// The warm-up lasts at least this long in simulated time (2,000 steps of the default deck), so
// that on the stiff decks, whose step is 10x and 100x shorter, the blade has turned far enough
// into the bed to touch it as it does on the default one (with 2,000 steps it did not).
constexpr double FT4_WARM_TIME = 0.024;  // s
constexpr long FT4_STEPS_PER_ITER = 250;
constexpr long FT4_ITERS = 20;

struct Ft4Deck {
  ft4::Ft4Config config;
  std::unique_ptr<Simulation> bed[3];  // by thread count (the engine takes it from its options)
  double bed_top = 0.0;
};

// The decks of BM_Ft4: the default one, and the default with one change -- spheres of 2 mm
// (13,600 inserted: the 13,000-sphere bed of issue 10's scaling figure), or the particles'
// Young's modulus at the paper design's centre and high level (Table 2: 2e9 and 2e11 Pa; the
// time step follows, 10x and 100x smaller, and so do the settling's steps).
constexpr int FT4_DECKS = 4;
const char* const FT4_DECK_NAMES[FT4_DECKS] = {"default", "2mm", "Y2e9", "Y2e11"};

toml::table ft4_deck_doc(int kind, const std::string& path) {
  toml::table doc = toml::parse_file(path);
  switch (kind) {
    case 1:
      doc["bed"].as_table()->insert_or_assign("diameter", 0.002);
      doc["bed"].as_table()->insert_or_assign("count", 13600);
      break;
    case 2:
    case 3:
      doc["materials"]["particle"].as_table()->insert_or_assign("youngs_modulus",
                                                                 kind == 2 ? 2e9 : 2e11);
      break;
    default: break;
  }
  return doc;
}

const Ft4Deck& ft4_deck(int kind) {
  namespace fs = std::filesystem;
  static Ft4Deck decks[FT4_DECKS];
  Ft4Deck& deck = decks[kind];
  if (deck.bed[1]) return deck;
  const std::string path = FT4DEM_SOURCE_DIR "/examples/ft4_default.toml";
  const toml::table doc = ft4_deck_doc(kind, path);
  deck.config = ft4::read_ft4_config(doc, path);
  const fs::path dir = fs::temp_directory_path() / ("ft4dem-bench." + std::to_string(getpid()));
  const char* keep = std::getenv("FT4DEM_BENCH_BED");
  const std::string suffix = kind == 0 ? "" : std::string("-") + FT4_DECK_NAMES[kind];
  const fs::path bed_file =
      keep && *keep ? fs::path(std::string(keep) + suffix) : dir / ("bed" + suffix + ".bin");
  if (!fs::exists(bed_file)) {
    // The run's own preparation, saved; its strokes shortened to nothing (only the bed is used).
    toml::table prep = doc;
    prep["bed"].as_table()->insert_or_assign("save", bed_file.string());
    prep["protocol"].as_table()->insert_or_assign("stroke_duration", 1e-4);
    prep["output"].as_table()->insert_or_assign("vtk_interval", 0.0);
    prep["output"].as_table()->insert_or_assign("checkpoint_interval", 0.0);
    ft4::RunOptions o;
    o.progress = false;
    o.threads = 0;  // automatic: the bed does not depend on it
    ft4::run_ft4(ft4::read_ft4_config(prep, path), (dir / "prepare").string(), o);
  }
  for (int t = 1; t <= 2; ++t)
    deck.bed[t] = std::make_unique<Simulation>(
        ft4::load_prepared_bed(deck.config, bed_file.string(), t, deck.bed_top));
  std::error_code ec;
  fs::remove_all(dir, ec);
  return deck;
}

void BM_Ft4(benchmark::State& state) {
  const int deck_kind = static_cast<int>(state.range(0));  // FT4_DECK_NAMES
  const int kind = static_cast<int>(state.range(1));       // 0 coarse, 1 reference STL
  const int threads = static_cast<int>(state.range(2));
  const Ft4Deck& deck = ft4_deck(deck_kind);
  ft4::Ft4Config c = deck.config;
  if (kind == 1) {
    if (!std::filesystem::exists(reference_stl())) {
      state.SkipWithError(("reference STL " + reference_stl() +
                           " absent (not shipped; set FT4DEM_REFERENCE_STL): case skipped")
                              .c_str());
      for (auto _ : state) {
      }
      return;
    }
    c.blade_stl = reference_stl();
    c.blade_stl_scale = 1e-3;  // mm
  }
  const dem::TriangleMesh mesh = ft4::blade_mesh(c);
  Vec3 lo, hi;
  mesh.bounds(lo, hi);
  // The down stroke's rates (run.cpp, stage_rates).
  const ft4::Stage& s = c.stages.front();
  const double a = std::fabs(s.helix_angle_deg) * M_PI / 180.0;
  const double v = s.direction * s.tip_speed * std::sin(a);
  const double omega =
      (s.helix_angle_deg > 0 ? 1.0 : -1.0) * s.tip_speed * std::cos(a) / c.blade_radius();
  Simulation sim = *deck.bed[threads];
  // The run's blade starts `clearance` above the bed and descends |v| * duration; here it
  // reaches that end of the stroke at the last timed step.
  const long warm =
      std::max(FT4_WARM_STEPS, std::lround(FT4_WARM_TIME / sim.time_step()));
  const long total = warm + FT4_ITERS * FT4_STEPS_PER_ITER;
  const double z_end = deck.bed_top + c.blade_clearance + v * s.duration;
  const double z_start = z_end - v * static_cast<double>(total) * sim.time_step();
  Wall blade;
  blade.name = "blade";
  blade.type = WallType::mesh;
  blade.material = sim.material_index(c.blade_material);
  blade.mesh = mesh;
  blade.grid = dem::MeshGrid(blade.mesh, std::max(c.diameter_max, 1e-4));
  blade.motion.origin0 = {0.0, 0.0, z_start - lo.z};
  blade.motion.segments.push_back({sim.time(), sim.time() + 10.0, {0.0, 0.0, v}, omega});
  // The spheres the blade would cut.
  std::vector<bool> keep(sim.particles().size(), true);
  std::vector<int> cand;
  for (std::size_t i = 0; i < keep.size(); ++i) {
    cand.clear();
    const Vec3 xb = sim.particles().x[i] - blade.motion.origin0;
    blade.grid.candidates_within(blade.mesh, xb, sim.particles().radius[i] + 2e-4, cand);
    if (!cand.empty()) keep[i] = false;
  }
  sim.remove_particles(keep);
  const int bw = sim.add_wall(std::move(blade));
  sim.run(warm);
  const long s0 = sim.step_count(), b0 = sim.neighbor_builds();
  const double c0 = process_cpu_s();
#ifdef FT4DEM_CALLGRIND
  CALLGRIND_START_INSTRUMENTATION;  // under valgrind --instr-atstart=no: the timed steps only
#endif
  for (auto _ : state) sim.run(FT4_STEPS_PER_ITER);
#ifdef FT4DEM_CALLGRIND
  CALLGRIND_STOP_INSTRUMENTATION;
#endif
  const double cpu = process_cpu_s() - c0;
  const double steps = static_cast<double>(sim.step_count() - s0);
  const double np = static_cast<double>(sim.particles().size());
  long blade_contacts = 0;
  for (const dem::ContactRecord& r : sim.contacts()) blade_contacts += r.wall == bw;
  state.counters["per_cpu_s"] = steps * np / cpu;
  state.counters["particle_steps_per_s"] =
      benchmark::Counter(steps * np, benchmark::Counter::kIsRate);
  state.counters["particles"] = np;
  state.counters["triangles"] = static_cast<double>(mesh.size());
  state.counters["depth"] =
      deck.bed_top - (sim.walls()[bw].origin.z + lo.z);  // m below the bed top, at the end
  state.counters["blade_contacts"] = static_cast<double>(blade_contacts);
  state.counters["pairs_per_particle"] = static_cast<double>(sim.pair_count()) / np;
  state.counters["threads"] = sim.threads();
  state.counters["time_step_s"] = sim.time_step();
  state.counters["skin_m"] = sim.skin();  // at the end (adaptive unless the deck fixes it)
  state.counters["steps_per_build"] = steps / static_cast<double>(sim.neighbor_builds() - b0);
  state.SetLabel(std::string(FT4_DECK_NAMES[deck_kind]) +
                 (kind == 0 ? " coarse" : " reference-stl"));
}

// The neighbour search of a rebuild (CellGrid::build and pairs, as Simulation::rebuild calls
// them) on the default deck's settled bed with its skin: microseconds a search, 1 and 2 threads.
void BM_PairSearch(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const Simulation& sim = *ft4_deck(0).bed[1];
  const dem::Particles& p = sim.particles();
  double r_max = 0.0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  dem::CellGrid grid;
  std::vector<dem::Pair> pairs;
  for (auto _ : state) {
    grid.build(sim.options().domain_lo, sim.options().domain_hi, 2.0 * r_max + sim.skin(), p.x);
    grid.pairs(p.x, p.radius, sim.skin(), pairs);
    benchmark::DoNotOptimize(pairs.data());
  }
  omp_set_num_threads(before);
  state.counters["particles"] = static_cast<double>(p.size());
  state.counters["pairs"] = static_cast<double>(pairs.size());
  state.counters["skin_m"] = sim.skin();
}

void pin_to_cpu(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  pthread_setaffinity_np(pthread_self(), sizeof set, &set);
}

void BM_CacheLineRoundTrip(benchmark::State& state) {
  if (std::thread::hardware_concurrency() < 2) {
    state.SkipWithError("needs two CPUs");
    return;
  }
  constexpr long TRIPS = 100000;
  alignas(64) std::atomic<long> ball{0};
  std::atomic<bool> done{false};
  std::thread partner([&] {  // answers each odd value with the next even one
    pin_to_cpu(1);
    long seen = 0;
    while (!done.load(std::memory_order_acquire)) {
      const long v = ball.load(std::memory_order_acquire);
      if (v != seen && (v & 1)) {
        ball.store(v + 1, std::memory_order_release);
        seen = v + 1;
      }
    }
  });
  pin_to_cpu(0);
  long v = 0;
  double seconds = 0.0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    for (long t = 0; t < TRIPS; ++t) {
      ball.store(++v, std::memory_order_release);
      while (ball.load(std::memory_order_acquire) == v) {
      }
      v = ball.load(std::memory_order_acquire);
    }
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  done.store(true, std::memory_order_release);
  partner.join();
  cpu_set_t all;  // the benchmarks after this one run on any CPU again
  CPU_ZERO(&all);
  for (unsigned c = 0; c < std::thread::hardware_concurrency(); ++c) CPU_SET(c, &all);
  pthread_setaffinity_np(pthread_self(), sizeof all, &all);
  state.counters["ns_per_round_trip"] =
      seconds * 1e9 / static_cast<double>(state.iterations() * TRIPS);
}

}  // namespace

BENCHMARK(BM_CacheLineRoundTrip)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_PairSearch)
    ->ArgNames({"threads"})
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(0.5);
BENCHMARK(BM_BoxBed)
    ->ArgNames({"n", "threads"})
    ->ArgsProduct({{500, 1000, 2000, 16000, 128000}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);
BENCHMARK(BM_Memory)->ArgNames({"n"})->Args({2000})->Args({16000})->Args({128000})->Iterations(1);
BENCHMARK(BM_Blade)
    ->ArgNames({"blade", "threads"})
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);
BENCHMARK(BM_Ft4)
    ->ArgNames({"deck", "blade", "threads"})
    ->ArgsProduct({{0}, {0, 1}, {1, 2}})
    ->Args({1, 0, 1})
    ->Args({1, 0, 2})
    ->Args({2, 0, 1})
    ->Args({3, 0, 1})
    ->Iterations(FT4_ITERS)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
