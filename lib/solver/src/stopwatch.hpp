// Internal: the clock of the solver's time accounting (the *_time_seconds of Summary and
// IterationSummary).
#pragma once

#include <chrono>

namespace ctopt::detail {

/// The solver's clock (monotonic).
using Clock = std::chrono::steady_clock;

/// Seconds from t0 to now.
inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace ctopt::detail
