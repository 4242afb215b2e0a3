// Output folders as transactions: one writer at a time (an advisory lock), every artifact of a
// run written into a private staging folder beside it, and all of them published together with
// a manifest.json (files, sizes, SHA-256). A failure at any point leaves the earlier complete set
// untouched (or nothing).
#pragma once

#include <nlohmann/json.hpp>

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
  /// Takes the folder's lock and makes a staging folder beside it (same file system).
  RunFolderTransaction(const std::string& dir, const std::string& what);
  /// Without Publish(): the staging folder is removed; `dir` is untouched.
  ~RunFolderTransaction();
  RunFolderTransaction(const RunFolderTransaction&) = delete;
  RunFolderTransaction& operator=(const RunFolderTransaction&) = delete;

  const std::string& dir() const { return dir_; }
  const std::string& staging() const { return staging_; }
  /// Writes staging/manifest.json (`info` plus the files) and swaps the staging folder with
  /// `dir` in one rename (RENAME_EXCHANGE): readers see the whole old set or the whole new one.
  /// Entries of the old folder that are no ftlab artifacts (a user's notes) are moved into the
  /// new one; the old artifacts are removed. Throws IoError.
  void Publish(nlohmann::json info);

 private:
  std::string dir_, staging_;
  FolderLock lock_;
  bool published_ = false;
};

/// True for the names ftlab writes into output folders (timeseries.csv, metrics.json, ...,
/// video.mp4, frames, plots, sweep.csv, part-K-of-N.json, and temporary files).
bool IsFtlabArtifact(const std::string& name);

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

/// Points BASE/latest at `dir` (a folder in BASE), replacing the link in one rename.
void PointLatest(const std::string& base, const std::string& dir);

/// Replaces DIR/NAME (a file or a folder, e.g. frames/) by `fresh` (beside it, same file
/// system) in one rename where possible; removes what was there.
void ReplaceArtifact(const std::string& dir, const std::string& name, const std::string& fresh);

}  // namespace ftlab
