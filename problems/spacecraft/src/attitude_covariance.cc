// Where the posterior attitude covariance is sampled (ctopt/spacecraft/attitude_covariance.hpp).
#include "ctopt/spacecraft/attitude_covariance.hpp"

#include <cmath>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/spacecraft/initialization.hpp"

namespace ctopt::spacecraft {

std::vector<double> uncertainty_sample_times(const SensorReadings& readings, const SensorSet& sensors, double T,
                                             double window, int max_count) {
  if (!std::isfinite(window) || !(window > 0.0)) {
    throw InvalidArgument("uncertainty window = " + format_double(window) + " s, expected a finite value > 0");
  }
  if (max_count < 1) {
    throw InvalidArgument("uncertainty samples = " + std::to_string(max_count) + ", expected at least 1");
  }
  std::vector<double> in_window;
  for (const double t : bearing_times(readings, sensors, T))
    if (t > T - window) in_window.push_back(t);
  const std::size_t n = in_window.size(), m = static_cast<std::size_t>(max_count);
  if (n <= m) return in_window;
  if (m == 1) return {in_window.back()};
  std::vector<double> out;
  for (std::size_t i = 0; i < m; ++i) {
    const double position = static_cast<double>(i) * static_cast<double>(n - 1) / static_cast<double>(m - 1);
    out.push_back(in_window[static_cast<std::size_t>(std::lround(position))]);
  }
  return out;
}

}  // namespace ctopt::spacecraft
