// Streams fixed-width rows of doubles to a CSV file with a "name[unit]" header row.
#pragma once

#include <string>
#include <vector>

#include "io/atomic_file.h"

namespace ftlab {

struct Column {
  std::string name;  ///< e.g. "q1"
  std::string unit;  ///< e.g. "rad"; "" for dimensionless
};

/// Streams rows without per-row allocation (std::to_chars, shortest round-trip form); the file is
/// written atomically (see AtomicFile) when Commit() is called.
class TimeseriesWriter {
 public:
  TimeseriesWriter(const std::string& path, std::vector<Column> columns);
  size_t width() const { return columns_.size(); }
  /// row must hold width() values.
  void WriteRow(const double* row);
  void Commit() { file_.Commit(); }

 private:
  AtomicFile file_;
  std::vector<Column> columns_;
  std::string line_;
};

}  // namespace ftlab
