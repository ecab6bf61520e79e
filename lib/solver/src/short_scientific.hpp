// Internal: how the solver's messages print a norm, a tolerance or a threshold: "1.23e-04".
#pragma once

#include <cstdio>
#include <string>

namespace ctopt::detail {

/// v in scientific notation with three significant digits ("%.2e"): "1.23e-04".
inline std::string short_scientific(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2e", v);
  return buf;
}

}  // namespace ctopt::detail
