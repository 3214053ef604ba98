// Fuzz target: TOML configuration text through each reader of a configuration file, as the
// commands read them before anything runs: `ft4dem run` (read_ft4_config, then the blade
// mesh and the particle count it derives), `ft4dem study`/`design` (read_study, then the
// base's keys), `ft4dem scene` (load_scene, which builds the scene) and `ft4dem calibrate`
// (read_calibration). The input is written to a file in a scratch folder, where relative paths
// in it resolve.
#include <cstdint>

#include "calibrate/input.hpp"
#include "dem/scene.hpp"
#include "doe/study.hpp"
#include "ft4/bed_prep.hpp"
#include "ft4/blade_traverse.hpp"
#include "ft4/config.hpp"
#include "fuzz_common.hpp"
#include "io/config.hpp"

using namespace ft4dem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = fuzz::write_input("input.toml", data, size);
  fuzz::only_input_errors("read_ft4_config", [&] {
    const ft4::Ft4Config c = ft4::read_ft4_config(path);
    ft4::blade_mesh(c);
    if (!ft4::loads_table(c)) ft4::fill_top_for(c, ft4::particles_for(c));
  });
  fuzz::only_input_errors("read_study", [&] {
    const doe::Study s = doe::read_study(path);
    doe::check_factor_keys(io::parse_toml_file(s.base), s);
  });
  fuzz::only_input_errors("load_scene", [&] {
    dem::SceneRun run;
    dem::load_scene(path, run, 1);
  });
  fuzz::only_input_errors("read_calibration", [&] { calibrate::read_calibration(path); });
  return 0;
}
