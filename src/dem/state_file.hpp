#pragma once
/// The one header of ft4dem's binary state files (run checkpoints and prepared beds), written
/// first in every such file. It names the layout version, what the file is, the contact law
/// whose history the file carries, and the size and CRC-32 of what follows, so that a file of
/// another layout or law is refused with a clear message instead of being misread, and a
/// truncated, corrupted or foreign file is detected instead of resumed from. Every later change
/// of a state file's layout bumps STATE_LAYOUT_VERSION.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>

#include "dem/contact/law_registry.hpp"

namespace ft4dem::dem {

/// Version 1: the files before this header (magic "F4DEM001"/"FT4RUN01"). Version 2: this header,
/// ContactHistory of 6 doubles, 8 wall-contact slots per particle. Version 3: a run checkpoint
/// also holds each stroke's torque energy. Version 4: a run checkpoint holds the run's shared
/// state, then each step's own (src/ft4/step.hpp). Version 5: the header ends with the payload's
/// size in bytes and a CRC-32 over the header and the payload. Version 6: the simulation's state
/// ends with each wall's load-control offset, speed and integral term (wall.hpp, LoadControl).
/// Version 7: and its spin and the rotation turned by it. Version 8: then the neighbour skin
/// the pair list was built with and the step of that build (the skin adapts, simulation.hpp).
/// Version 9: of the wall-contact slots only those in use, particle by particle (their count
/// per particle as before), not 8 per particle.
inline constexpr std::uint32_t STATE_LAYOUT_VERSION = 9;

enum class StateKind : std::uint32_t { checkpoint = 1, bed = 2 };

struct StateHeader {
  std::uint32_t layout_version = STATE_LAYOUT_VERSION;
  StateKind kind = StateKind::checkpoint;
  LawSpec law;                ///< slot names and the history size of each slot's model
  std::uint32_t history_stored = 0;      ///< doubles stored per contact
  std::uint32_t wall_slots = 0;          ///< wall-contact slots stored per particle
  std::uint64_t payload_bytes = 0;       ///< bytes after the header
  std::uint32_t checksum = 0;            ///< CRC-32 of the header before this field, then the payload
};

/// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, as zlib's crc32): `crc32("123456789")`
/// is 0xCBF43926. Pass the previous result as `crc` to continue over more bytes.
std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc = 0);

/// The header this build writes for a simulation with `law`.
StateHeader current_header(StateKind kind, const LawSpec& law);

/// A whole state file: `h` with payload_bytes and checksum set from `payload`, then the payload.
std::string state_file_bytes(StateHeader h, const std::string& payload);

/// Writes state_file_bytes atomically to `path` (io::write_file_atomic).
void write_state_file(const std::string& path, const StateHeader& h, const std::string& payload);

/// What read_state_file found: the header and the payload it covers.
struct StateFile {
  StateHeader header;
  std::string payload;
};

/// Reads a whole state file and checks it against `expected`: kind and layout always; the
/// payload's size against the file's and its CRC-32 (a truncated or corrupted file is refused;
/// builds with FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION skip the CRC so that a fuzzer reaches the
/// parser behind it); with `check_law`, also the contact history of the law (models whose slot
/// keeps history must be the same). Throws InputError naming `path` and saying what to do.
StateFile read_state_file(const std::string& path, const StateHeader& expected,
                          bool check_law = true);

/// The same from bytes in memory; `file` names them in messages.
StateFile parse_state_file(const std::string& bytes, const std::string& file,
                           const StateHeader& expected, bool check_law = true);

/// Runs `parse` on a stream over the payload. An InputError it throws (a count beyond the
/// bytes left, a truncated or inconsistent payload) is reported as one of `file`, with what to
/// do. With `whole`, bytes left after `parse` are an error too.
void parse_state_payload(const StateFile& sf, const std::string& file,
                         const std::function<void(std::istream&)>& parse, bool whole = true);

/// The bytes left to read in a seekable stream (0 when it cannot tell): the bound of every count
/// read from a state file, so that a corrupt length is refused before anything is allocated.
std::uint64_t bytes_left(std::istream& is);

/// Reads a count of elements of `element_bytes` each and refuses one that needs more bytes
/// than `is` has left ("state file is corrupt: ...", `what` names the array).
std::uint64_t read_count(std::istream& is, std::size_t element_bytes, const char* what);

/// What a state file's messages tell the user to do, by kind ("run again with --fresh", ...).
std::string state_file_remedy(StateKind kind);

/// Whether two laws keep the same contact history (the check of read_state_file).
bool same_history(const LawSpec& a, const LawSpec& b);

}  // namespace ft4dem::dem
