#pragma once
// The two ways ft4dem reads one of its binary state files, as the state_file fuzz target drives
// them and as the seed writer checks its seeds (write_state_seeds.cpp): as a prepared bed
// (ft4::load_bed_state) and as a run checkpoint (the header, the run state, each step's state,
// then the simulation's state, as run_ft4 reads it on resume), both into the vessel of the
// micro configuration of the FT4 tests (tests/ft4/tiny_config.hpp). Either throws what the
// reader throws. The checkpoint's configuration hash is taken from the file itself, so that
// the reads get past it.
#include <algorithm>
#include <cstdint>
#include <fstream>
#include <string>

#include "dem/state_file.hpp"
#include "ft4/bed.hpp"
#include "ft4/bed_prep.hpp"
#include "ft4/blade_traverse.hpp"
#include "ft4/config.hpp"
#include "ft4/run.hpp"
#include "../ft4/tiny_config.hpp"

namespace ft4dem::fuzz {

struct MicroSetup {
  ft4::Ft4Config config;
  dem::TriangleMesh blade;
  double fill_top = 0.0;
};

/// The micro configuration, read once from `dir`/micro.toml (written there).
inline const MicroSetup& micro_setup(const std::string& dir) {
  static const MicroSetup s = [&] {
    MicroSetup t;
    const std::string path = dir + "/micro.toml";
    ft4test::write_text(path, ft4test::micro_config());
    t.config = ft4::read_ft4_config(path);
    t.blade = ft4::blade_mesh(t.config);
    t.fill_top = ft4::fill_top_for(t.config, ft4::particles_for(t.config));
    return t;
  }();
  return s;
}

/// Reads `path` as a prepared bed.
inline void read_as_bed(const MicroSetup& s, const std::string& path) {
  dem::Simulation sim = ft4::make_vessel_simulation(s.config, s.fill_top, 1);
  double height = 0, mass = 0, top = 0;
  ft4::load_bed_state(path, sim, height, mass, top);
}

/// Reads `path` as a run checkpoint; false when the run state says it is of another law.
inline bool read_as_checkpoint(const MicroSetup& s, const std::string& path) {
  dem::Simulation sim = ft4::make_vessel_simulation(s.config, s.fill_top, 1);
  int first_test = 0;
  auto steps = ft4::make_steps(s.config, s.blade, first_test);
  const dem::StateFile sf = dem::read_state_file(
      path, dem::current_header(dem::StateKind::checkpoint, sim.law_spec()), false);
  bool read = false;
  dem::parse_state_payload(sf, path, [&](std::istream& f) {
    ft4::RunState st;
    if (!ft4::read_checkpoint(f, sf.header, sf.payload.substr(0, 16), sim.law_spec(), st, steps)) {
      f.seekg(0, std::ios::end);
      return;
    }
    std::ofstream trace;
    ft4::RunContext ctx{s.config, sim, st, trace, [] {}};
    steps[std::min<std::size_t>(st.phase, steps.size() - 1)]->restore(ctx);
    sim.load_state(f);
    read = true;
  });
  return read;
}

}  // namespace ft4dem::fuzz
