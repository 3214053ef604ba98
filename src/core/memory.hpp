#pragma once
/// A configuration that needs more memory than the machine has is refused before anything is
/// allocated, with the estimate (issue 13): a sphere count of 1e9 is an error naming the key,
/// not an out-of-memory kill minutes later.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.hpp"

namespace ft4dem {

/// Memory a run needs per sphere, in bytes: the peak RSS of `ft4dem run` grows by 4.1 kB per
/// sphere (1,700 to 32,000 spheres; BENCHMARKS.md, "Memory per particle of a run"), plus 10%.
inline constexpr double BYTES_PER_PARTICLE = 4500.0;

/// The memory available to a new process, in bytes: MemAvailable of /proc/meminfo, else the
/// free physical pages (sysconf); 0 when neither is known.
inline double available_memory_bytes() {
  std::ifstream f("/proc/meminfo");
  std::string key;
  double kb = 0;
  std::string unit;
  while (f >> key >> kb) {
    std::getline(f, unit);
    if (key == "MemAvailable:") return kb * 1024.0;
  }
  const long pages = sysconf(_SC_AVPHYS_PAGES), page = sysconf(_SC_PAGESIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

/// "1.5 TB", "230 MB": bytes in the unit that gives 1-999 (powers of 1000).
inline std::string bytes_text(double b) {
  const char* units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (b >= 999.5 && u < 6) {
    b /= 1000.0;
    ++u;
  }
  char s[32];
  std::snprintf(s, sizeof s, b < 9.95 && u > 0 ? "%.1f %s" : "%.0f %s", b, units[u]);
  return s;
}

/// Throws InputError "WHERE: COUNT spheres need about X of memory (B bytes each); this machine
/// has Y available (MemAvailable, /proc/meminfo): ..." when `count` spheres would need more than
/// the memory available (`available` bytes; by default available_memory_bytes(), and no check
/// when that is unknown). `count` is a double so that an estimate beyond any integer is refused
/// too.
inline void check_particle_memory(double count, const std::string& where,
                                  double available = available_memory_bytes()) {
  if (!(count >= 0.0)) return;  // NaN counts are refused where they are computed
  const double need = count * BYTES_PER_PARTICLE;
  if (available <= 0.0 || need <= available) return;
  char n[32];
  std::snprintf(n, sizeof n, count < 1e15 ? "%.0f" : "%.3g", count);
  std::ostringstream msg;
  msg << where << ": " << n << " spheres need about " << bytes_text(need) << " of memory ("
      << static_cast<int>(BYTES_PER_PARTICLE) << " bytes each); this machine has "
      << bytes_text(available)
      << " available (MemAvailable, /proc/meminfo): use fewer or larger spheres";
  throw InputError(msg.str());
}

}  // namespace ft4dem
