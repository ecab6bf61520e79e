// tests/fuzz/position.hpp — checks that a parse error names its position (fuzz targets).
#pragma once

#include <charconv>
#include <string_view>
#include <system_error>

namespace ctopt::fuzz {

/// True if `message` starts with "<source>:<line>:<column>: " (line and column ≥ 1), the form of
/// every ctopt::ParseError of the JSON reader and the spline-file loader.
inline bool names_line_and_column(std::string_view message, std::string_view source) {
  if (message.substr(0, source.size()) != source) return false;
  const char* p = message.data() + source.size();
  const char* end = message.data() + message.size();
  for (int field = 0; field < 2; ++field) {
    if (p == end || *p != ':') return false;
    int value = 0;
    const auto r = std::from_chars(p + 1, end, value);
    if (r.ec != std::errc() || value < 1) return false;
    p = r.ptr;
  }
  return end - p >= 2 && p[0] == ':' && p[1] == ' ';
}

}  // namespace ctopt::fuzz
