#pragma once
// What every fuzz target shares (docs/fuzzing.md): a scratch folder for inputs that a reader
// takes as a file, and the rule that an input may only end in the reader's own input error.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <typeinfo>

#include "core/error.hpp"

namespace ft4dem::fuzz {

/// This process's scratch folder (under $TMPDIR or /tmp), removed when the process exits.
inline const std::string& scratch_dir() {
  static const std::string dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::string t = std::string(base && *base ? base : "/tmp") + "/ft4dem-fuzz-XXXXXX";
    if (!mkdtemp(t.data())) {
      std::perror("fuzz: mkdtemp");
      std::abort();
    }
    static std::string keep = t;
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(keep, ec);
    });
    return t;
  }();
  return dir;
}

/// Writes the input to scratch_dir()/name and returns its path.
inline std::string write_input(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_dir() + "/" + name;
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  f.close();
  if (!f) {
    std::fprintf(stderr, "fuzz: cannot write %s\n", path.c_str());
    std::abort();
  }
  return path;
}

/// Runs one reader on the input. Its own InputError (bad data, said clearly) ends the input;
/// any other exception is a finding: reported, then abort() so that libFuzzer keeps the input
/// and the replay test fails.
template <class F>
void only_input_errors(const char* reader, F&& f) {
  try {
    f();
  } catch (const InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz: %s threw %s, not InputError: %s\n", reader, typeid(e).name(),
                 e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz: %s threw something that is not a std::exception\n", reader);
    std::abort();
  }
}

}  // namespace ft4dem::fuzz
