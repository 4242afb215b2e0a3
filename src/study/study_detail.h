// Helpers of the study's reader and of its results (internal to src/study/).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include "study/study.h"

namespace ftlab::study_detail {

inline bool ParseNumber(const std::string& s, double* x) {
  if (s.empty()) return false;
  char* end = nullptr;
  *x = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(*x);
}

// Two axis values are the same if their texts are, or both are the same number ("5" and "5.0").
inline bool SameValue(const std::string& a, const std::string& b) {
  double x = 0, y = 0;
  return a == b || (ParseNumber(a, &x) && ParseNumber(b, &y) && x == y);
}

inline int AxisIndex(const StudyOperation& op, const std::string& key) {
  for (size_t i = 0; i < op.axes.size(); ++i) {
    if (op.axes[i].key == key) return static_cast<int>(i);
  }
  return -1;
}

inline const StudyOperation* FindOperation(const Study& st, const std::string& name,
                                           size_t* index) {
  for (size_t i = 0; i < st.operations.size(); ++i) {
    if (st.operations[i].name == name) {
      if (index) *index = i;
      return &st.operations[i];
    }
  }
  return nullptr;
}

inline std::string AxisNames(const StudyOperation& op) {
  std::string out;
  for (const auto& a : op.axes) out += (out.empty() ? "" : ", ") + a.key;
  return out.empty() ? "(none)" : out;
}

inline bool Selected(const StudyOperation& op, const AxisFilter& filter, const SweepRow& row) {
  for (const auto& [key, values] : filter) {
    const int a = AxisIndex(op, key);
    if (std::none_of(values.begin(), values.end(),
                     [&](const std::string& v) { return SameValue(v, row.values[a]); })) {
      return false;
    }
  }
  return true;
}

}  // namespace ftlab::study_detail
