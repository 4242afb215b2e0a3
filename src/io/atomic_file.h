// Files that appear under their final name only when complete (temporary name, then rename).
#pragma once

#include "common/errors.h"
#include <cstdio>
#include <stdexcept>
#include <string>

namespace ftlab {

/// I/O failure (cannot create, write or rename an output). Maps to exit code 2.
class IoError : public InputError {
 public:
  using InputError::InputError;
};

/// Writes to "<path>.<pid>-<n>.partial" (a name of its own); Commit() flushes, fsyncs and renames it to `path`. If the object is
/// destroyed without Commit() (error, exception, divergence), the partial file is removed, so a
/// failed run never leaves a file that looks complete. Throws IoError.
class AtomicFile {
 public:
  explicit AtomicFile(std::string path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  void Write(const char* data, size_t size);
  void Write(const std::string& s) { Write(s.data(), s.size()); }
  void Commit();
  const std::string& path() const { return path_; }

 private:
  std::string path_, tmp_path_;
  std::FILE* file_ = nullptr;
};

/// Writes a whole file atomically.
void WriteFileAtomic(const std::string& path, const std::string& contents);

/// Creates a directory and its parents; throws IoError naming it.
void MakeDirectories(const std::string& dir);

}  // namespace ftlab
