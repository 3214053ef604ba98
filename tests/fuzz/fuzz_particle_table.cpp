// Fuzz target: bed files from other codes, a CSV particle table and a LIGGGHTS text dump
// (io/particle_table), each input read as both.
#include <cstdint>

#include "fuzz_common.hpp"
#include "io/particle_table.hpp"

using namespace ft4dem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::only_input_errors("particle table (CSV)", [&] {
    const io::ParticleTable t = io::parse_particle_table(text, "bed.csv", false);
    io::particle_table_csv(t);
  });
  fuzz::only_input_errors("particle table (LIGGGHTS dump)", [&] {
    const io::ParticleTable t = io::parse_particle_table(text, "bed.dump", true);
    io::particle_table_csv(t);
  });
  return 0;
}
