// Fuzz target: ft4dem's binary state files, read as a prepared bed and as a run checkpoint
// (state_file_reads.hpp). Under FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION the CRC is not
// checked, so the fuzzer reaches the parsers behind it. The seeds (corpus/state_file/*_micro.bin)
// are written by fuzz_state_seeds (`make fuzz-seeds`) and must be of the current layout
// (CTest FuzzSeeds.state_file).
#include <cstdint>

#include "fuzz_common.hpp"
#include "state_file_reads.hpp"

using namespace ft4dem;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fuzz::MicroSetup& s = fuzz::micro_setup(fuzz::scratch_dir());
  const std::string path = fuzz::write_input("state.bin", data, size);
  fuzz::only_input_errors("load_bed_state", [&] { fuzz::read_as_bed(s, path); });
  fuzz::only_input_errors("checkpoint", [&] { fuzz::read_as_checkpoint(s, path); });
  return 0;
}
