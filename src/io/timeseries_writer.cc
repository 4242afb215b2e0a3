#include "io/timeseries_writer.h"

#include <charconv>

namespace ftlab {

TimeseriesWriter::TimeseriesWriter(const std::string& path, std::vector<Column> columns)
    : file_(path), columns_(std::move(columns)) {
  std::string header;
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (i) header += ',';
    header += columns_[i].name;
    if (!columns_[i].unit.empty()) header += "[" + columns_[i].unit + "]";
  }
  header += '\n';
  file_.Write(header);
  line_.resize(columns_.size() * 26 + 2);
}

void TimeseriesWriter::WriteRow(const double* row) {
  char* p = line_.data();
  char* end = p + line_.size();
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (i) *p++ = ',';
    p = std::to_chars(p, end, row[i]).ptr;
  }
  *p++ = '\n';
  file_.Write(line_.data(), static_cast<size_t>(p - line_.data()));
}

}  // namespace ftlab
