#pragma once
// Checkpoint of a DemSystem: every piece of state the next step reads (particles, their forces,
// neighbour lists with contact histories, wall states, time and counters), so that a run restored
// from a checkpoint continues bitwise identically to an unbroken run with the same thread count.
// Binary, native byte order, magic "BELTDEM2" (format 1 lacked the wall lists' build positions);
// written atomically (temporary file, then rename). The options and materials are not stored: the
// restoring run rebuilds the system from the same scene and then loads the state into it (the wall
// count, kinds and materials must match).
#include <filesystem>
#include <iosfwd>

namespace beltlab::dem {

class DemSystem;

class DemCheckpoint {
 public:
  static void save(const DemSystem& system, std::ostream& out);
  static void load(DemSystem& system, std::istream& in);  // throws InputError on a bad file
  static void save_file(const DemSystem& system, const std::filesystem::path& file);
  static void load_file(DemSystem& system, const std::filesystem::path& file);
};

}  // namespace beltlab::dem
