// Ownership of output paths: ftlab writes only into what it made. Every command checks its
// outputs here before any work (a refusal is one line, exit 2, nothing computed or written):
//
//   - a single output file (a JUnit report, a tune fragment, a video, a baseline, a shard's
//     part) may be absent or a regular file ftlab made, recognised by its signature; a symbolic
//     link, a folder, a device, a FIFO, a socket or any other file is never replaced;
//   - an output folder may be absent, or a real folder (not a link); its entries are ftlab's
//     when its manifest.json lists them (a folder entry: every file under it), or when they
//     carry ftlab's signature (a sweep's part files, which have no manifest); everything else is
//     the user's and is never deleted, replaced, moved or changed, and a user's entry where the
//     command would write is refused.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

#include "io/atomic_file.h"

namespace ftlab {

/// The kinds of single files ftlab writes and how it recognises them afterwards.
enum class MadeFile {
  kJunit,         ///< <testsuite name="ftlab check" in its first lines
  kTuneFragment,  ///< first line "# ftlab tune "
  kBaseline,      ///< JSON with "format": "ftlab-baseline/1"
  kSweepPart,     ///< JSON with "format": "ftlab-sweep-part/..."
  kVideo,         ///< an MP4 whose video track's handler is kVideoHandler
};

/// The handler name ftlab's MP4s carry (ffmpeg -metadata:s:v:0 handler_name=...).
constexpr const char* kVideoHandler = "ftlab video";

/// True if `path` is a regular file (not followed through a link) of kind `kind` made by ftlab.
bool MadeByFtlab(const std::string& path, MadeFile kind);

/// For a single-file output: returns if `path` is absent (its parent folder is created if
/// missing; a parent that is no folder is refused) or a regular file ftlab made. Throws IoError
/// naming the path, what it is and what was expected otherwise. `what` names the option
/// ("--junit", "tune --out").
void ClaimOutputFile(const std::string& path, MadeFile kind, const std::string& what);

/// An existing folder's entries by owner.
struct FolderClaim {
  bool exists = false;
  std::vector<std::string> ours;     ///< top-level names ftlab made (manifest or signature)
  std::vector<std::string> foreign;  ///< everything else: never touched
  mode_t mode = 0;                   ///< the folder's mode, owner and group (kept on publish)
  uid_t uid = 0;
  gid_t gid = 0;
};

/// Looks at output folder `dir` and sorts its entries. Throws IoError if `dir` is a symbolic
/// link or exists and is no folder, or if a foreign entry has one of the top-level names in
/// `writes` (the command would replace it). `what` names the option ("run --out").
FolderClaim ClaimOutputFolder(const std::string& dir, const std::vector<std::string>& writes,
                              const std::string& what);

/// True if top-level entry `name` of `dir` is listed (wholly) in `dir`'s manifest.
bool ListedInManifest(const std::string& dir, const std::string& name);

/// Removes an entry ClaimOutputFolder found to be ftlab's (a file, or a folder of files), never
/// following a link. Errors are ignored (what stays is reported by the next claim).
void RemoveOurs(const std::string& path);

/// Removes the temporaries of killed ftlab writers in `dir` whose names start with `prefix`
/// (".video.mp4." for a render's): files or folders of files named "*.PID[-K].partial[.mp4]"
/// whose process is gone.
void RemoveStaleTemporaries(const std::string& dir, const std::string& prefix);

/// The longest output name ftlab takes (it adds ".staging-PID-K.old" and the like; a name has at
/// most 255 bytes). Throws IoError for a longer one, naming the option.
constexpr size_t kMaxOutputName = 200;
void CheckNameLength(const std::string& path, const std::string& what);

}  // namespace ftlab
