#include "dem/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <istream>
#include <limits>
#include <ostream>
#include <sstream>
#include <tuple>
#include <variant>

#include "core/error.hpp"
#include "dem/geometry/mesh_contact.hpp"
#include "dem/geometry/primitives.hpp"
#include "dem/pair_loop.hpp"
#include "dem/state_file.hpp"
#include "dem/wall_loop.hpp"

namespace ft4dem::dem {

namespace {
constexpr int CHUNK = 128;  // particles per chunk of the mesh candidate search at rebuilds
// Particles per chunk of the step's loops. Each chunk's wall-load partial sum is reduced in
// chunk order, so sums do not depend on threads. The half kick, the pair loop (a chunk's pairs
// are those of its particles: pairs are sorted by i) and the per-particle loop give each thread
// a contiguous run of chunks of about equal cost (partition_chunks(); the pair loop's and the
// particles' runs split apart a little where their costs differ), so a thread works on nearly
// the same particles, and their pairs, in every phase of every step: on the 2-core VM a
// cache line moved between cores costs ~220 ns, and the dynamic schedule this replaced, which
// moved most particles between the cores on every step, made two threads slower than one
// (BENCHMARKS.md, "Two threads that help").
constexpr int FORCE_CHUNK = 64;
int chunk_count(std::size_t particles) {
  return static_cast<int>((particles + FORCE_CHUNK - 1) / FORCE_CHUNK);
}
// Below this many chunks the step's loops (and the rebuild's loops by chunks) run on one thread:
// a parallel region costs more than it saves.
constexpr int PARALLEL_MIN_CHUNKS = 3;

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}
std::string fmt(const Vec3& v) {
  std::ostringstream s;
  s.precision(5);
  s << "(" << v.x << ", " << v.y << ", " << v.z << ") m";
  return s.str();
}
}  // namespace

Simulation::Simulation(SimulationOptions options) : options_(options) {}

int automatic_threads(std::size_t particles, int cores, double load_average) {
  const long busy = std::isfinite(load_average) ? std::lround(std::max(0.0, load_average)) : 0;
  const long idle = std::max(1L, static_cast<long>(cores) - busy);
  const long wanted = static_cast<long>(particles / Simulation::PARTICLES_PER_THREAD);
  return static_cast<int>(std::clamp(wanted, 1L, idle));
}

namespace {
// The load average when this process first chose a thread count: read once, so a run that
// re-chooses later (a resumed state, a copied bed) does not count its own load.
double load_at_start() {
  static const double load = [] {
    double l[1] = {0.0};
    return ::getloadavg(l, 1) == 1 ? l[0] : 0.0;
  }();
  return load;
}
}  // namespace

bool has_avx2() {
  static const bool yes = __builtin_cpu_supports("avx2");
  return yes;
}

bool has_avx512() {  // libgcc sets the feature only where the OS saves the ZMM registers
  static const bool yes = __builtin_cpu_supports("avx512f") && has_avx2();
  return yes;
}

void Simulation::choose_threads() {
  // As configured, or by automatic_threads(). Results do not depend on the choice.
  threads_ = options_.threads > 0
                 ? options_.threads
                 : automatic_threads(p_.size(), std::max(1, omp_get_num_procs()), load_at_start());
  omp_set_num_threads(threads_);
  if (initialized_) partition_chunks();
}

namespace {
// Boundaries of `threads` contiguous runs of chunks of about equal cost (`cost` cumulative:
// cost[c] is the cost of chunks [0, c)).
std::vector<int> split_by_cost(const std::vector<double>& cost, int threads) {
  const int nchunk = static_cast<int>(cost.size()) - 1;
  std::vector<int> at(static_cast<std::size_t>(threads) + 1, nchunk);
  at[0] = 0;
  int ch = 0;
  for (int t = 1; t < threads; ++t) {
    const double target = cost[nchunk] * t / threads;
    while (ch < nchunk && cost[ch + 1] <= target) ++ch;
    if (ch < nchunk && target - cost[ch] > cost[ch + 1] - target) ++ch;  // the nearer boundary
    at[t] = std::max(ch, at[t - 1]);
  }
  return at;
}
}  // namespace

// The cost of a chunk, in estimated instructions (callgrind, BENCHMARKS.md "Profile B after the
// two levers", the blade at full depth). Pair loop: a touching pair ~430, one within the skin
// only ~25 (touching at the rebuild stands for touching until the next), counted in the chunk of
// its j, whose thread takes it (compute_forces). Per-particle loop and half kick: a particle
// ~110 (it gathered its pairs, ~15 each, until they were added in place: without that term two
// threads ran 1.02-1.05x faster, BENCHMARKS.md "Each thread its own particles' sums"), and when
// it may touch a wall ~200 more, ~70 per mesh triangle it has as a candidate (mesh_contacts:
// 0.77e9 instructions over 5,000 steps, ~2,300 candidates a step) and ~600 per wall contact it
// holds (the slots and the law). The two loops are split separately: they need not cost alike
// per chunk. Returns chunk ch's two costs, of the pair loop and of the per-particle loop.
std::pair<double, double> Simulation::chunk_cost(int ch) const {
  const std::size_t n = p_.size();
  const std::size_t b = std::size_t(ch) * FORCE_CHUNK, e = std::min(n, b + FORCE_CHUNK);
  double cp = 0.0, cq = 0.0;
  for (std::size_t j = b; j < e; ++j) {
    for (int r = jref_begin_[j]; r < jref_begin_[j + 1]; ++r) {
      const int i = pairs_[jref_[r]].i;
      const double reach = p_.radius[i] + p_.radius[j];
      cp += norm2(p_.x[i] - p_.x[j]) < reach * reach ? 430.0 : 25.0;
    }
  }
  for (std::size_t i = b; i < e; ++i) {
    cq += 110.0;
    if (wall_any_[i] || wall_slot_count_[i] > 0) {
      int candidates = 0;
      for (std::size_t k = 0; k < walls_.size(); ++k)
        if (walls_[k].type == WallType::mesh)
          candidates += mesh_cand_begin_[k][i + 1] - mesh_cand_begin_[k][i];
      cq += 200.0 + 70.0 * candidates + 600.0 * wall_slot_count_[i];
    }
  }
  return {cp, cq};
}

// The splits by a pass of their own over the chunks' costs (a change of the thread count; a
// rebuild sums the costs in its wall masks' pass and calls split_by_costs()).
void Simulation::partition_chunks() {
  const std::size_t n = p_.size();
  // Only with lists built for these particles (choose_threads() may run before a rebuild):
  // without a split the loops split the chunks evenly.
  bool built = pair_begin_.size() == n + 1 && jref_begin_.size() == n + 1 &&
               wall_any_.size() == n && wall_slot_count_.size() == n &&
               mesh_cand_begin_.size() == walls_.size();
  for (std::size_t k = 0; k < walls_.size() && built; ++k)
    built = walls_[k].type != WallType::mesh || mesh_cand_begin_[k].size() == n + 1;
  if (threads_ <= 1 || !built) {
    thread_chunk_.clear();
    thread_pair_chunk_.clear();
    return;
  }
  const int nchunk = chunk_count(n);
  std::vector<double> pair_cost(static_cast<std::size_t>(nchunk) + 1, 0.0);
  std::vector<double> particle_cost(static_cast<std::size_t>(nchunk) + 1, 0.0);
  // Each chunk's cost, by the threads' present runs of chunks (their particles' data is in their
  // cores' caches).
#pragma omp parallel if (nchunk >= PARALLEL_MIN_CHUNKS)
  for (auto [ch, c1] = my_chunks(thread_chunk_, nchunk); ch < c1; ++ch)
    std::tie(pair_cost[ch + 1], particle_cost[ch + 1]) = chunk_cost(ch);
  split_by_costs(pair_cost, particle_cost);
}

void Simulation::split_by_costs(std::vector<double>& pair_cost,
                                std::vector<double>& particle_cost) {
  const int nchunk = static_cast<int>(pair_cost.size()) - 1;
  for (int ch = 0; ch < nchunk; ++ch) {  // cumulative, summed in order
    pair_cost[ch + 1] += pair_cost[ch];
    particle_cost[ch + 1] += particle_cost[ch];
  }
  thread_chunk_ = split_by_cost(particle_cost, threads_);
  thread_pair_chunk_ = split_by_cost(pair_cost, threads_);
}

std::pair<int, int> Simulation::my_chunks(const std::vector<int>& split, int nchunk) const {
  const int team = omp_get_num_threads();
  if (team == 1) return {0, nchunk};
  const int t = omp_get_thread_num();
  if (static_cast<int>(split.size()) == team + 1 && split[team] == nchunk)
    return {split[t], split[t + 1]};
  return {static_cast<int>(static_cast<long>(nchunk) * t / team),  // an even split
          static_cast<int>(static_cast<long>(nchunk) * (t + 1) / team)};
}

void Simulation::set_threads(int threads) {
  options_.threads = std::max(0, threads);
  if (initialized_) choose_threads();
}

int Simulation::add_material(const Material& m) {
  materials_.push_back(m);
  const int old = nmat_;
  nmat_ = static_cast<int>(materials_.size());
  std::vector<PairParams> pp(nmat_ * nmat_);
  std::vector<char> def(nmat_ * nmat_, 0);
  std::vector<Interaction> in(nmat_ * nmat_);
  for (int a = 0; a < old; ++a)
    for (int b = 0; b < old; ++b) {
      pp[a * nmat_ + b] = pair_params_[a * old + b];
      def[a * nmat_ + b] = pair_defined_[a * old + b];
      in[a * nmat_ + b] = interactions_[a * old + b];
    }
  pair_params_ = std::move(pp);
  pair_defined_ = std::move(def);
  interactions_ = std::move(in);
  initialized_ = false;
  return nmat_ - 1;
}

int Simulation::material_index(const std::string& name) const {
  for (int k = 0; k < nmat_; ++k)
    if (materials_[k].name == name) return k;
  return -1;
}

void Simulation::set_interaction(int a, int b, const Interaction& in) {
  const PairParams p = make_pair_params(materials_[a], materials_[b], in);
  for (const auto& [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
    pair_params_[x * nmat_ + y] = p;
    pair_defined_[x * nmat_ + y] = 1;
    interactions_[x * nmat_ + y] = in;
  }
  initialized_ = false;
}

bool Simulation::has_interaction(int a, int b) const { return pair_defined_[a * nmat_ + b]; }

long Simulation::add_particle(int material, double radius, const Vec3& x, const Vec3& v,
                              const Vec3& w, long given_id) {
  const long id = given_id >= 0 ? given_id : next_id_;
  next_id_ = std::max(next_id_, id + 1);
  p_.add(id, material, radius, materials_[material].density, x, v, w);
  initialized_ = false;
  return id;
}

int Simulation::add_wall(Wall wall) {
  if (wall.type == WallType::mesh) {
    double reach = 0.0;
    for (const Vec3& v : wall.mesh.vertices)
      reach = std::max(reach, norm(v - wall.motion.axis * dot(v, wall.motion.axis)));
    wall.mesh_reach = reach;
  }
  if (wall.control.active) {
    const LoadControl& c = wall.control;
    const std::string what = "wall \"" + wall.name + "\": load control: ";
    if (std::fabs(norm(c.direction) - 1.0) > 1e-9)
      throw InputError(what + "direction must be a unit vector");
    if (!(c.target_force > 0.0) || !std::isfinite(c.target_force))
      throw InputError(what + "target force must be > 0 N and finite");
    if (!(c.max_speed > 0.0) || !std::isfinite(c.max_speed))
      throw InputError(what + "max speed must be > 0 m/s and finite");
    if (!(c.band > 0.0 && c.band <= 1.0)) throw InputError(what + "band must be in (0, 1]");
    if (!(c.integral_time >= 0.0) || !std::isfinite(c.integral_time))
      throw InputError(what + "integral time must be >= 0 s (0 = none) and finite");
    for (const MotionSegment& m : wall.motion.segments)
      if (!(m.velocity == Vec3{}))
        throw InputError(what + "a load-controlled wall's prescribed motion may only rotate it");
  }
  wall.set_pose(time_);
  walls_.push_back(std::move(wall));
  wall_loads_.emplace_back();
  initialized_ = false;
  return static_cast<int>(walls_.size()) - 1;
}

int Simulation::wall_index(const std::string& name) const {
  for (std::size_t k = 0; k < walls_.size(); ++k)
    if (walls_[k].name == name) return static_cast<int>(k);
  return -1;
}

void Simulation::remove_particles(const std::vector<bool>& keep) {
  const std::size_t n_old = p_.size();
  const std::vector<int> map = p_.compact(keep);
  // Carry pair history of kept pairs (remapped indices keep (i, j) order).
  std::vector<Pair> pairs;
  std::vector<ContactHistory> hist;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const int i = map[pairs_[k].i], j = map[pairs_[k].j];
    if (i < 0 || j < 0) continue;
    pairs.push_back({i, j});
    hist.push_back(pair_history_[k]);
  }
  pairs_ = std::move(pairs);
  pair_history_ = std::move(hist);
  ++pairs_gen_;
  near_valid_ = false;
  // A kept particle's wall contacts move with it (the next rebuild gives the blocks).
  std::vector<WallSlot> in_use = wall_slots_in_use(&keep);
  std::vector<int> count(p_.size(), 0);
  for (std::size_t i = 0; i < n_old && i < wall_slot_count_.size(); ++i)
    if (map[i] >= 0) count[map[i]] = wall_slot_count_[i];
  wall_slot_count_ = std::move(count);
  take_wall_slots(std::move(in_use));
  initialized_ = false;
}

double Simulation::rayleigh_time_step(double fraction) const {
  double t = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p_.size(); ++i)
    t = std::min(t, rayleigh_time(p_.radius[i], materials_[p_.material[i]]));
  return fraction * t;
}

// ---------------------------------------------------------------------------------------------
// Setup

LawChoice Simulation::law() const {
  // Normal and tangential slots have one model each; the rolling model comes from the
  // interactions (one for all pairs with rolling friction), cohesion is on when any pair has it.
  bool cohesion = false;
  std::string rolling = "none";
  for (int a = 0; a < nmat_; ++a)
    for (int b = 0; b < nmat_; ++b) {
      if (!pair_defined_[a * nmat_ + b]) continue;
      const Interaction& in = interactions_[a * nmat_ + b];
      if (in.cohesion_energy_density > 0.0) cohesion = true;
      if (in.rolling_friction > 0.0 && in.rolling_model != "none") {
        if (rolling != "none" && rolling != in.rolling_model)
          throw InputError("interactions: all pairs with rolling friction must use the same "
                           "rolling_model (one of " + model_name_list<RollingModel>() +
                           "); found \"" + rolling + "\" and \"" + in.rolling_model + "\"");
        rolling = in.rolling_model;
      }
    }
  const LawOptions& o = options_.law;
  auto pick = [&](auto slot, const std::string& name) {
    using Slot = typename decltype(slot)::type;
    std::optional<Slot> m = make_model<Slot>(name, o);
    if (!m)
      throw InputError("interactions: unknown model \"" + name + "\" (one of " +
                       model_name_list<Slot>() + ")");
    return *m;
  };
  return {pick(std::type_identity<NormalModel>{}, "hertz"),
          pick(std::type_identity<TangentialModel>{}, "mindlin"),
          pick(std::type_identity<RollingModel>{}, rolling),
          pick(std::type_identity<CohesionModel>{}, cohesion ? "sjkr2" : "none")};
}

void Simulation::choose_law() {
  law_ = law();
  force_fn_ = visit_law(law_, [](const auto& l) { return force_fn_for(l); });
  const int asked = options_.pair_lanes;
  if (asked != 0 && asked != 1 && asked != 2 && asked != 4 && asked != 8)
    throw InputError("simulation: pair_lanes must be 0, 1, 2, 4 or 8, not " +
                     std::to_string(asked));
  if (!(options_.near_skin > 0.0 && options_.near_skin <= 1.0))
    throw InputError("simulation: near_skin must be in (0, 1] (a fraction of the skin), not " +
                     fmt(options_.near_skin));
  if (options_.near_list < -1 || options_.near_list > 1)
    throw InputError("simulation: near_list must be -1 (never), 0 (automatic) or 1 (always), "
                     "not " + std::to_string(options_.near_list));
  const bool lanes = visit_law(law_, [](const auto& l) {
    return lanes::has_lanes<std::decay_t<decltype(l)>>;
  });
  pair_width_ = !lanes ? 1 : asked == 0 ? 8 : asked;
  if (pair_width_ == 8 && !has_avx512()) pair_width_ = 4;
  if (pair_width_ == 4 && !has_avx2()) pair_width_ = 2;
}

void Simulation::initialize() {
  ahead_.on = false;
  if (p_.size() == 0 && walls_.empty()) throw InputError("the simulation has no particles");
  if (!(dt_ > 0.0)) throw InputError("time step is not set (must be > 0 s)");
  // Every pair of materials that can touch needs an interaction.
  std::vector<char> used(nmat_, 0);
  for (int m : p_.material) used[m] = 1;
  for (int a = 0; a < nmat_; ++a) {
    if (!used[a]) continue;
    for (int b = 0; b < nmat_; ++b)
      if (used[b] && !pair_defined_[a * nmat_ + b])
        throw InputError("no [[interactions]] entry for materials \"" + materials_[a].name +
                         "\" and \"" + materials_[b].name + "\"");
    for (const Wall& w : walls_)
      if (!pair_defined_[a * nmat_ + w.material])
        throw InputError("no [[interactions]] entry for materials \"" + materials_[a].name +
                         "\" and \"" + materials_[w.material].name + "\" (wall \"" + w.name +
                         "\")");
  }
  skin_ = initial_skin();
  choose_law();
  if (wall_slot_count_.size() != p_.size()) {  // particles added: no slots yet (rebuild())
    wall_slot_begin_.resize(p_.size(), -1);
    wall_slot_count_.resize(p_.size(), 0);
  }
  wall_loads_.assign(walls_.size(), {});
  update_walls(time_);
  choose_threads();
  rebuild();
  initialized_ = true;
  // Forces at the current state. A force evaluation also advances the contact history (the
  // tangential and rolling springs integrate over dt); this one is not a time step, so the
  // history is restored: preparing twice, or re-preparing after adding a wall, changes nothing.
  const std::vector<ContactHistory> pair_history = pair_history_;
  const std::vector<WallSlot> wall_slots = wall_slots_;
  const std::vector<int> wall_slot_count = wall_slot_count_;
  (this->*force_fn_)(false);
  control_walls();
  pair_history_ = pair_history;
  wall_slots_ = wall_slots;
  wall_slot_count_ = wall_slot_count;
  near_valid_ = false;  // the history put back: the next near list resets its pairs apart
}

void Simulation::update_walls(double t) {
  for (Wall& w : walls_) w.set_pose(t);
}

bool Simulation::needs_rebuild() const {
  const double half = 0.5 * skin_;
  const double max_d = std::sqrt(max_disp2_);  // found by integrate_first_half()
  if (max_d > half) return true;
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    const Wall& w = walls_[k];
    if (w.type != WallType::mesh || !w.moves()) continue;
    const double wall_d = norm(w.origin - wall_origin_at_build_[k]) +
                          std::fabs(w.angle - wall_angle_at_build_[k]) * w.mesh_reach;
    if (max_d + wall_d > skin_) return true;
  }
  return false;
}

bool Simulation::start_near() {
  // Near lists of pairs: as configured, or where the pairs a thread takes are many enough.
  // Near lists of the walls on their own (automatic only): where a mesh has many candidates
  // a particle (mesh_dense_, MESH_NEAR_MIN_CANDIDATES).
  bool mesh = false;
  for (std::uint8_t dense : mesh_dense_) mesh |= dense != 0;
  const bool pairs_on = options_.near_list == 0
                            ? pairs_.size() >= NEAR_MIN_PAIRS_PER_THREAD * std::size_t(threads_)
                            : options_.near_list > 0;
  const bool on = pairs_on || (options_.near_list == 0 && mesh);
  if (on != near_on_ || pairs_on != near_pairs_on_) {
    near_on_ = on;
    near_pairs_on_ = pairs_on;
    near_valid_ = false;
  }
  if (!near_on_) return false;
  // A pair apart by more than near_skin_ when the list was made cannot touch while no particle
  // has moved half of it; a particle further than near_skin_ from a fixed analytic wall cannot
  // touch it while it has moved less than near_skin_, nor a mesh triangle while its move and
  // the mesh's -- its origin's and its turn times its reach, as for a rebuild -- add up to
  // less (a hair less each, for the rounding of the tests).
  const double reach = near_skin_ * (1.0 - 1e-9);
  const double moved = std::sqrt(max_near_disp2_);
  bool valid = near_valid_ && (near_pairs_on_ ? 2.0 * moved < reach : moved < reach);
  for (std::size_t k = 0; k < walls_.size() && valid; ++k) {
    const Wall& w = walls_[k];
    if (!mesh_thin_[k]) continue;
    const double wall_d = norm(w.origin - wall_origin_at_near_[k]) +
                          std::fabs(w.angle - wall_angle_at_near_[k]) * w.mesh_reach;
    valid = moved + wall_d < reach;
  }
  if (valid) return false;
  near_skin_ = options_.near_skin * skin_;
  x_at_near_.resize(p_.size());
  wall_near_now_.resize(p_.size());
  wall_now_.resize(p_.size());
  wall_origin_at_near_.resize(walls_.size());
  wall_angle_at_near_.resize(walls_.size());
  mesh_near_count_.resize(walls_.size());
  mesh_thin_.assign(walls_.size(), 0);
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    wall_origin_at_near_[k] = walls_[k].origin;
    wall_angle_at_near_[k] = walls_[k].angle;
    mesh_thin_[k] = walls_[k].type == WallType::mesh &&
                    (options_.near_list > 0 || (k < mesh_dense_.size() && mesh_dense_[k]));
    mesh_near_count_[k].resize(mesh_thin_[k] ? p_.size() : 0);
  }
  max_near_disp2_ = 0.0;
  near_valid_ = true;
  ++near_gen_;
  return true;
}

void Simulation::near_particles(std::size_t first, std::size_t last) {
  // Of the analytic walls near a particle at the rebuild, those within the near skin now; of
  // its mesh candidates, those within the near skin now, put first in its span. A particle near
  // none of them is not looked at.
  for (std::size_t i = first; i < last; ++i) {
    const double r = p_.radius[i];
    const std::uint32_t mask =
        wall_near_[i] ? analytic_walls_within(i, r + near_skin_, wall_near_[i]) : 0u;
    bool mesh = false;
    for (std::size_t k = 0; k < walls_.size(); ++k) {
      const Wall& w = walls_[k];
      if (w.type != WallType::mesh) continue;
      const int b = mesh_cand_begin_[k][i], e = mesh_cand_begin_[k][i + 1];
      if (!mesh_thin_[k]) {
        mesh |= e > b;
        continue;
      }
      int* cand = mesh_cand_[k].data();
      int kept = b;
      if (b < e) {
        const Vec3 xb = w.to_body(p_.x[i]);
        const double reach = r + near_skin_;
        const MeshGrid::Probe probe = MeshGrid::probe(xb, reach);
        for (int c = b; c < e; ++c) {
          const int t = cand[c];
          if (!w.grid.may_touch(t, probe)) continue;
          const Vec3 q = closest_point_on_triangle(xb, w.mesh.vertex(t, 0), w.mesh.vertex(t, 1),
                                                   w.mesh.vertex(t, 2));
          if (norm2(xb - q) < reach * reach) std::swap(cand[kept++], cand[c]);
        }
      }
      mesh_near_count_[k][i] = kept - b;
      mesh |= kept > b;
    }
    wall_near_now_[i] = mask;
    wall_now_[i] = wall_any_[i] && (mask != 0u || walls_.size() > 32 || mesh);
    x_at_near_[i] = p_.x[i];
  }
}

double Simulation::initial_skin() const {
  if (options_.skin > 0.0) return options_.skin;
  double r_min = std::numeric_limits<double>::infinity();
  for (double r : p_.radius) r_min = std::min(r_min, r);
  return SKIN_START * (std::isfinite(r_min) ? r_min : 1.0);
}

// The adaptive skin. A larger skin keeps more pairs that do not touch in the list (each costs
// its distance test and the zeroing of its buffers every step) and rebuilds less often. Per
// particle, a rebuild costs about REBUILD_PER_SKIN_PAIR steps of one such pair (BENCHMARKS.md,
// "An adaptive skin": set so that the FT4 bed at Y = 2e7 Pa settles near 0.2 of the smallest
// radius, the fastest of the fixed skins there, 0.5 (the old default) to 0.05; at 2e11 the
// fastest skins are the smallest, and the rule keeps it at SKIN_MIN). The sum of
// the two costs is least where they are equal, skin pairs per particle x steps between rebuilds
// = REBUILD_PER_SKIN_PAIR; both grow in proportion to the skin, so the skin that balances them
// is the present one times the square root of their ratio (at most SKIN_CHANGE either way at
// one rebuild). Only the time steps taken and the pairs present enter: the same choice for any
// thread count, and no result depends on it.
namespace {
constexpr double REBUILD_PER_SKIN_PAIR = 100.0;
constexpr double SKIN_CHANGE = 2.0;
}  // namespace

void Simulation::adapt_skin() {
  const long interval = steps_ - steps_at_build_;
  const std::size_t n = p_.size();
  if (options_.skin > 0.0 || interval <= 0 || n == 0) return;
  std::size_t touching = 0;
  for (const Pair& q : pairs_) {
    const double s = p_.radius[q.i] + p_.radius[q.j];
    touching += norm2(p_.x[q.i] - p_.x[q.j]) < s * s;
  }
  const double balance =
      static_cast<double>(pairs_.size() - touching) / static_cast<double>(n) * interval;
  const double f = balance > 0.0 ? std::sqrt(REBUILD_PER_SKIN_PAIR / balance) : SKIN_CHANGE;
  double r_min = std::numeric_limits<double>::infinity();
  for (double r : p_.radius) r_min = std::min(r_min, r);
  skin_ = std::clamp(skin_ * std::clamp(f, 1.0 / SKIN_CHANGE, SKIN_CHANGE), SKIN_MIN * r_min,
                     SKIN_MAX * r_min);
}

void Simulation::find_uniform() {
  const std::size_t n = p_.size();
  uniform_ = {};
  if (n == 0) return;
  for (std::size_t i = 1; i < n; ++i)
    if (p_.material[i] != p_.material[0] || p_.radius[i] != p_.radius[0] ||
        p_.mass[i] != p_.mass[0] || p_.inertia[i] != p_.inertia[0])
      return;
  const ContactBody b = body(0);
  uniform_ = {true, p_.material[0], p_.radius[0], p_.mass[0], p_.inertia[0],
              effective_with<Partner::particle>(b, b)};
}

// A rebuild's new pair list taken: the history of every pair in both lists carried over, the
// per-pair arrays sized, the CSR of the pairs by i and by j.
void Simulation::adopt_pairs(std::vector<Pair>& pairs) {
  const std::size_t n = p_.size();
  // Carry history over: both lists are sorted by (i, j).
  std::vector<ContactHistory> hist(pairs.size());
  for (std::size_t a = 0, b = 0; a < pairs.size() && b < pairs_.size();) {
    if (pairs[a] == pairs_[b]) hist[a++] = pair_history_[b++];
    else if (pairs[a] < pairs_[b]) ++a;
    else ++b;
  }
  pairs_ = std::move(pairs);
  pair_history_ = std::move(hist);
  find_uniform();
  const std::size_t np = pairs_.size();
  ++pairs_gen_;
  own_end_.resize(n);
  // i's share of a pair across two threads' runs only where two threads or more take the pairs
  // (compute_forces()); one thread adds every pair in place and holds none: 48 bytes a pair.
  if (threads_ > 1) {
    pair_force_.assign(np, {});
    pair_torque_i_.assign(np, {});
  } else {
    std::vector<Vec3>().swap(pair_force_);
    std::vector<Vec3>().swap(pair_torque_i_);
  }
  pair_fn_.assign(np, 0.0);
  pair_ft2_.assign(np, 0.0);
  pair_begin_.assign(n + 1, 0);
  jref_begin_.assign(n + 1, 0);
  for (const Pair& pr : pairs_) {
    ++pair_begin_[pr.i + 1];
    ++jref_begin_[pr.j + 1];
  }
  for (std::size_t i = 0; i < n; ++i) {
    pair_begin_[i + 1] += pair_begin_[i];
    jref_begin_[i + 1] += jref_begin_[i];
  }
  jref_.resize(np);
  {
    std::vector<int> fill(jref_begin_.begin(), jref_begin_.end() - 1);
    for (std::size_t k = 0; k < np; ++k) jref_[fill[pairs_[k].j]++] = static_cast<int>(k);
  }
}

void Simulation::rebuild() {
  const std::size_t n = p_.size();
  double r_max = 0.0;
  for (double r : p_.radius) r_max = std::max(r_max, r);
  const long outside =
      grid_.build(options_.domain_lo, options_.domain_hi, 2.0 * r_max + skin_, p_.x);
  if (outside >= 0) diagnose_particle(static_cast<int>(outside), "left the simulation domain");
  std::vector<Pair> pairs;
  grid_.pairs(p_.x, p_.radius, skin_, pairs);
  // Then two independent parts in one region: the pair list taken with its history and the
  // per-pair arrays (serial, one thread: `single nowait`), and each mesh's candidates by chunks
  // of particles (the other threads start on them at once, the first joins when done:
  // BENCHMARKS.md, "A rebuild's two parts side by side").
  mesh_cand_begin_.assign(walls_.size(), {});
  mesh_cand_.assign(walls_.size(), {});
  wall_origin_at_build_.resize(walls_.size());
  wall_angle_at_build_.resize(walls_.size());
  const int nchunk_mesh = static_cast<int>((n + CHUNK - 1) / CHUNK);
  std::vector<std::vector<std::vector<int>>> counts(walls_.size()), items(walls_.size());
  bool any_mesh = false;
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    wall_origin_at_build_[k] = walls_[k].origin;
    wall_angle_at_build_[k] = walls_[k].angle;
    if (walls_[k].type != WallType::mesh) continue;
    any_mesh = true;
    counts[k].resize(static_cast<std::size_t>(nchunk_mesh));
    items[k].resize(static_cast<std::size_t>(nchunk_mesh));
  }
#pragma omp parallel if (any_mesh && nchunk_mesh > 1)
  {
#pragma omp single nowait
    adopt_pairs(pairs);
    for (std::size_t k = 0; k < walls_.size(); ++k) {
      const Wall& w = walls_[k];
      if (w.type != WallType::mesh) continue;
      Vec3 lo, hi;
      w.mesh.bounds(lo, hi);
#pragma omp for schedule(dynamic, 1) nowait
      for (int ch = 0; ch < nchunk_mesh; ++ch) {
        std::vector<int> count, item;  // moved into place at the end (as in CellGrid::pairs)
        count.reserve(CHUNK);
        for (std::size_t i = ch * CHUNK; i < std::min(n, std::size_t(ch + 1) * CHUNK); ++i) {
          const Vec3 pb = w.to_body(p_.x[i]);
          const double reach = p_.radius[i] + skin_;
          const std::size_t before = item.size();
          if (pb.x > lo.x - reach && pb.y > lo.y - reach && pb.z > lo.z - reach &&
              pb.x < hi.x + reach && pb.y < hi.y + reach && pb.z < hi.z + reach)
            w.grid.candidates_within(w.mesh, pb, reach, item);
          count.push_back(static_cast<int>(item.size() - before));
        }
        counts[k][ch] = std::move(count);
        items[k][ch] = std::move(item);
      }
    }
  }
  mesh_dense_.assign(walls_.size(), 0);
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    if (walls_[k].type != WallType::mesh) continue;
    auto& begin = mesh_cand_begin_[k];
    auto& cands = mesh_cand_[k];
    begin.assign(1, 0);
    begin.reserve(n + 1);
    std::size_t holders = 0;
    for (int ch = 0; ch < nchunk_mesh; ++ch) {
      for (int c : counts[k][ch]) {
        begin.push_back(begin.back() + c);
        holders += c > 0;
      }
      cands.insert(cands.end(), items[k][ch].begin(), items[k][ch].end());
    }
    mesh_dense_[k] = cands.size() >= MESH_NEAR_MIN_CANDIDATES * holders && holders > 0;
  }
  // Per particle, by the threads' runs of chunks of the step's loops: at two threads a particle's
  // data is in the cache of the core that stepped it, and read by the other core it cost ~220 ns
  // a cache line (BENCHMARKS.md, "The walls' law in lanes").
  //  - Analytic walls near it: one beyond r + skin now stays beyond r until the next rebuild (a
  //    particle moves less than skin/2 before it), so it is skipped in the force loop. Moving
  //    analytic walls, and walls past the mask's 32 bits, are always tested.
  //  - Whether it may touch any wall until the next rebuild: an analytic wall near it, a wall
  //    past the mask's 32 bits, or a mesh candidate. The force loop calls find_wall_contacts()
  //    only for these and for particles still holding a wall contact.
  //  - Its position now, for needs_rebuild().
  //  - With more than one thread, the chunk's estimated costs, for the split of the chunks
  //    until the next rebuild (in this pass: one parallel region a rebuild fewer).
  wall_near_.assign(n, 0u);
  wall_any_.assign(n, 0);
  x_at_build_.resize(n);
  const int nchunk = chunk_count(n);
  const bool costs = threads_ > 1;
  std::vector<double> pair_cost(costs ? static_cast<std::size_t>(nchunk) + 1 : 0, 0.0);
  std::vector<double> particle_cost(pair_cost.size(), 0.0);
#pragma omp parallel if (nchunk >= PARALLEL_MIN_CHUNKS)
  for (auto [ch, c1] = my_chunks(thread_chunk_, nchunk); ch < c1; ++ch) {
    const std::size_t end = std::min(n, std::size_t(ch + 1) * FORCE_CHUNK);
    for (std::size_t i = std::size_t(ch) * FORCE_CHUNK; i < end; ++i) {
      const std::uint32_t mask = analytic_walls_within(i, p_.radius[i] + skin_, ~0u);
      wall_near_[i] = mask;
      wall_any_[i] = mask != 0u || walls_.size() > 32 || has_mesh_candidates(i);
      x_at_build_[i] = p_.x[i];
    }
    if (costs) std::tie(pair_cost[ch + 1], particle_cost[ch + 1]) = chunk_cost(ch);
  }
  assign_wall_blocks();
  steps_at_build_ = steps_;
  ++builds_;
  near_valid_ = false;
  if (costs) {
    split_by_costs(pair_cost, particle_cost);
  } else {
    thread_chunk_.clear();
    thread_pair_chunk_.clear();
  }
}

std::uint32_t Simulation::analytic_walls_within(std::size_t i, double reach,
                                                std::uint32_t of) const {
  std::uint32_t mask = 0;
  for (std::size_t k = 0; k < walls_.size() && k < 32; ++k) {
    const Wall& w = walls_[k];
    if (w.type == WallType::mesh || !(of >> k & 1u)) continue;
    bool near = w.moves();
    if (!near) {
      const Vec3 xb = w.to_body(p_.x[i]);
      switch (w.type) {
        case WallType::plane:
          near = plane_contact(w.point, w.normal, xb, reach).has_value();
          break;
        case WallType::disc:
          near = disc_contact(w.point, w.normal, w.radius, xb, reach).has_value();
          break;
        case WallType::cylinder: {
          // Radial distance to the wall bounds the distance to the wall and its rims from
          // below for a particle inside the radius.
          const Vec3 rel = xb - w.point;
          const double rho = norm(rel - w.normal * dot(rel, w.normal));
          near = w.radius - rho < reach;
          break;
        }
        case WallType::mesh: break;
      }
    }
    if (near) mask |= 1u << k;
  }
  return mask;
}

bool Simulation::has_mesh_candidates(std::size_t i) const {
  for (std::size_t k = 0; k < walls_.size(); ++k)
    if (walls_[k].type == WallType::mesh && mesh_cand_begin_[k][i] != mesh_cand_begin_[k][i + 1])
      return true;
  return false;
}

void Simulation::assign_wall_blocks() {
  const std::size_t n = p_.size();
  std::size_t blocks = 0;
  for (std::size_t i = 0; i < n; ++i) blocks += wall_any_[i] || wall_slot_count_[i] > 0;
  wall_slots_next_.resize(blocks * MAX_WALL_CONTACTS);
  int next = 0;  // the next block's first slot
  for (std::size_t i = 0; i < n; ++i) {
    const int count = wall_slot_count_[i];
    if (!wall_any_[i] && count == 0) {
      wall_slot_begin_[i] = -1;
      continue;
    }
    if (count > 0) std::copy_n(slots_of(i), count, &wall_slots_next_[next]);
    wall_slot_begin_[i] = next;
    next += MAX_WALL_CONTACTS;
  }
  std::swap(wall_slots_, wall_slots_next_);
}

std::vector<Simulation::WallSlot> Simulation::wall_slots_in_use(
    const std::vector<bool>* keep) const {
  std::vector<WallSlot> in_use;
  for (std::size_t i = 0; i < wall_slot_count_.size(); ++i)
    if (wall_slot_count_[i] > 0 && (!keep || (*keep)[i]))
      in_use.insert(in_use.end(), slots_of(i), slots_of(i) + wall_slot_count_[i]);
  return in_use;
}

void Simulation::take_wall_slots(std::vector<WallSlot> in_use) {
  wall_slot_begin_.assign(wall_slot_count_.size(), -1);
  int from = 0;
  for (std::size_t i = 0; i < wall_slot_count_.size(); ++i) {
    if (wall_slot_count_[i] == 0) continue;
    wall_slot_begin_[i] = from;
    from += wall_slot_count_[i];
  }
  wall_slots_ = std::move(in_use);
}

// ---------------------------------------------------------------------------------------------
// The step: velocity Verlet (as LIGGGHTS nve/sphere).
//   1. half kick and drift: v += dt/2 F/m, w += dt/2 T/I, x += dt v
//   2. time advances; walls move to their pose at the new time
//   3. neighbour lists rebuilt if a particle (or a moving mesh) has moved far enough
//   4. forces: particle pairs, then per particle: walls, gravity, sums (wall loads summed
//      at the contact points)
//   5. half kick: v += dt/2 F/m, w += dt/2 T/I (in the per-particle loop of 4, right after
//      each particle's force is complete: one pass over the particles fewer)

void Simulation::step() {
  if (!initialized_) initialize();
  if (ahead_.on && ahead_.dt == dt_ && ahead_.x.size() == p_.size()) take_ahead();
  else integrate_first_half();
  ahead_.on = false;
  time_ += dt_;
  ++steps_;
  for (Wall& w : walls_)
    if (w.control.active) {
      w.control.offset += w.control.direction * (w.control.speed * dt_);
      w.control.turned += w.control.spin * dt_;
    }
  update_walls(time_);
  if (needs_rebuild()) {
    adapt_skin();
    rebuild();
  }
  (this->*force_fn_)(true);
  control_walls();
}

void Simulation::control_walls() {
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    LoadControl& c = walls_[k].control;
    if (c.active) c.update(-dot(wall_loads_[k].force, c.direction), dt_);
  }
}

void Simulation::take_ahead() {
  std::swap(p_.x, ahead_.x);
  std::swap(p_.v, ahead_.v);
  std::swap(p_.w, ahead_.w);
  max_disp2_ = ahead_.max_disp2;
  max_near_disp2_ = ahead_.max_near_disp2;
}

// The first half kick and drift where no step computed them ahead (the first step, or after a
// change). compute_forces() computes the same ahead, operation for operation; a difference
// between the two would show in the resume tests (a resumed run takes this path at its first
// step, the uninterrupted one the ahead path).
void Simulation::integrate_first_half() {
  const std::size_t n = p_.size();
  const int nchunk = chunk_count(n);
  const double h = 0.5 * dt_;
  double max_d2 = 0.0;  // largest displacement since the last rebuild, for needs_rebuild()
  double max_near_d2 = 0.0;  // and since the near list (start_near())
  const Vec3* x_near = near_on_ && near_valid_ ? x_at_near_.data() : nullptr;
  // A bed of one kind of sphere: h / m and h / I once (the same bits as per particle).
  const bool one_kind = uniform_.on;
  const double h_m = one_kind ? h / uniform_.mass : 0.0;
  const double h_i = one_kind ? h / uniform_.inertia : 0.0;
#pragma omp parallel reduction(max : max_d2, max_near_d2) if (nchunk >= PARALLEL_MIN_CHUNKS)
  {
    const auto [c0, c1] = my_chunks(thread_chunk_, nchunk);
    const std::size_t end = std::min(n, std::size_t(c1) * FORCE_CHUNK);
    for (std::size_t i = std::size_t(c0) * FORCE_CHUNK; i < end; ++i) {
      p_.v[i] += p_.f[i] * (one_kind ? h_m : h / p_.mass[i]);
      p_.w[i] += p_.t[i] * (one_kind ? h_i : h / p_.inertia[i]);
      p_.x[i] += p_.v[i] * dt_;
      max_d2 = std::max(max_d2, norm2(p_.x[i] - x_at_build_[i]));
      if (x_near) max_near_d2 = std::max(max_near_d2, norm2(p_.x[i] - x_near[i]));
    }
  }
  max_disp2_ = max_d2;
  max_near_disp2_ = max_near_d2;
}

template <class Law>
void Simulation::compute_forces(bool kick) {
  const std::size_t n = p_.size();
  const int nchunk = chunk_count(n);
  const Law law{std::get<typename Law::NormalType>(law_.normal),
                std::get<typename Law::TangentialType>(law_.tangential),
                std::get<typename Law::RollingType>(law_.rolling),
                std::get<typename Law::CohesionType>(law_.cohesion)};
  const WallConventions& wc = options_.wall;
  const double dt = dt_;
  // The largest overlap / smaller radius, where it may pass the limit: the ratio's division is
  // taken only for overlaps beyond a hair less than the limit (the same diagnosis, bit for bit).
  double worst = 0.0;
  const double near_limit = options_.max_overlap_fraction * (1.0 - 1e-9);
  const bool renew = start_near();  // new near lists this step, made by the threads below
  const bool renew_pairs = renew && near_pairs_on_;

  // 1. Particle pairs: each pair once, its force and torques added to its particles' sums at
  //    once, in pair order (PairLoop::sum_f). Where there are near lists, only their pairs:
  //    no other pair can touch (start_near(); BENCHMARKS.md, "The near list"). One thread takes
  //    its list as it is. Two and more
  //    take the runs of chunks of thread_pair_chunk_; each adds only to its own run's particles
  //    (ThreadPairs): first the pairs from earlier runs into its run, then its own, and a
  //    particle's pairs into later runs are added last, from their stored shares, in the
  //    per-particle loop -- the additions and the order of one thread, so the same bits
  //    (BENCHMARKS.md, "Each thread its own particles' sums").
  //    A bed of one kind of sphere (uniform_) takes its radius and PairEffective once: the same
  //    bits as per pair, four divisions and the partners' radius, mass and inertia fewer.
  //    The touching pairs are taken two or four at a time where the law allows (pair_loop.hpp).
  PairLoop loop{p_.x.data(),        p_.v.data(),          p_.w.data(),          pairs_.data(),
                p_.radius.data(),   p_.mass.data(),       p_.inertia.data(),
                p_.material.data(), pair_history_.data(),
                pair_force_.data(), pair_torque_i_.data(), pair_fn_.data(),
                pair_ft2_.data(),   pair_params_.data(),
                nmat_,              uniform_.material,    uniform_.radius,
                uniform_.eff,       wc,                   dt,
                near_limit};
  const int width = pair_width_;
  // The region's team: more than one thread only where these hold (its `if`, the ICV).
  const bool many = nchunk >= PARALLEL_MIN_CHUNKS && omp_get_max_threads() > 1;
  if (many && pair_force_.size() != pairs_.size()) {  // more threads since the rebuild
    pair_force_.assign(pairs_.size(), {});
    pair_torque_i_.assign(pairs_.size(), {});
    loop.force = pair_force_.data();
    loop.torque_i = pair_torque_i_.data();
  }
  if (many && thread_pairs_.size() < static_cast<std::size_t>(omp_get_max_threads()))
    thread_pairs_.resize(static_cast<std::size_t>(omp_get_max_threads()));
  loop.sum_f = p_.f.data();
  loop.sum_t = p_.t.data();
  auto pair_loop = [&]<bool Uniform, Put P, Walk L>(const PairRef* refs, int count,
                                                     double& worst_here, NearOut* near) {
    if constexpr (lanes::has_lanes<Law>) {
      if (width == 8)
        return pair_range_avx512<Law, Uniform, P, L>(law, loop, refs, count, worst_here, near);
      if (width == 4)
        return pair_range_avx2<Law, Uniform, P, L>(law, loop, refs, count, worst_here, near);
      if (width == 2)
        return pair_range<2, Law, Uniform, P, L>(law, loop, refs, count, worst_here, near);
    }
    pair_range<1, Law, Uniform, P, L>(law, loop, refs, count, worst_here, near);
  };
  auto take = [&]<Put P, Walk L>(const PairRef* refs, std::size_t count, double& worst_here,
                                 NearOut* out) {
    const int c = static_cast<int>(count);
    if (uniform_.on) pair_loop.template operator()<true, P, L>(refs, c, worst_here, out);
    else pair_loop.template operator()<false, P, L>(refs, c, worst_here, out);
  };
  // The pairs of a list: its near list (`near`), or with `renew` all of `all`, making its near
  // list, or all of `all` where there are no near lists or its own is not of this near_gen_.
  auto pairs_of = [&]<Put P>(const std::vector<PairRef>& all, std::vector<PairRef>& near,
                             std::uint64_t& near_gen, double& worst_here) {
    if (renew_pairs) {
      near.resize(all.size());
      NearOut out{near.data(), 0, near_skin_};
      take.template operator()<P, Walk::renew>(all.data(), all.size(), worst_here, &out);
      near.resize(static_cast<std::size_t>(out.count));
      near_gen = near_gen_;
    } else {
      const std::vector<PairRef>& list = near_pairs_on_ && near_gen == near_gen_ ? near : all;
      take.template operator()<P, Walk::list>(list.data(), list.size(), worst_here, nullptr);
    }
  };

  // 2. Per chunk of particles: on more than one thread add each particle's stored shares of
  //    its pairs into later runs (the last of its pairs in pair order), and find its wall and
  //    mesh contacts (matched to their history); then the law of the
  //    chunk's wall contacts, four at a time where the law has a lane form (wall_loop.hpp); then
  //    each particle's wall forces summed in order and (when stepping) its second half kick.
  //    Wall loads are summed per fixed chunk of particles, then over chunks in order, so the
  //    sums do not depend on the thread count or on which thread took which chunk.
  //    Both loops run in one parallel region, a barrier between them (one fork and join fewer
  //    per step: BENCHMARKS.md, "The pair loop in lanes").
  const std::size_t nw = walls_.size();
  chunk_loads_.assign(static_cast<std::size_t>(nchunk) * nw, {});
  auto wall_law = [&](const WallItem* items, int count, WallResult* out) {
    if constexpr (lanes::has_lanes<Law>) {
      if (width >= 4) return wall_range_avx2<Law>(law, loop, items, count, out);
      if (width == 2) return wall_range<2, Law>(law, loop, items, count, out);
    }
    wall_range<1, Law>(law, loop, items, count, out);
  };
  const bool reaction = options_.rolling_reaction_on_walls;
  const double h = 0.5 * dt;
  const bool one_kind = uniform_.on;
  const double h_m = one_kind ? h / uniform_.mass : 0.0;
  const double h_i = one_kind ? h / uniform_.inertia : 0.0;
  const Vec3 weight = gravity_ * uniform_.mass;
  long bad = -1;
  // With the second half kick, the next step's first half kick and drift too (into ahead_,
  // which step() swaps in): the same operations on the same values as integrate_first_half().
  if (kick) {
    ahead_.x.resize(n);
    ahead_.v.resize(n);
    ahead_.w.resize(n);
  }
  Vec3* __restrict ahead_x = ahead_.x.data();
  Vec3* __restrict ahead_v = ahead_.v.data();
  Vec3* __restrict ahead_w = ahead_.w.data();
  double max_d2 = 0.0;  // the next step's largest displacement since the last rebuild
  double max_near_d2 = 0.0;  // and since the near list
  const Vec3* __restrict x_near = near_on_ ? x_at_near_.data() : nullptr;
  const std::uint8_t* __restrict wall_call = near_on_ ? wall_now_.data() : wall_any_.data();
#pragma omp parallel reduction(max : worst, bad, max_d2, max_near_d2) \
    if (nchunk >= PARALLEL_MIN_CHUNKS)
  {
    const bool alone = omp_get_num_threads() == 1;
    const auto [p0, p1] = my_chunks(thread_pair_chunk_, nchunk);
    const std::size_t first = std::min(n, std::size_t(p0) * FORCE_CHUNK);
    const std::size_t last = std::min(n, std::size_t(p1) * FORCE_CHUNK);
    for (std::size_t i = first; i < last; ++i) {  // the sums start from the weight
      p_.f[i] = one_kind ? weight : gravity_ * p_.mass[i];
      p_.t[i] = {};
    }
    if (renew) near_particles(first, last);
    if (alone && renew_pairs) {  // the pair list itself, making its near list
      near_pairs_.resize(pairs_.size());
      NearOut out{near_pairs_.data(), 0, near_skin_};
      take.template operator()<Put::in_place, Walk::pairs_renew>(nullptr, pairs_.size(), worst,
                                                                 &out);
      near_pairs_.resize(static_cast<std::size_t>(out.count));
      near_pairs_gen_ = near_gen_;
    } else if (alone && near_pairs_on_ && near_pairs_gen_ == near_gen_) {
      take.template operator()<Put::in_place, Walk::list>(near_pairs_.data(), near_pairs_.size(),
                                                          worst, nullptr);
    } else if (alone) {  // no near list, or not of these pairs: the pair list itself
      take.template operator()<Put::in_place, Walk::pairs>(nullptr, pairs_.size(), worst,
                                                           nullptr);
    } else {
      ThreadPairs& tp = thread_pairs_[static_cast<std::size_t>(omp_get_thread_num())];
      if (tp.pairs_gen != pairs_gen_ || tp.first != first || tp.last != last)
        list_thread_pairs(tp, first, last);
      pairs_of.template operator()<Put::j_in_place>(tp.cross_in_all, tp.cross_in,
                                                    tp.cross_in_gen, worst);
      pairs_of.template operator()<Put::in_place>(tp.own_all, tp.own, tp.own_gen, worst);
    }
    // Every pair is added or its share stored before any particle's sum is completed.
#pragma omp barrier
    thread_local std::vector<WallItem> items;  // the chunk's wall contacts, by particle
    thread_local std::vector<WallResult> results;
    for (auto [ch, c1] = my_chunks(thread_chunk_, nchunk); ch < c1; ++ch) {
      WallLoad* loads = nw ? &chunk_loads_[static_cast<std::size_t>(ch) * nw] : nullptr;
      const std::size_t begin = std::size_t(ch) * FORCE_CHUNK;
      const std::size_t end = std::min(n, std::size_t(ch + 1) * FORCE_CHUNK);
      items.clear();
      for (std::size_t i = begin; i < end; ++i) {
        if (!alone && own_end_[i] < pair_begin_[i + 1]) {  // its pairs into later runs, last
          Vec3 f = p_.f[i], t = p_.t[i];
          for (int k = own_end_[i]; k < pair_begin_[i + 1]; ++k) {
            f += pair_force_[k];
            t += pair_torque_i_[k];
          }
          p_.f[i] = f;
          p_.t[i] = t;
        }
        // Most particles of a bed are near no wall and hold no wall contact: no call for them.
        if (nw && (wall_call[i] || wall_slot_count_[i] > 0))
          find_wall_contacts(static_cast<int>(i), items, near_limit, worst);
      }
      const int nitems = static_cast<int>(items.size());
      results.resize(items.size());
      if (nitems) wall_law(items.data(), nitems, results.data());
      int k = 0;
      for (std::size_t i = begin; i < end; ++i) {
        if (k < nitems && items[k].i == static_cast<int>(i)) {
          // The contacts in the order found (slot s is the particle's s-th contact).
          Vec3 f = p_.f[i], t = p_.t[i];
          WallSlot* slot = slots_of(i);
          for (; k < nitems && items[k].i == static_cast<int>(i); ++k, ++slot) {
            const WallResult& o = results[k];
            f += o.force;
            t += o.particle_torque;
            slot->f_normal = o.f_normal;
            slot->f_tangential = std::sqrt(o.f_tangential2);
            WallLoad& load = loads[items[k].wall];
            load.force -= o.force;
            load.torque += cross(items[k].point - walls_[items[k].wall].origin, -o.force);
            if (reaction) load.torque -= o.torque;
          }
          p_.f[i] = f;
          p_.t[i] = t;
        }
        if (!kick) continue;
        const double h_mi = one_kind ? h_m : h / p_.mass[i];
        const double h_ii = one_kind ? h_i : h / p_.inertia[i];
        const Vec3 v = p_.v[i] + p_.f[i] * h_mi;
        const Vec3 w = p_.w[i] + p_.t[i] * h_ii;
        const Vec3 x = p_.x[i];
        p_.v[i] = v;
        p_.w[i] = w;
        // One test of the sum: a NaN or an infinity in any component makes it non-finite (a
        // finite state overflows it only beyond ~1e307 m or m/s).
        const Vec3 sum = x + v + w;
        if (!std::isfinite(sum.x + sum.y + sum.z))
          bad = std::max(bad, static_cast<long>(n - i));  // max picks the lowest index
        // The next step's first half kick and drift.
        const Vec3 v_next = v + p_.f[i] * h_mi;
        const Vec3 x_next = x + v_next * dt;
        ahead_v[i] = v_next;
        ahead_w[i] = w + p_.t[i] * h_ii;
        ahead_x[i] = x_next;
        max_d2 = std::max(max_d2, norm2(x_next - x_at_build_[i]));
        if (x_near) max_near_d2 = std::max(max_near_d2, norm2(x_next - x_near[i]));
      }
    }
  }
  for (std::size_t w = 0; w < nw; ++w) {
    WallLoad sum;
    for (int ch = 0; ch < nchunk; ++ch) {
      sum.force += chunk_loads_[static_cast<std::size_t>(ch) * nw + w].force;
      sum.torque += chunk_loads_[static_cast<std::size_t>(ch) * nw + w].torque;
    }
    wall_loads_[w] = sum;
  }
  if (worst > options_.max_overlap_fraction) diagnose_overlap(worst);
  if (bad >= 0) diagnose_particle(static_cast<int>(n - bad), "has a non-finite state (NaN)");
  if (kick) {
    ahead_.on = true;
    ahead_.dt = dt;
    ahead_.max_disp2 = max_d2;
    ahead_.max_near_disp2 = max_near_d2;
  }
}

void Simulation::list_thread_pairs(ThreadPairs& tp, std::size_t first, std::size_t last) {
  tp.cross_in_all.clear();
  tp.own_all.clear();
  for (std::size_t p = first; p < last; ++p) {
    // Its pairs as j from earlier runs: the first of its pairs as j (jref_ is in pair order).
    for (int r = jref_begin_[p]; r < jref_begin_[p + 1]; ++r) {
      const int k = jref_[r];
      if (static_cast<std::size_t>(pairs_[k].i) >= first) break;
      tp.cross_in_all.push_back({pairs_[k].i, static_cast<int>(p), k});
    }
    int end = pair_begin_[p + 1];
    while (end > pair_begin_[p] && static_cast<std::size_t>(pairs_[end - 1].j) >= last) --end;
    own_end_[p] = end;
    for (int k = pair_begin_[p]; k < end; ++k)
      tp.own_all.push_back({static_cast<int>(p), pairs_[k].j, k});
  }
  tp.pairs_gen = pairs_gen_;
  tp.first = first;
  tp.last = last;
  tp.cross_in_gen = tp.own_gen = ~std::uint64_t{0};  // no near lists of these lists yet
}

void Simulation::find_wall_contacts(int i, std::vector<WallItem>& items, double near_limit,
                                    double& worst) {
  // Called only for a particle that may touch a wall or holds a wall contact (wall_now_).
  const std::uint32_t near = near_on_ ? wall_near_now_[i] : wall_near_[i];
  const std::size_t nw = walls_.size();
  // Per-thread scratch, reused: fixed arrays of MAX_WALL_CONTACTS here were zeroed on every
  // call (1.5 kB; BENCHMARKS.md, "Levers").
  struct Found {
    int wall;
    Vec3 point_body, point, normal;
    double overlap;
  };
  thread_local std::vector<Found> found;
  thread_local std::vector<MeshContact> mesh_hits;
  found.clear();
  const Vec3 x = p_.x[i];
  const double r = p_.radius[i];
  auto push = [&](int w, const Vec3& pb, const Vec3& pw, const Vec3& nw, double ov) {
    if (found.size() == MAX_WALL_CONTACTS)
      diagnose_particle(i, "touches more than " + std::to_string(MAX_WALL_CONTACTS) +
                               " wall patches at once");
    found.push_back({w, pb, pw, nw, ov});
  };
  for (std::size_t k = 0; k < nw; ++k) {
    const Wall& w = walls_[k];
    int mesh_count = 0;
    if (w.type == WallType::mesh) {
      mesh_count = mesh_candidates_now(k, static_cast<std::size_t>(i));
      if (mesh_count == 0) continue;  // before its frame
    } else if (k < 32 && !(near >> k & 1u)) {
      continue;
    }
    const Vec3 xb = w.to_body(x);
    std::optional<WallContact> c;
    switch (w.type) {
      case WallType::plane: c = plane_contact(w.point, w.normal, xb, r); break;
      case WallType::disc: c = disc_contact(w.point, w.normal, w.radius, xb, r); break;
      case WallType::cylinder:
        c = cylinder_inner_contact(w.point, w.normal, w.radius, w.z_lo, w.z_hi, xb, r);
        break;
      case WallType::mesh: {
        const auto& begin = mesh_cand_begin_[k];
        mesh_hits.clear();
        mesh_contacts(w.mesh, mesh_cand_[k].data() + begin[i],
                      static_cast<std::size_t>(mesh_count), xb, r, mesh_hits, &w.grid);
        for (const MeshContact& m : mesh_hits)
          push(static_cast<int>(k), m.point, w.to_world(m.point), w.dir_to_world(m.normal),
               m.overlap);
        break;
      }
    }
    if (c) push(static_cast<int>(k), c->point, w.to_world(c->point), w.dir_to_world(c->normal),
                c->overlap);
  }
  WallSlot* slots = slots_of(static_cast<std::size_t>(i));
  const int nold = wall_slot_count_[i];
  const int nfound = static_cast<int>(found.size());
  wall_slot_count_[i] = nfound;
  if (nfound == 0) return;
  // Match each contact to the nearest old contact with the same wall (history follows a
  // contact from triangle to triangle of a mesh). Every match is found first, from the old
  // slots in place; then the new slots are written over them: a contact that keeps its slot's
  // place (the usual case) copies nothing; where a history moves, the histories are copied
  // before any is written (a copy of all the old slots, a memmove call per particle, cost
  // ~1% of BM_Ft4's time: BENCHMARKS.md, "The next step's half kick ahead").
  int best_of[MAX_WALL_CONTACTS];
  bool taken[MAX_WALL_CONTACTS] = {};
  const double match2 = 0.25 * r * r;
  for (int a = 0; a < nfound; ++a) {
    const Found& fc = found[a];
    int best = -1;
    double best_d2 = match2;
    for (int s = 0; s < nold; ++s) {
      if (taken[s] || slots[s].wall != fc.wall) continue;
      const double d2 = norm2(slots[s].point - fc.point_body);
      if (d2 < best_d2) {
        best_d2 = d2;
        best = s;
      }
    }
    if (best >= 0) taken[best] = true;
    best_of[a] = best;
  }
  bool moves = false;
  for (int a = 0; a < nfound; ++a) moves |= best_of[a] >= 0 && best_of[a] != a;
  if (moves) {
    ContactHistory moved[MAX_WALL_CONTACTS];
    for (int a = 0; a < nfound; ++a)
      if (best_of[a] >= 0) moved[a] = slots[best_of[a]].history;
    for (int a = 0; a < nfound; ++a) slots[a].history = moved[a];
  } else {
    for (int a = 0; a < nfound; ++a)
      if (best_of[a] < 0) slots[a].history = {};
  }
  const int material = p_.material[i];
  for (int a = 0; a < nfound; ++a) {
    const Found& fc = found[a];
    WallSlot& ns = slots[a];
    ns.wall = fc.wall;
    ns.point = fc.point_body;
    ns.overlap = fc.overlap;
    if (fc.overlap > near_limit * r) worst = std::max(worst, fc.overlap / r);
    const Wall& w = walls_[fc.wall];
    items.push_back({i, fc.wall, &ns.history, &pair_params(material, w.material), fc.normal,
                     fc.point, w.velocity_at(fc.point), w.motion.axis * w.angular_velocity,
                     fc.overlap});
  }
}

// ---------------------------------------------------------------------------------------------
// Diagnosis

void Simulation::diagnose_particle(int i, const std::string& what) {
  std::ostringstream msg;
  msg << "particle " << p_.id[i] << " " << what << " at t = " << fmt(time_) << " s (step "
      << steps_ << "), position " << fmt(p_.x[i]) << ", velocity " << fmt(norm(p_.v[i]))
      << " m/s. Domain " << fmt(options_.domain_lo) << " to " << fmt(options_.domain_hi)
      << ". Time step " << fmt(dt_) << " s = " << fmt(dt_ / rayleigh_time_step(1.0))
      << " of the Rayleigh time. Likely cause: the time step is too large for the stiffness "
         "(reduce time_step or time_step_fraction, or Young's modulus), or the domain is too "
         "small for where the particles go.";
  throw SimulationError(msg.str());
}

void Simulation::diagnose_overlap(double worst) {
  // Find the contact with the worst overlap (serially; this is the failure path).
  std::ostringstream where;
  double best = 0.0;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const int i = pairs_[k].i, j = pairs_[k].j;
    const double ov = p_.radius[i] + p_.radius[j] - norm(p_.x[i] - p_.x[j]);
    const double fr = ov / std::min(p_.radius[i], p_.radius[j]);
    if (fr > best) {
      best = fr;
      where.str("");
      where << "particles " << p_.id[i] << " and " << p_.id[j] << " at " << fmt(p_.x[i]);
    }
  }
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (int s = 0; s < wall_slot_count_[i]; ++s) {
      const WallSlot& sl = slots_of(i)[s];
      if (sl.overlap / p_.radius[i] > best) {
        best = sl.overlap / p_.radius[i];
        where.str("");
        where << "particle " << p_.id[i] << " and wall \"" << walls_[sl.wall].name << "\" at "
              << fmt(p_.x[i]);
      }
    }
  std::ostringstream msg;
  msg << "overlap of " << fmt(worst) << " of the radius (limit " << options_.max_overlap_fraction
      << ") between " << where.str() << " at t = " << fmt(time_) << " s (step " << steps_
      << "). Time step " << fmt(dt_) << " s = " << fmt(dt_ / rayleigh_time_step(1.0))
      << " of the Rayleigh time. Likely cause: the time step is too large for the stiffness, "
         "or particles were inserted overlapping or too fast.";
  throw SimulationError(msg.str());
}

// ---------------------------------------------------------------------------------------------
// Output and state

std::size_t Simulation::memory_bytes() const {
  auto b = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
  std::size_t s = b(p_.id) + b(p_.material) + b(p_.radius) + b(p_.mass) + b(p_.inertia) +
                  b(p_.x) + b(p_.v) + b(p_.w) + b(p_.f) + b(p_.t);
  s += b(pairs_) + b(pair_history_) + b(pair_force_) + b(pair_torque_i_) + b(own_end_) +
       b(pair_fn_) + b(pair_ft2_) + b(pair_begin_) + b(jref_begin_) + b(jref_) + b(x_at_build_) +
       b(near_pairs_) + b(x_at_near_);
  s += b(ahead_.x) + b(ahead_.v) + b(ahead_.w);
  for (const ThreadPairs& tp : thread_pairs_)
    s += b(tp.cross_in_all) + b(tp.own_all) + b(tp.cross_in) + b(tp.own);
  for (const auto& v : mesh_cand_begin_) s += b(v);
  for (const auto& v : mesh_cand_) s += b(v);
  for (const auto& v : mesh_near_count_) s += b(v);
  s += b(mesh_dense_) + b(mesh_thin_);
  s += b(wall_slots_) + b(wall_slots_next_) + b(wall_slot_begin_) + b(wall_slot_count_) +
       b(chunk_loads_) + b(wall_near_) + b(wall_any_) + b(wall_near_now_) + b(wall_now_);
  s += grid_.memory_bytes();
  return s;
}

double Simulation::kinetic_energy() const {
  double e = 0.0;
  for (std::size_t i = 0; i < p_.size(); ++i)
    e += 0.5 * p_.mass[i] * norm2(p_.v[i]) + 0.5 * p_.inertia[i] * norm2(p_.w[i]);
  return e;
}

std::vector<ContactRecord> Simulation::contacts() const {
  std::vector<ContactRecord> out;
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const int i = pairs_[k].i, j = pairs_[k].j;
    const double ov = p_.radius[i] + p_.radius[j] - norm(p_.x[i] - p_.x[j]);
    if (ov <= 0.0) continue;
    out.push_back({i, j, -1, ov, pair_fn_[k], std::sqrt(pair_ft2_[k])});
  }
  for (std::size_t i = 0; i < wall_slot_count_.size(); ++i)
    for (int s = 0; s < wall_slot_count_[i]; ++s) {
      const WallSlot& sl = slots_of(i)[s];
      out.push_back({static_cast<int>(i), -1, sl.wall, sl.overlap, sl.f_normal, sl.f_tangential});
    }
  return out;
}

namespace {
template <class T>
void put(std::ostream& os, const T& v) {
  os.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <class T>
void put_vec(std::ostream& os, const std::vector<T>& v) {
  put(os, static_cast<std::uint64_t>(v.size()));
  os.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(v.size() * sizeof(T)));
}
template <class T>
void get(std::istream& is, T& v) {
  is.read(reinterpret_cast<char*>(&v), sizeof(T));
  if (!is) throw InputError("truncated in the simulation state");
}
/// A vector whose length is bounded by the bytes left in `is` before anything is allocated
/// (state_file.hpp: read_count).
template <class T>
void get_vec(std::istream& is, std::vector<T>& v, const char* what) {
  const std::uint64_t n = read_count(is, sizeof(T), what);
  v.resize(n);
  is.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(T)));
  if (!is) throw InputError(std::string("truncated in ") + what);
}
void check_size(std::size_t have, std::size_t want, const char* what) {
  if (have != want)
    throw InputError(std::string(what) + " has " + std::to_string(have) + " entries, not " +
                     std::to_string(want));
}
}  // namespace

void Simulation::save_state(std::ostream& os) const {
  put(os, time_);
  put(os, steps_);
  put(os, next_id_);
  put(os, dt_);
  put_vec(os, p_.id); put_vec(os, p_.material); put_vec(os, p_.radius); put_vec(os, p_.mass);
  put_vec(os, p_.inertia); put_vec(os, p_.x); put_vec(os, p_.v); put_vec(os, p_.w);
  put_vec(os, p_.f); put_vec(os, p_.t);
  put_vec(os, pairs_); put_vec(os, pair_history_);
  // The wall contacts in use, particle by particle, then their counts (not the blocks).
  put_vec(os, wall_slots_in_use()); put_vec(os, wall_slot_count_);
  put_vec(os, x_at_build_);
  put_vec(os, wall_origin_at_build_);
  put_vec(os, wall_angle_at_build_);
  std::vector<Vec3> offsets;
  std::vector<double> speeds, integrals, spins, turned;
  for (const Wall& w : walls_) {
    offsets.push_back(w.control.offset);
    speeds.push_back(w.control.speed);
    integrals.push_back(w.control.integral);
    spins.push_back(w.control.spin);
    turned.push_back(w.control.turned);
  }
  put_vec(os, offsets);
  put_vec(os, speeds);
  put_vec(os, integrals);
  put_vec(os, spins);
  put_vec(os, turned);
  put(os, skin_);
  put(os, steps_at_build_);
}

void Simulation::load_state(std::istream& is) {
  ahead_.on = false;
  get(is, time_);
  get(is, steps_);
  get(is, next_id_);
  get(is, dt_);
  get_vec(is, p_.id, "the particle ids"); get_vec(is, p_.material, "the particle materials");
  get_vec(is, p_.radius, "the radii"); get_vec(is, p_.mass, "the masses");
  get_vec(is, p_.inertia, "the moments of inertia"); get_vec(is, p_.x, "the positions");
  get_vec(is, p_.v, "the velocities"); get_vec(is, p_.w, "the angular velocities");
  get_vec(is, p_.f, "the forces"); get_vec(is, p_.t, "the torques");
  get_vec(is, pairs_, "the pair list"); get_vec(is, pair_history_, "the pair history");
  std::vector<WallSlot> in_use;
  get_vec(is, in_use, "the wall contacts");
  get_vec(is, wall_slot_count_, "the wall contact counts");
  std::vector<Vec3> x_build;
  std::vector<Vec3> wo;
  std::vector<double> wa;
  get_vec(is, x_build, "the positions at the last neighbour build");
  get_vec(is, wo, "the wall origins at the last neighbour build");
  get_vec(is, wa, "the wall angles at the last neighbour build");
  std::vector<Vec3> offsets;
  std::vector<double> speeds, integrals, spins, turned;
  get_vec(is, offsets, "the load-controlled walls' offsets");
  get_vec(is, speeds, "the load-controlled walls' speeds");
  get_vec(is, integrals, "the load-controlled walls' integral terms");
  get_vec(is, spins, "the load-controlled walls' spins");
  get_vec(is, turned, "the load-controlled walls' rotations");
  double saved_skin = 0.0;
  long saved_steps_at_build = 0;
  get(is, saved_skin);
  get(is, saved_steps_at_build);
  if (saved_steps_at_build < 0 || saved_steps_at_build > steps_)
    throw InputError("the step of the last neighbour build (" +
                     std::to_string(saved_steps_at_build) + ") is not between 0 and the step " +
                     std::to_string(steps_));
  // Every array must agree with the particle count and every index point into its table, so
  // that a file that passed its checksum but not ours (a fuzzer's) cannot index out of range.
  const std::size_t n = p_.x.size();
  check_size(p_.id.size(), n, "the particle ids");
  check_size(p_.material.size(), n, "the particle materials");
  check_size(p_.radius.size(), n, "the radii");
  check_size(p_.mass.size(), n, "the masses");
  check_size(p_.inertia.size(), n, "the moments of inertia");
  check_size(p_.v.size(), n, "the velocities");
  check_size(p_.w.size(), n, "the angular velocities");
  check_size(p_.f.size(), n, "the forces");
  check_size(p_.t.size(), n, "the torques");
  check_size(pair_history_.size(), pairs_.size(), "the pair history");
  check_size(wall_slot_count_.size(), n, "the wall contact counts");
  std::size_t contacts_in_use = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int c = wall_slot_count_[i];
    if (c < 0 || c > MAX_WALL_CONTACTS)
      throw InputError("particle " + std::to_string(i) + " has " + std::to_string(c) +
                       " wall contacts (at most " + std::to_string(MAX_WALL_CONTACTS) + ")");
    contacts_in_use += static_cast<std::size_t>(c);
  }
  check_size(in_use.size(), contacts_in_use, "the wall contacts");
  take_wall_slots(std::move(in_use));  // rebuild() below gives the blocks
  check_size(x_build.size(), n, "the positions at the last neighbour build");
  check_size(wa.size(), wo.size(), "the wall angles at the last neighbour build");
  check_size(offsets.size(), walls_.size(), "the load-controlled walls' offsets");
  check_size(speeds.size(), walls_.size(), "the load-controlled walls' speeds");
  check_size(integrals.size(), walls_.size(), "the load-controlled walls' integral terms");
  check_size(spins.size(), walls_.size(), "the load-controlled walls' spins");
  check_size(turned.size(), walls_.size(), "the load-controlled walls' rotations");
  for (std::size_t k = 0; k < walls_.size(); ++k) {
    if (!std::isfinite(offsets[k].x + offsets[k].y + offsets[k].z) || !std::isfinite(speeds[k]) ||
        !std::isfinite(integrals[k]) || !std::isfinite(spins[k]) || !std::isfinite(turned[k]))
      throw InputError("wall " + std::to_string(k) + " has a load-control state that is not finite");
    walls_[k].control.offset = offsets[k];
    walls_[k].control.speed = speeds[k];
    walls_[k].control.integral = integrals[k];
    walls_[k].control.spin = spins[k];
    walls_[k].control.turned = turned[k];
  }
  if (wo.size() > walls_.size())
    throw InputError("the state holds " + std::to_string(wo.size()) +
                     " walls; this configuration has " + std::to_string(walls_.size()));
  for (std::size_t i = 0; i < n; ++i) {
    if (p_.material[i] < 0 || p_.material[i] >= static_cast<int>(materials_.size()))
      throw InputError("particle " + std::to_string(i) + " has material index " +
                       std::to_string(p_.material[i]) + "; the configuration has " +
                       std::to_string(materials_.size()) + " materials");
    if (!(p_.radius[i] > 0.0) || !(p_.mass[i] > 0.0) || !(p_.inertia[i] > 0.0) ||
        !std::isfinite(p_.radius[i] + p_.mass[i] + p_.inertia[i]))
      throw InputError("particle " + std::to_string(i) + " has a radius, mass or inertia that "
                       "is not positive and finite");
    if (!std::isfinite(p_.x[i].x + p_.x[i].y + p_.x[i].z) ||
        !std::isfinite(x_build[i].x + x_build[i].y + x_build[i].z))
      throw InputError("particle " + std::to_string(i) + " has a position that is not finite");
    // Outside the domain it would stop the run as a failed simulation at its first neighbour
    // build: it is a bad file (found by fuzz_state_file).
    // So is its position at the last neighbour build, from which the list is rebuilt below.
    const Vec3 &lo = options_.domain_lo, &hi = options_.domain_hi;
    for (const Vec3* x : {&p_.x[i], &x_build[i]})
      if (!(x->x >= lo.x && x->y >= lo.y && x->z >= lo.z && x->x <= hi.x && x->y <= hi.y &&
            x->z <= hi.z))
        throw InputError("particle " + std::to_string(i) + (x == &p_.x[i] ? " is" : " was") +
                         " outside the simulation domain" +
                         (x == &p_.x[i] ? "" : " at the last neighbour build"));
    for (int s = 0; s < wall_slot_count_[i]; ++s) {
      const int w = slots_of(i)[s].wall;
      if (w < 0 || w >= static_cast<int>(walls_.size()))
        throw InputError("particle " + std::to_string(i) + " touches wall " +
                         std::to_string(w) + "; the configuration has " +
                         std::to_string(walls_.size()) + " walls");
    }
  }
  for (const Pair& q : pairs_)
    if (q.i < 0 || q.j <= q.i || q.j >= static_cast<int>(n))
      throw InputError("the pair list holds the pair (" + std::to_string(q.i) + ", " +
                       std::to_string(q.j) + ") of " + std::to_string(n) + " particles");
  // Rebuild the neighbour lists exactly as the saved run had them: the list is rebuilt from the
  // positions at the last build (the pair set depends only on those), history carried over.
  initialized_ = false;
  const std::vector<Vec3> x_now = p_.x;
  const double t_now = time_;
  if (!(dt_ > 0.0)) throw InputError("checkpoint has no time step");
  // The list as it was saved, with the skin it was built with: a positive one, at most two
  // diameters of the largest sphere or the configuration's own (a larger one would put the
  // whole bed in a few cells of the grid).
  double r_max = 0.0;
  for (double r : p_.radius) r_max = std::max(r_max, r);
  const double skin_limit = std::max(options_.skin, 4.0 * r_max);
  if (!(saved_skin > 0.0 && saved_skin <= skin_limit))
    throw InputError("the neighbour skin " + fmt(saved_skin) + " m is not between 0 and " +
                     fmt(skin_limit) + " m (two diameters of the largest sphere, or the "
                     "configuration's skin)");
  skin_ = saved_skin;
  choose_law();
  choose_threads();
  wall_loads_.assign(walls_.size(), {});
  // Poses at the last build, then the list from the positions at the last build.
  p_.x = x_build;
  for (std::size_t k = 0; k < walls_.size() && k < wo.size(); ++k) {
    walls_[k].origin = wo[k];
    walls_[k].angle = wa[k];
    walls_[k].cos_angle = std::cos(wa[k]);
    walls_[k].sin_angle = std::sin(wa[k]);
  }
  const std::vector<Pair> saved_pairs = pairs_;
  const std::vector<ContactHistory> saved_hist = pair_history_;
  rebuild();
  if (!(pairs_ == saved_pairs)) throw InputError("checkpoint does not match this configuration");
  pair_history_ = saved_hist;
  steps_at_build_ = saved_steps_at_build;
  p_.x = x_now;
  time_ = t_now;
  update_walls(time_);
  // A fixed skin of this configuration unlike the saved one: the list again, from the positions
  // now (every touching pair is in it, with its history); no result depends on the skin.
  if (options_.skin > 0.0 && options_.skin != skin_) {
    skin_ = options_.skin;
    rebuild();
  }
  near_valid_ = false;  // the saved history was put back after the rebuild
  initialized_ = true;
  // Forces of the saved state were saved (f, t); pair force buffers are recomputed at the next
  // step from the positions, so nothing else is needed.
}

}  // namespace ft4dem::dem
