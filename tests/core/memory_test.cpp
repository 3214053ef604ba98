// The memory check of a configuration (core/memory.hpp): refused before allocating, with the
// estimate, when the spheres need more than the machine has.
#include <gtest/gtest.h>

#include <string>

#include "core/memory.hpp"

namespace ft4dem {
namespace {

std::string refusal(double count, double available) {
  try {
    check_particle_memory(count, "run.toml:12: bed.count", available);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Memory, TooManySpheresAreRefusedWithTheEstimateAndWhatIsAvailable) {
  const std::string msg = refusal(1e9, 24e9);
  EXPECT_EQ(msg, "run.toml:12: bed.count: 1000000000 spheres need about 4.5 TB of memory (4500 "
                 "bytes each); this machine has 24 GB available (MemAvailable, /proc/meminfo): "
                 "use fewer or larger spheres");
  EXPECT_NE(refusal(1e30, 24e9).find(": 1e+30 spheres need about "), std::string::npos)
      << refusal(1e30, 24e9);
}

TEST(Memory, WhatFitsOrAnUnknownMachineIsNotRefused) {
  EXPECT_EQ(refusal(1e6, 24e9), "");           // 4.5 GB of 24
  EXPECT_EQ(refusal(4e6, 18e9), "");           // exactly what is there
  EXPECT_NE(refusal(4e6 + 1, 18e9), "");
  EXPECT_EQ(refusal(1e9, 0.0), "");            // nothing known: not refused
  EXPECT_GT(available_memory_bytes(), 0.0);    // /proc/meminfo on Linux
  EXPECT_EQ(bytes_text(999), "999 B");
  EXPECT_EQ(bytes_text(1500), "1.5 kB");
  EXPECT_EQ(bytes_text(230e6), "230 MB");
}

}  // namespace
}  // namespace ft4dem
