// fuzz_state_seeds: writes and checks the seeds of the state_file fuzz target
// (corpus/state_file/bed_micro.bin and checkpoint_micro.bin). A seed must be of the state-file
// layout of this build, or the fuzzer stops at the header and tests nothing behind it; every
// change of the layout (STATE_LAYOUT_VERSION) therefore rewrites them (`make fuzz-seeds`), and
// CTest FuzzSeeds.state_file (--check) fails until it has been done.
//   fuzz_state_seeds --write DIR   a run of the micro configuration (tests/ft4/tiny_config.hpp)
//                                  saves its settled bed and keeps its last checkpoint; both
//                                  are copied into DIR, then checked
//   fuzz_state_seeds --check DIR   reads both as the fuzz target does; exit 1 with what to do
//                                  when either is refused
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>

#include "core/error.hpp"
#include "state_file_reads.hpp"

using namespace ft4dem;
namespace fs = std::filesystem;

namespace {

constexpr int kSeedSpheres = 60;  // of the micro configuration's 150

std::string scratch() {
  const char* base = std::getenv("TMPDIR");
  std::string t = std::string(base && *base ? base : "/tmp") + "/ft4dem-seeds-XXXXXX";
  if (!mkdtemp(t.data())) throw std::runtime_error("mkdtemp failed");
  return t;
}

void write_seeds(const std::string& tmp, const fs::path& dir) {
  // The micro configuration with fewer spheres (kSeedSpheres: small seeds are fast to mutate and
  // to read; the bed still lies inside the micro vessel the fuzz target reads it into) and no
  // checkpoint but the one after each step.
  std::string text = ft4test::micro_config(1e9);
  text.replace(text.find("count = 150\n"), 12, "count = " + std::to_string(kSeedSpheres) + "\n");
  text.replace(text.find("[bed]\n"), 6, "[bed]\nsave = \"bed_micro.bin\"\n");
  const std::string cfg = ft4test::write_text(tmp + "/seed.toml", text);
  ft4::RunOptions o;
  o.threads = 1;
  o.progress = false;
  o.resume = false;
  o.keep_checkpoint = true;
  ft4::run_ft4(ft4::read_ft4_config(cfg), tmp + "/run", o);
  fs::create_directories(dir);
  fs::copy_file(tmp + "/bed_micro.bin", dir / "bed_micro.bin", fs::copy_options::overwrite_existing);
  fs::copy_file(tmp + "/run/checkpoint.bin", dir / "checkpoint_micro.bin",
                fs::copy_options::overwrite_existing);
  for (const char* n : {"bed_micro.bin", "checkpoint_micro.bin"})
    std::printf("fuzz_state_seeds: wrote %s (%ju bytes, state-file layout %u)\n",
                (dir / n).c_str(), static_cast<std::uintmax_t>(fs::file_size(dir / n)),
                dem::STATE_LAYOUT_VERSION);
}

int check_seeds(const std::string& tmp, const fs::path& dir) {
  const fuzz::MicroSetup& s = fuzz::micro_setup(tmp);
  const std::string bed = (dir / "bed_micro.bin").string();
  const std::string ckpt = (dir / "checkpoint_micro.bin").string();
  try {
    fuzz::read_as_bed(s, bed);
    if (!fuzz::read_as_checkpoint(s, ckpt))
      throw InputError(ckpt + ": its contact law is not the micro configuration's");
  } catch (const InputError& e) {
    std::fprintf(stderr,
                 "fuzz_state_seeds: a seed of the state_file fuzz target is refused by this "
                 "build:\n  %s\nThe seeds must be of this build's state-file layout (%u), or the "
                 "fuzzer tests only the header. Rewrite them with `make fuzz-seeds` and commit "
                 "tests/fuzz/corpus/state_file/.\n",
                 e.what(), dem::STATE_LAYOUT_VERSION);
    return 1;
  }
  std::printf("fuzz_state_seeds: %s and %s read as a bed and as a checkpoint (layout %u)\n",
              bed.c_str(), ckpt.c_str(), dem::STATE_LAYOUT_VERSION);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string mode = argc == 3 ? argv[1] : "";
  if (mode != "--write" && mode != "--check") {
    std::fprintf(stderr, "usage: %s --write DIR | --check DIR\n", argv[0]);
    return 2;
  }
  const std::string tmp = scratch();
  int rc = 0;
  try {
    if (mode == "--write") write_seeds(tmp, argv[2]);
    rc = check_seeds(tmp, argv[2]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_state_seeds: %s\n", e.what());
    rc = 1;
  }
  std::error_code ec;
  fs::remove_all(tmp, ec);
  return rc;
}
