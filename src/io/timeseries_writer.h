// Streams fixed-width rows of doubles to a CSV file with a "name[unit]" header row.
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "io/atomic_file.h"

namespace ftlab {

struct Column {
  std::string name;  ///< e.g. "q1"
  std::string unit;  ///< e.g. "rad"; "" for dimensionless
};

/// Streams rows to CSV (std::to_chars, shortest round-trip form). WriteRow only copies the row
/// into a block; full blocks go to a formatter thread that turns them into text and writes them,
/// so number formatting (about 40 ns a value) runs beside the simulation instead of in it. At
/// most `max_blocks` blocks exist (the producer waits when the formatter lags), so memory stays
/// flat however long the run. The file is written atomically (see AtomicFile) by Commit(); a
/// writer destroyed without Commit() leaves no file. Write errors surface, as IoError, from the
/// next WriteRow or from Commit().
class TimeseriesWriter {
 public:
  TimeseriesWriter(const std::string& path, std::vector<Column> columns, size_t block_rows = 256,
                   size_t max_blocks = 4);
  ~TimeseriesWriter();
  TimeseriesWriter(const TimeseriesWriter&) = delete;
  TimeseriesWriter& operator=(const TimeseriesWriter&) = delete;

  size_t width() const { return columns_.size(); }
  /// row must hold width() values.
  void WriteRow(const double* row);
  /// Writes what is left, waits for the formatter and commits the file.
  void Commit();

 private:
  void Hand(std::vector<double>&& block);  // to the formatter; waits while max_blocks are busy
  void FormatterLoop();
  void Stop();

  AtomicFile file_;
  std::vector<Column> columns_;
  const size_t block_rows_, max_blocks_;
  std::vector<double> block_;  // the producer's current block
  size_t blocks_out_ = 0;      // blocks handed over and not yet returned
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<std::vector<double>> full_, free_;
  bool stop_ = false;
  std::exception_ptr error_;
  std::thread formatter_;
};

}  // namespace ftlab
