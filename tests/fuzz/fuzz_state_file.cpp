// Fuzz target: ft4dem's binary state files, read as a prepared bed (ft4::load_bed_state: the
// header, the bed's fields, the simulation's state) and as a run checkpoint (the header, the run
// state and each step's, then the simulation's state, as run_ft4 reads it on resume), both into
// the vessel of the micro configuration of the FT4 tests (tests/ft4/tiny_config.hpp). Under FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION the CRC
// is not checked, so the fuzzer reaches the parsers behind it; the checkpoint's configuration
// hash is taken from the input itself, for the same reason.
#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "dem/state_file.hpp"
#include "ft4/bed.hpp"
#include "ft4/bed_prep.hpp"
#include "ft4/blade_traverse.hpp"
#include "ft4/config.hpp"
#include "ft4/run.hpp"
#include "fuzz_common.hpp"
#include "../ft4/tiny_config.hpp"

using namespace ft4dem;

namespace {

struct Setup {
  ft4::Ft4Config config;
  dem::TriangleMesh blade;
  double fill_top = 0.0;
};

const Setup& setup() {
  static const Setup s = [] {
    Setup t;
    const std::string text = ft4test::micro_config();
    const std::string path = fuzz::write_input(
        "config.toml", reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
    t.config = ft4::read_ft4_config(path);
    t.blade = ft4::blade_mesh(t.config);
    t.fill_top = ft4::fill_top_for(t.config, ft4::particles_for(t.config));
    return t;
  }();
  return s;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Setup& s = setup();
  const std::string path = fuzz::write_input("state.bin", data, size);
  fuzz::only_input_errors("load_bed_state", [&] {
    dem::Simulation sim = ft4::make_vessel_simulation(s.config, s.fill_top, 1);
    double height = 0, mass = 0, top = 0;
    ft4::load_bed_state(path, sim, height, mass, top);
  });
  fuzz::only_input_errors("checkpoint", [&] {
    dem::Simulation sim = ft4::make_vessel_simulation(s.config, s.fill_top, 1);
    int first_test = 0;
    auto steps = ft4::make_steps(s.config, s.blade, first_test);
    const dem::StateFile sf = dem::read_state_file(
        path, dem::current_header(dem::StateKind::checkpoint, sim.law_spec()), false);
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
    });
  });
  return 0;
}
