// Text for the commands' reports (internal to src/commands/).
#pragma once

#include <algorithm>
#include <cstdio>
#include <string>

namespace ftlab {

/// printf into a string, whatever its length.
template <typename... A>
std::string Format(const char* format, A... args) {
  const int n = std::snprintf(nullptr, 0, format, args...);
  std::string s(static_cast<size_t>(std::max(n, 0)) + 1, '\0');
  std::snprintf(s.data(), s.size(), format, args...);
  s.pop_back();
  return s;
}

}  // namespace ftlab
