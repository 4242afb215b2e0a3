#include "io/timeseries_writer.h"

#include <algorithm>
#include <charconv>

namespace ftlab {

TimeseriesWriter::TimeseriesWriter(const std::string& path, std::vector<Column> columns,
                                   size_t block_rows, size_t max_blocks)
    : file_(path),
      columns_(std::move(columns)),
      block_rows_(std::max<size_t>(block_rows, 1)),
      max_blocks_(std::max<size_t>(max_blocks, 1)) {
  std::string header;
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (i) header += ',';
    header += columns_[i].name;
    if (!columns_[i].unit.empty()) header += "[" + columns_[i].unit + "]";
  }
  header += '\n';
  file_.Write(header);
  block_.reserve(block_rows_ * columns_.size());
  formatter_ = std::thread([this] { FormatterLoop(); });
}

TimeseriesWriter::~TimeseriesWriter() { Stop(); }

void TimeseriesWriter::Stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (formatter_.joinable()) formatter_.join();
}

void TimeseriesWriter::WriteRow(const double* row) {
  block_.insert(block_.end(), row, row + columns_.size());
  if (block_.size() >= block_rows_ * columns_.size()) {
    std::vector<double> next;
    {
      std::unique_lock<std::mutex> lock(mu_);
      if (!free_.empty()) {
        next = std::move(free_.front());
        free_.pop_front();
      }
    }
    next.clear();
    next.reserve(block_rows_ * columns_.size());
    std::swap(next, block_);
    Hand(std::move(next));
  }
}

void TimeseriesWriter::Hand(std::vector<double>&& block) {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [&] { return blocks_out_ < max_blocks_ || error_; });
  if (error_) std::rethrow_exception(error_);
  full_.push_back(std::move(block));
  ++blocks_out_;
  lock.unlock();
  cv_.notify_all();
}

void TimeseriesWriter::FormatterLoop() {
  const size_t w = columns_.size();
  std::string text;
  for (;;) {
    std::vector<double> block;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return stop_ || !full_.empty(); });
      if (full_.empty()) return;  // stopped and drained
      block = std::move(full_.front());
      full_.pop_front();
    }
    try {
      const size_t rows = block.size() / w;
      text.resize(rows * (w * 25 + 1));
      char* p = text.data();
      char* end = p + text.size();
      for (size_t r = 0; r < rows; ++r) {
        const double* row = block.data() + r * w;
        for (size_t i = 0; i < w; ++i) {
          if (i) *p++ = ',';
          p = std::to_chars(p, end, row[i]).ptr;  // at most 24 characters
        }
        *p++ = '\n';
      }
      file_.Write(text.data(), static_cast<size_t>(p - text.data()));
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu_);
      if (!error_) error_ = std::current_exception();
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      free_.push_back(std::move(block));
      --blocks_out_;
    }
    cv_.notify_all();
  }
}

void TimeseriesWriter::Commit() {
  if (!block_.empty()) {
    Hand(std::move(block_));
    block_.clear();
  }
  Stop();  // drains every handed block
  if (error_) std::rethrow_exception(error_);
  file_.Commit();
}

}  // namespace ftlab
