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

/// The column table of timeseries.csv, in order (README: "Time series").
const std::vector<ColumnGroup>& LogColumnGroups();
/// The table expanded to CSV columns.
std::vector<Column> LogColumns();

class TimeseriesLog : public SampleObserver {
 public:
  /// Streams to `path` (committed by Commit); every `decimation`-th sample.
  TimeseriesLog(const std::string& path, int decimation);
  void OnSample(const Sample& s) override;
  void Commit() { writer_.Commit(); }

 private:
  TimeseriesWriter writer_;
  int decimation_;
  std::vector<double> row_;
};

}  // namespace ftlab
