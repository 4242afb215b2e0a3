// The time-series observer: timeseries.csv from the per-sample record through one column table
// (name, unit, getter), so a column's name, unit and value are written in one place.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/sample.h"
#include "io/timeseries_writer.h"

namespace ftlab {

/// One or more columns filled by one getter (out has names.size() values).
struct ColumnGroup {
  std::vector<std::string> names;
  std::string unit;
  void (*get)(const Sample& s, double* out);
};

/// The core's column table of timeseries.csv, in order (docs/guide/outputs.md).
const std::vector<ColumnGroup>& LogColumnGroups();
/// The table expanded to CSV columns, then the operations' parts' columns (ops/registry.h).
std::vector<Column> LogColumns();

/// The time series in memory: the columns and their values, row after row.
struct TimeseriesTable {
  std::vector<Column> columns;
  std::vector<double> values;  ///< row-major, columns.size() per row
  size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
};

/// Writes `table` as timeseries.csv to `path` (atomically; the same text as a run's own).
void WriteTimeseriesCsv(const std::string& path, const TimeseriesTable& table);

class TimeseriesLog : public SampleObserver {
 public:
  /// Every `decimation`-th sample: streamed to `path` (committed by Commit; "" = no file) and,
  /// if `table` is not null, kept in it.
  TimeseriesLog(const std::string& path, int decimation, TimeseriesTable* table = nullptr);
  void OnSample(const Sample& s) override;
  void Commit() {
    if (writer_) writer_->Commit();
  }

 private:
  std::unique_ptr<TimeseriesWriter> writer_;
  TimeseriesTable* table_;
  int decimation_;
  std::vector<double> row_;
  size_t parts_;  // the operations' parts' columns, last (ops/registry.h)
};

}  // namespace ftlab
