#pragma once
/// The `scene` command's library side: a general DEM scene described in TOML (materials,
/// interactions, listed or filled spheres, walls and meshes with motion), run with CSV output.
#include <string>

#include "dem/simulation.hpp"
#include "io/config.hpp"

namespace ft4dem::dem {

/// Reads one [materials.NAME] table (the caller passes the name).
Material read_material(io::ConfigTable& table, const std::string& name);
/// Reads the contact parameters of one [[interactions]] entry (not its `materials` key) and
/// checks their ranges; the caller calls finish().
Interaction read_interaction_params(io::ConfigTable& entry);
/// Reads [[interactions]] entries into the simulation (materials must already be added).
void read_interactions(io::ConfigTable& root, Simulation& sim);
/// Reads [materials.NAME] tables.
void read_materials(io::ConfigTable& root, Simulation& sim);
/// Reads one [[walls]] entry (plane, disc, cylinder, mesh) with optional motion.
/// `mesh_cell` (m) sizes a mesh's search grid (about a particle diameter).
Wall read_wall(io::ConfigTable& w, const Simulation& sim, const std::string& base_dir,
               double mesh_cell);
/// Reads contact-law switches from [simulation] into options.
void read_law_options(io::ConfigTable& sim_table, SimulationOptions& options);

struct SceneRun {
  double duration = 0.0;         ///< s
  double output_interval = 0.0;  ///< s
  bool write_contacts = true;
};

/// Builds a Simulation from a scene file; throws InputError naming file, line and key.
Simulation load_scene(const std::string& path, SceneRun& run, int threads);

/// Runs the scene, writing particles.csv, contacts.csv and bodies.csv into out_dir.
void run_scene(Simulation& sim, const SceneRun& run, const std::string& out_dir, bool progress);

}  // namespace ft4dem::dem
