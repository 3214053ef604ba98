#pragma once
/// The DEM simulation: particles, walls, contact law and the step loop (velocity Verlet).
/// The step sequence is written once, in Simulation::step(), and in ARCHITECTURE.md.
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "dem/contact/law_registry.hpp"
#include "dem/material.hpp"
#include "dem/neighbor/pair_list.hpp"
#include "dem/particles.hpp"
#include "dem/wall.hpp"

namespace ft4dem::dem {

struct WallItem;  // wall_loop.hpp

struct SimulationOptions {
  Vec3 domain_lo{-1.0, -1.0, -1.0};  ///< m; a particle leaving the box stops the run
  Vec3 domain_hi{1.0, 1.0, 1.0};
  /// Verlet skin, m; 0 = adaptive: half the smallest radius at first, then set at each
  /// rebuild so that the pairs within the skin cost about what the rebuilds do (Simulation::
  /// adapt_skin). Results do not depend on it, bit for bit: only the speed does.
  double skin = 0.0;
  double max_overlap_fraction = 0.2;  ///< of the smaller radius; beyond it the run stops
  LawOptions law;          ///< each contact model's options (law_registry.hpp)
  WallConventions wall;    ///< how wall contacts differ from particle pairs (contact_state.hpp)
  bool rolling_reaction_on_walls = false;  ///< add rolling torques' reaction to wall torque
  /// OpenMP threads; 0 = automatic: one per PARTICLES_PER_THREAD particles, at most the cores
  /// OpenMP offers (BENCHMARKS.md, "Two threads that help": 1.63x on the 1,700-sphere FT4 bed,
  /// 0.96x on a 500-sphere box bed).
  int threads = 0;
  /// How many touching pairs the pair loop, and how many wall contacts the wall law, computes
  /// at once where the law has a lane form (pair_loop.hpp, wall_loop.hpp): 0 = the most this
  /// processor allows (8 with AVX-512, 4 with AVX2, else 2), or 1, 2, 4 or 8 (8 without AVX-512
  /// is 4, 4 without AVX2 is 2; the wall law takes at most 4). The same bits for every choice
  /// (tests/physics/lanes_test.cpp).
  int pair_lanes = 0;
  /// The near lists' skin, a fraction of the skin (Simulation::start_near): the pair loop takes
  /// only the pairs that were within it of touching, until a particle has moved half of it, and
  /// the wall loop only the walls and mesh triangles within it. 1 = every pair of the list. The
  /// same bits for every choice; 0.1 is the fastest of 0.07 to 0.2 on the FT4 beds
  /// (BENCHMARKS.md, "The near list") and as fast as 0.2 for the walls alone (BENCHMARKS.md,
  /// "Near lists of the mesh").
  double near_skin = 0.1;
  /// Near lists: 0 = automatic (of the pairs where a thread takes at least
  /// NEAR_MIN_PAIRS_PER_THREAD pairs; of the walls alone -- analytic walls and mesh candidates
  /// -- where a mesh has MESH_NEAR_MIN_CANDIDATES candidates a particle), 1 = always (pairs and
  /// walls), -1 = never (every pair of the list and every wall candidate each step). The same
  /// bits for every choice.
  int near_list = 0;
};

/// One contact, for output.
struct ContactRecord {
  int i = -1;          ///< particle index
  int j = -1;          ///< particle index, or -1 for a wall
  int wall = -1;       ///< wall index, or -1
  double overlap = 0.0;       ///< m
  double f_normal = 0.0;      ///< N, signed (> 0 repulsive)
  double f_tangential = 0.0;  ///< N
};

/// The thread count `--threads 0` picks: one per Simulation::PARTICLES_PER_THREAD particles, at
/// least one, and no more than the cores free -- `cores` less `load_average` (the 1-minute load
/// average, rounded): a thread that shares its core with another job stalls every barrier of
/// the step (BENCHMARKS.md: a 420-sphere run, 6.3 s on one thread, 45 s on two beside a
/// 2-thread job).
int automatic_threads(std::size_t particles, int cores, double load_average);

class Simulation {
 public:
  explicit Simulation(SimulationOptions options);

  /// `--threads 0`: one thread per this many particles (BENCHMARKS.md, "Two threads that help":
  /// on the 2-core VM, box beds of 500 / 1,000 / 2,000 spheres ran 0.96x / 1.23x / 1.43x as fast
  /// on two threads as on one, the FT4 bed of 1,512 1.63x).
  static constexpr std::size_t PARTICLES_PER_THREAD = 500;
  /// Threads the force loop uses (set when the simulation is initialised).
  int threads() const { return threads_; }
  /// Sets SimulationOptions::threads (0 = automatic) of an existing simulation, e.g. a copy of
  /// a prepared bed; takes effect now if it is initialised, else when it is. Results do not
  /// depend on it.
  void set_threads(int threads);

  int add_material(const Material& m);
  int material_index(const std::string& name) const;  ///< -1 if unknown
  const std::vector<Material>& materials() const { return materials_; }
  void set_interaction(int a, int b, const Interaction& in);
  bool has_interaction(int a, int b) const;

  /// Adds a sphere; returns its id (`id` when >= 0 — e.g. from a bed file — else the next free).
  long add_particle(int material, double radius, const Vec3& x, const Vec3& v = {},
                    const Vec3& w = {}, long id = -1);
  int add_wall(Wall wall);
  /// Keeps particles with keep[index] true; contact history of the kept ones is preserved.
  void remove_particles(const std::vector<bool>& keep);

  /// The gravitational acceleration, m/s^2; a -0.0 component is taken as +0.0 (g + 0.0), so that
  /// every particle's force sum starts from +0.0 where it is zero (PairLoop::sum_f).
  void set_gravity(const Vec3& g) { gravity_ = g + Vec3{}; }
  void set_time_step(double dt) { dt_ = dt; }
  /// fraction * Rayleigh time of the smallest sphere (Eq. 6).
  double rayleigh_time_step(double fraction) const;
  double time_step() const { return dt_; }
  double time() const { return time_; }
  long step_count() const { return steps_; }
  double skin() const { return skin_; }
  const SimulationOptions& options() const { return options_; }
  /// Every particle of one material, radius, mass and inertia (the pair loop's uniform path).
  bool uniform_bed() const { return uniform_.on; }
  long neighbor_builds() const { return builds_; }
  /// The skin an adaptive run starts with, and its bounds, as fractions of the smallest radius.
  static constexpr double SKIN_START = 0.5, SKIN_MIN = 0.02, SKIN_MAX = 1.0;
  /// Near lists are taken (SimulationOptions::near_list = 0) where a thread takes at least this
  /// many pairs: below it, the pairs' arrays are in the core's cache and a pair apart costs less
  /// than the near lists do (BENCHMARKS.md, "The near list").
  static constexpr std::size_t NEAR_MIN_PAIRS_PER_THREAD = 10000;
  /// A mesh's candidates are thinned by near lists (SimulationOptions::near_list = 0) where it
  /// has at least this many per particle that has any: thinned, the reference STL blade's 37
  /// gained 8%, the coarse blade's 8 lost 1.2% (BENCHMARKS.md, "Near lists of the mesh").
  static constexpr std::size_t MESH_NEAR_MIN_CANDIDATES = 16;
  /// Whether the near lists thin a mesh's candidates now (SimulationOptions::near_list).
  bool mesh_near_lists() const {
    bool any = false;
    for (std::uint8_t t : mesh_thin_) any |= t != 0;
    return near_on_ && any;
  }
  /// Pairs in the neighbour list (within cut-off plus skin at the last rebuild).
  std::size_t pair_count() const { return pairs_.size(); }
  /// Bytes held by the engine's per-particle and per-pair arrays (capacities), walls excluded.
  std::size_t memory_bytes() const;

  /// Builds neighbour lists and evaluates forces at the current state (step() does it when
  /// needed); after it, wall loads and contacts describe the current time.
  void prepare() {
    if (!initialized_) initialize();
  }
  /// Advances one time step.
  void step();
  /// Advances n steps.
  void run(long n) {
    for (long k = 0; k < n; ++k) step();
  }

  const Particles& particles() const { return p_; }
  /// Mutable access (e.g. to set velocities); call invalidate() after moving particles.
  Particles& particles_mut() {
    ahead_.on = false;
    return p_;
  }
  void invalidate() { initialized_ = false; }
  const std::vector<Wall>& walls() const { return walls_; }
  /// Mutable access to a wall; call invalidate() after changing its geometry or motion.
  Wall& wall(int k) { return walls_[k]; }
  int wall_index(const std::string& name) const;
  /// Force and torque on wall k from the last force evaluation.
  const WallLoad& wall_load(int k) const { return wall_loads_[k]; }

  double kinetic_energy() const;  ///< translational + rotational, J
  std::vector<ContactRecord> contacts() const;

  /// The contact law the interactions and options choose (one model per slot).
  LawChoice law() const;
  /// Its slot names and history sizes, for file headers and messages.
  LawSpec law_spec() const { return dem::law_spec(law()); }

  /// Binary checkpoint of the dynamic state (particles, contact history, time). Geometry,
  /// materials and motion come from the configuration and must match on load. The file's
  /// header (state_file.hpp), written before, says which law the history belongs to.
  void save_state(std::ostream& os) const;
  void load_state(std::istream& is);

 private:
  struct WallSlot {
    int wall = -1;
    Vec3 point{};  ///< body frame, for matching across triangles
    ContactHistory history;
    double overlap = 0.0, f_normal = 0.0, f_tangential = 0.0;
  };
  static constexpr int MAX_WALL_CONTACTS = 8;
  using ForceFn = void (Simulation::*)(bool kick);
  template <class Law>
  static ForceFn force_fn_for(const Law&) { return &Simulation::compute_forces<Law>; }

  void initialize();
  void choose_law();
  void choose_threads();
  void update_walls(double t);
  /// Load-controlled walls: their speed for the next step from the loads just computed.
  void control_walls();
  bool needs_rebuild() const;
  void rebuild();
  /// A rebuild's new pair list (moved from): histories carried over, per-pair arrays, CSRs.
  void adopt_pairs(std::vector<Pair>& pairs);
  /// Forces at the current state; with `kick`, also the second half kick of the step.
  template <class Law>
  void compute_forces(bool kick);
  /// Particle i's wall and mesh contacts: found, matched to its slots' history (slot s its
  /// s-th contact), appended to `items` for the law (compute_forces).
  void find_wall_contacts(int i, std::vector<WallItem>& items, double near_limit,
                          double& worst_fraction);
  /// Particle i as a contact body.
  ContactBody body(int i) const {
    return {p_.v[i], p_.w[i], p_.radius[i], p_.mass[i], p_.inertia[i], {}};
  }
  void integrate_first_half();
  /// The first half kick and drift the last step computed ahead (ahead_), swapped in.
  void take_ahead();
  void adapt_skin();
  double initial_skin() const;
  [[noreturn]] void diagnose_overlap(double worst);
  [[noreturn]] void diagnose_particle(int i, const std::string& what);
  const PairParams& pair_params(int a, int b) const { return pair_params_[a * nmat_ + b]; }

  SimulationOptions options_;
  std::vector<Material> materials_;
  std::vector<PairParams> pair_params_;
  std::vector<char> pair_defined_;
  int nmat_ = 0;
  std::vector<Interaction> interactions_;

  Particles p_;
  long next_id_ = 0;
  std::vector<Wall> walls_;
  std::vector<WallLoad> wall_loads_;

  Vec3 gravity_{};
  double dt_ = 0.0;
  double time_ = 0.0;
  long steps_ = 0;
  double skin_ = 0.0;
  bool initialized_ = false;
  int threads_ = 1;
  ForceFn force_fn_ = nullptr;
  int pair_width_ = 1;  // pairs (and wall contacts, at most 4) taken at once (choose_law())
  LawChoice law_;  // chosen at initialisation; compute_forces<Law> reads its models from here

  // Neighbour state.
  CellGrid grid_;
  long builds_ = 0;
  long steps_at_build_ = 0;  // steps_ at the last rebuild
  double max_disp2_ = 0.0;  // largest squared displacement since the last rebuild
  std::vector<Pair> pairs_;
  std::vector<ContactHistory> pair_history_;
  std::vector<Vec3> pair_force_, pair_torque_i_;  // i's share of a pair across two threads' runs
  std::vector<double> pair_fn_, pair_ft2_;  // normal force, N; |tangential force|^2, N^2
  std::vector<int> pair_begin_;            // pairs with first index i: [pair_begin_[i], pair_begin_[i+1])
  std::vector<int> jref_begin_, jref_;     // pairs with second index j
  std::uint64_t pairs_gen_ = 0;            // counts the changes of pairs_
  /// Two threads and more (compute_forces): thread t adds to the sums of the particles of its
  /// run of the pair loop's chunks, [first, last), only. It takes first the pairs (i, j) with i
  /// before its run and j in it (`cross_in`, Put::j_in_place: j's share added, i's stored), then
  /// its own, i and j in its run (`own`, Put::in_place); a particle's pairs whose j lies beyond
  /// its thread's run -- own_end_[i] to the end of its pairs, the pairs being sorted by (i, j) --
  /// are taken by j's thread, and their stored shares added last, in the per-particle loop.
  /// Kept while the pairs and the run stay the same.
  struct ThreadPairs {
    std::uint64_t pairs_gen = ~std::uint64_t{0};
    std::size_t first = 0, last = 0;
    std::vector<PairRef> cross_in_all, own_all;  // every pair
    std::vector<PairRef> cross_in, own;          // their near lists, of near_gen_ ...
    std::uint64_t cross_in_gen = ~std::uint64_t{0}, own_gen = ~std::uint64_t{0};  // ... these
  };
  std::vector<ThreadPairs> thread_pairs_;
  std::vector<int> own_end_;
  void list_thread_pairs(ThreadPairs& tp, std::size_t first, std::size_t last);
  std::vector<Vec3> x_at_build_;
  /// The near lists: the pairs of the list that were within near_skin_ of touching when they
  /// were made, the only pairs the pair loop takes until a particle has moved near_skin_ / 2
  /// from x_at_near_ -- until then no other pair can touch. They are made by a step's pair loop
  /// that takes every pair (start_near(); pair_range's Walk::renew and pairs_renew), which
  /// resets every pair apart as it always does: a pair left out has no history, force or share,
  /// as it would if it were taken each step -- the results of the whole list, bit for bit. One
  /// thread's near list: near_pairs_ (of pairs_); each thread's: ThreadPairs. Made anew after
  /// anything that sets the pairs or their history (near_valid_ false).
  /// The same for the walls: of each particle's analytic walls and mesh candidates, those
  /// within near_skin_ when the lists were made (wall_near_now_, mesh_near_count_), the only
  /// ones tested until the particle could have reached another -- a particle has moved
  /// near_skin_ from x_at_near_, or, for a mesh, that displacement and the mesh's own
  /// (wall_origin_at_near_, wall_angle_at_near_) add up to near_skin_. Made by near_particles().
  /// Near lists are kept (near_on_) where the pair loop takes them (near_pairs_on_) or, on their
  /// own, for the walls where a mesh has many candidates (mesh_dense_; near_list = 0).
  std::vector<PairRef> near_pairs_;
  std::uint64_t near_pairs_gen_ = ~std::uint64_t{0};  // near_gen_ of near_pairs_
  std::vector<Vec3> x_at_near_;
  double near_skin_ = 0.0;        // m
  double max_near_disp2_ = 0.0;   // m2, largest squared displacement since the near lists
  bool near_valid_ = false;
  bool near_on_ = false;          // near lists kept: positions tracked, walls' lists made
  bool near_pairs_on_ = false;    // and the pair loop takes near lists of pairs
  std::uint64_t near_gen_ = 0;    // counts the near lists made
  std::vector<Vec3> wall_origin_at_near_;
  std::vector<double> wall_angle_at_near_;
  /// Per mesh wall, per particle: its first mesh_near_count_[k][i] candidates (of its span of
  /// mesh_cand_[k], partitioned in place: a contact's bits do not depend on the candidates'
  /// order, mesh_contacts() sorts what it finds) are those within near_skin_ of it.
  std::vector<std::vector<int>> mesh_near_count_;
  /// Whether this step makes new near lists (they are not valid, or a particle or a mesh may
  /// have come within reach of what they left out): then sets them up; the step's threads make
  /// them (near_particles() for their particles, the pair loop for their pairs).
  bool start_near();
  /// Particles [first, last): their positions, near walls and near mesh candidates.
  void near_particles(std::size_t first, std::size_t last);
  /// Per wall: a mesh with at least MESH_NEAR_MIN_CANDIDATES candidates a particle that has
  /// any, at the last rebuild (its near lists are made where near_list = 0), and a mesh whose
  /// candidates the near lists thin now.
  std::vector<std::uint8_t> mesh_dense_, mesh_thin_;
  /// Particle i's mesh candidates of wall k that the force loop tests (near lists or all).
  int mesh_candidates_now(std::size_t k, std::size_t i) const {
    const int all = mesh_cand_begin_[k][i + 1] - mesh_cand_begin_[k][i];
    return near_on_ && mesh_thin_[k] ? mesh_near_count_[k][i] : all;
  }
  /// The next step's positions and velocities after its first half kick and drift, computed by
  /// a step's last pass over the particles (the same operations as integrate_first_half(), one
  /// pass and one parallel region a step fewer; BENCHMARKS.md, "The next step's half kick
  /// ahead"). step() swaps them in when `on`: nothing changed the particles or the time step
  /// since (initialize(), load_state() and particles_mut() turn it off).
  struct Ahead {
    bool on = false;
    double dt = 0.0;         // s, the time step they were computed with
    double max_disp2 = 0.0;  // m2, max_disp2_ of the next step
    double max_near_disp2 = 0.0;  // m2, max_near_disp2_ of the next step
    std::vector<Vec3> x, v, w;
  } ahead_;
  /// Whether every particle has the same material, radius, mass and inertia, bit for bit (set
  /// at rebuilds: particles change only through initialize(), which rebuilds). The pair loop
  /// then takes their PairEffective, computed once by the same formulas, and reads no radius.
  struct Uniform {
    bool on = false;
    int material = 0;
    double radius = 0.0, mass = 0.0, inertia = 0.0;  // m, kg, kg m2
    PairEffective eff{};
  } uniform_;
  void find_uniform();
  std::vector<Vec3> wall_origin_at_build_;
  std::vector<double> wall_angle_at_build_;
  std::vector<std::vector<int>> mesh_cand_begin_, mesh_cand_;  // per wall: CSR over particles

  // Wall contact state per particle. Only a particle that may touch a wall until the next
  // rebuild (wall_any_) or holds a wall contact has slots: a block of MAX_WALL_CONTACTS of them
  // from wall_slot_begin_[i] (-1: none), given at each rebuild in particle order, the slots in
  // use carried over (BENCHMARKS.md, "Compact wall slots"). A bed's inner particles hold none:
  // 832 bytes a particle fewer, and the blocks in use lie together. Between a load or a removal
  // of particles and the rebuild that follows, the slots are those in use only, packed.
  std::vector<WallSlot> wall_slots_;
  std::vector<WallSlot> wall_slots_next_;  // the blocks of the next rebuild (its buffer, reused)
  std::vector<int> wall_slot_begin_;       // per particle: its first slot, or -1
  std::vector<int> wall_slot_count_;       // per particle: its slots in use
  /// Particle i's slots; only for a particle that has some (wall_slot_begin_[i] >= 0).
  WallSlot* slots_of(std::size_t i) {
    return &wall_slots_[static_cast<std::size_t>(wall_slot_begin_[i])];
  }
  const WallSlot* slots_of(std::size_t i) const {
    return &wall_slots_[static_cast<std::size_t>(wall_slot_begin_[i])];
  }
  /// Gives a block to each particle that may touch a wall or holds a contact, in particle
  /// order, and moves the slots in use into it (rebuild(), after wall_any_).
  void assign_wall_blocks();
  /// The slots in use, particle by particle (of the particles with keep[i] only, when given).
  std::vector<WallSlot> wall_slots_in_use(const std::vector<bool>* keep = nullptr) const;
  /// Takes `in_use` (wall_slots_in_use() of the particles and counts now held) as the slots,
  /// packed, until the next rebuild gives the blocks.
  void take_wall_slots(std::vector<WallSlot> in_use);
  std::vector<std::uint32_t> wall_near_;  // per particle: bit k = analytic wall k may touch
  std::vector<std::uint8_t> wall_any_;    // per particle: may touch any wall (rebuild())
  /// The same until the next near list (near_particles()): analytic walls within the near skin.
  std::vector<std::uint32_t> wall_near_now_;
  std::vector<std::uint8_t> wall_now_;
  /// Bit k: analytic wall k (of those in `of`) within `reach` of particle i, or moving.
  std::uint32_t analytic_walls_within(std::size_t i, double reach, std::uint32_t of) const;
  bool has_mesh_candidates(std::size_t i) const;

  std::vector<WallLoad> chunk_loads_;
  // Chunks of FORCE_CHUNK particles each thread of the step's loops takes: thread t takes
  // [split[t], split[t + 1]), contiguous and of about equal estimated cost, in the half kick and
  // the per-particle loop (thread_chunk_) and in the pair loop (thread_pair_chunk_); set at
  // rebuilds and when the thread count changes; results do not depend on them.
  std::vector<int> thread_chunk_, thread_pair_chunk_;
  void partition_chunks();
  std::pair<double, double> chunk_cost(int ch) const;
  /// Sets the splits from the chunks' costs (chunk ch's at [ch + 1]; made cumulative here).
  void split_by_costs(std::vector<double>& pair_cost, std::vector<double>& particle_cost);
  /// This thread's chunks in a step loop's parallel region (all of them when it runs alone).
  std::pair<int, int> my_chunks(const std::vector<int>& split, int nchunk) const;
};

}  // namespace ft4dem::dem
