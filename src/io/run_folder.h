// Output folders as transactions: one writer at a time (an advisory lock), every artifact of a
// run written into a private staging folder beside it, and all of them published together with
// a manifest.json (files, sizes, SHA-256). A failure at any point leaves the earlier complete set
// untouched (or nothing).
#pragma once

#include <nlohmann/json.hpp>
#include <sys/types.h>

#include <string>
#include <vector>

#include "io/atomic_file.h"

namespace ftlab {

/// An exclusive claim on an output folder for the object's life: flock on the lock file
/// `<parent>/.<name>.lock` beside the folder (a stable inode: the folder itself is swapped on
/// publish), which holds the holder's pid, command and start time. Not inherited by children.
class FolderLock {
 public:
  /// Throws IoError at once if another process holds it: "output folder 'DIR' is in use by
  /// another ftlab (pid N: WHAT, since T)".
  FolderLock(const std::string& dir, const std::string& what);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

/// Removes the staging folders of process `pid`'s transactions of output folder `dir` (a child
/// that died before it published).
void RemoveStagingOf(const std::string& dir, pid_t pid);

/// Removes the staging folders of this process's transactions in flight (nothing published):
/// for a stop that cannot unwind (the law watchdog ending the process).
void RemoveStagingFolders();

/// The SHA-256 of a file, lower-case hex; throws IoError naming it.
std::string Sha256File(const std::string& path);

/// The manifest entries of the files under `dir` (recursively, sorted by path; manifest.json
/// itself left out): [{path, size, sha256}].
nlohmann::json ManifestFiles(const std::string& dir);

/// Checks DIR/manifest.json against the files: every listed file present with its size and
/// SHA-256, and no artifact beside them. "" if it verifies, else what is wrong (one line).
std::string VerifyManifest(const std::string& dir);

/// A whole new result set for `dir` (a run): written into Staging(), published by Publish().
class RunFolderTransaction {
 public:
  /// Claims `dir` (ClaimOutputFolder: refused if it is a link, no folder, or holds a user's
  /// entry of one of the names in `writes`), takes its lock, removes the staging folders of
  /// killed writers of it, and makes a staging folder beside it (same file system).
  RunFolderTransaction(const std::string& dir, const std::string& what,
                       const std::vector<std::string>& writes = {});
  /// Without Publish(): the staging folder is removed; `dir` is untouched.
  ~RunFolderTransaction();
  RunFolderTransaction(const RunFolderTransaction&) = delete;
  RunFolderTransaction& operator=(const RunFolderTransaction&) = delete;

  const std::string& dir() const { return dir_; }
  const std::string& staging() const { return staging_; }
  /// Writes the manifest (`info` plus the files) and publishes the staged set. The folder's
  /// entries are claimed again (ClaimOutputFolder): a user's entry where the set writes is
  /// refused, nothing published. If `dir` holds only ftlab's files, the staging folder (given
  /// the old folder's mode, owner and group) is swapped with it in one rename (RENAME_EXCHANGE):
  /// readers see the whole old set or the whole new one; the old set's files are removed. If it
  /// holds a user's files, they and the folder stay untouched (inode, bytes, mode) and the
  /// artifacts are replaced one rename each, the old manifest removed first and the new one
  /// written last. ftlab's entries named in `keep` (a study's parts/, the merge's input) are carried
  /// over, not listed (they are no part of the result set). Throws IoError.
  void Publish(nlohmann::json info, const std::vector<std::string>& keep = {});

 private:
  std::string dir_, staging_;
  FolderLock lock_;
  bool published_ = false;
};

/// Rewrites DIR/manifest.json after some of its artifacts were replaced in place (render,
/// plots): the entries of `changed` (top-level names; a folder's files under it) are recomputed
/// (dropped if gone), the others kept. Call under the folder's FolderLock. A folder without a
/// manifest gets one listing every artifact. `info`'s keys are set (e.g. a sweep's status).
void UpdateManifest(const std::string& dir, const std::vector<std::string>& changed,
                    const nlohmann::json& info = nlohmann::json::object());

/// A new folder name under `base` for a run without --out: BASE/YYYYmmdd-HHMMSS (UTC; "-2", "-3"
/// ... when taken), reserved by creating its lock file exclusively, so two runs started in the
/// same second get two folders. Returns the path (not yet created: the run publishes it).
std::string ReserveTimestampedFolder(const std::string& base);

/// Throws IoError (one line naming it) if DIR/manifest.json exists and is not a well-formed
/// ftlab manifest (no JSON, another format, a files list of another shape): checked before a
/// command changes a folder it will update.
void CheckManifest(const std::string& dir);

/// Throws IoError unless BASE/latest is absent or ftlab's link (to a sibling folder): a user's
/// file, folder or other link of that name is never replaced. Checked before a run.
void CheckLatest(const std::string& base);

/// Points BASE/latest at `dir` (a folder in BASE), replacing ftlab's link in one rename.
void PointLatest(const std::string& base, const std::string& dir);

/// Replaces DIR/NAME (a file or a folder, e.g. frames/) by `fresh` (beside it, same file
/// system) in one rename; removes what was there, which must be listed in DIR's manifest
/// (IoError otherwise: a user's file of that name is never replaced).
void ReplaceArtifact(const std::string& dir, const std::string& name, const std::string& fresh);

}  // namespace ftlab
