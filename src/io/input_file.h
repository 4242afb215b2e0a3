// Reading users' input files within bounds: a size cap that holds for devices, pipes and special
// files, and reads that notice SIGINT/SIGTERM.
#pragma once

#include <cstddef>
#include <string>

#include "io/atomic_file.h"

namespace ftlab {

/// MiB, the caps of the inputs ftlab reads.
constexpr size_t kMiB = size_t{1} << 20;

/// Inputs read once: while an InputSnapshot lives (a command, a sweep, a study), every file
/// read through ReadInputFile (scenarios, --set-files, studies, baselines, law libraries' bytes)
/// is read from disk the first time and then served from that first reading, so every variant
/// of a batch, its fingerprint and what it publishes (study.yaml) see the same bytes even if the
/// file is edited meanwhile. Nested snapshots share the outermost one. Files above
/// kMaxPinnedBytes (results being merged) are not kept.
class InputSnapshot {
 public:
  InputSnapshot();
  ~InputSnapshot();
  InputSnapshot(const InputSnapshot&) = delete;
  InputSnapshot& operator=(const InputSnapshot&) = delete;
};
constexpr size_t kMaxPinnedBytes = 16 * kMiB;

/// The snapshot in force (a number that changes with each outermost snapshot), 0 if none: a
/// cache of what was made from inputs (compiled models) keys its entries by it.
unsigned long InputSnapshotGeneration();

/// The whole of `path` as bytes. Throws IoError naming the file and what it should be (`what`,
/// e.g. "scenario") if it cannot be opened, is a folder, or holds more than `max_bytes` (read
/// from a pipe or device only up to the cap, so /dev/zero ends at once); throws Interrupted if
/// SIGINT/SIGTERM arrives while waiting for a slow pipe.
std::string ReadInputFile(const std::string& path, size_t max_bytes, const std::string& what);

/// For files another library reads itself (an MJCF for MuJoCo): throws IoError unless `path` is
/// a regular file of at most `max_bytes`.
void CheckInputFile(const std::string& path, size_t max_bytes, const std::string& what);

}  // namespace ftlab
