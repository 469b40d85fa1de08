// Number formatting for messages, TOML and summaries, in one place.
#pragma once

#include <array>
#include <charconv>
#include <cstdio>
#include <string>

namespace hhv {

/// Shortest text that reads back to exactly the same double ("0.1", "7000", "4.26e-09").
inline std::string format_number(double v) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), v);
  return std::string(buffer.data(), result.ptr);
}

/// `significant` significant digits, %g style, for human-readable output.
inline std::string format_number(double v, int significant) {
  std::array<char, 32> buffer{};
  std::snprintf(buffer.data(), buffer.size(), "%.*g", significant, v);
  return buffer.data();
}

/// printf-style text for messages: format_printf("R = %g must be > 0", r).
template <class... Args>
std::string format_printf(const char* format, Args... args) {
  const int n = std::snprintf(nullptr, 0, format, args...);
  std::string out(n > 0 ? n : 0, '\0');
  std::snprintf(out.data(), out.size() + 1, format, args...);
  return out;
}

}  // namespace hhv
