// The sweep parameters and thinning a sweep (ctopt/experiments/spacecraft/sweep.hpp).
#include "ctopt/experiments/spacecraft/sweep.hpp"

#include <string>

#include "ctopt/core/error.hpp"

namespace ctopt::spacecraft {

const SweepParameterInfo& sweep_parameter_info(SweepParameter parameter) {
  static const SweepParameterInfo kInfo[] = {
      {"duration_h", "observation time T [h]", "h", "--duration", "T h"},
      {"prior_error_deg", "angle of the prior mean from the true attitude [deg]", "deg", "--prior-error",
       "prior error deg"},
      {"noise_factor", "noise factor F on every sensor sigma", "", "--noise-factor", "noise factor"},
      {"thruster_factor", "thruster power factor f_tau [1 = 100 %]", "", "--thruster-factor", "thruster factor"},
      {"sensor_period_s", "sensor period [s]", "s", "--sensor-period", "sensor period s"},
      {"knot_spacing_s", "time between knots [s]", "s", "--knot-spacing", "knot spacing s"},
  };
  return kInfo[static_cast<int>(parameter)];
}

const std::vector<SweepParameter>& sweep_parameters() {
  static const std::vector<SweepParameter> kAll{SweepParameter::kDuration,     SweepParameter::kPriorError,
                                                SweepParameter::kNoiseFactor,  SweepParameter::kThrusterFactor,
                                                SweepParameter::kSensorPeriod, SweepParameter::kKnotSpacing};
  return kAll;
}

std::vector<double> thin_values(const std::vector<double>& values, int points) {
  const auto length = static_cast<long long>(values.size());
  if (points < 2 || points > length) {
    throw InvalidArgument("thin_values: " + std::to_string(points) + " of " + std::to_string(length) +
                          " values, expected 2 ... " + std::to_string(length));
  }
  std::vector<double> thinned;
  const long long n = points - 1;
  for (long long i = 0; i <= n; ++i) {
    const long long index = (2 * i * (length - 1) + n) / (2 * n);  // round(i (L − 1) / n), halves up
    thinned.push_back(values[static_cast<std::size_t>(index)]);
  }
  return thinned;
}

Sweep thin_sweep(const Sweep& sweep, int points) {
  const auto length = static_cast<long long>(sweep.values.size());
  const std::string of = "the sweep over " + std::string(sweep_parameter_info(sweep.parameter).name) + " has " +
                         std::to_string(length) + (length == 1 ? " value" : " values");
  if (points < 2 || points > length) {
    throw InvalidArgument("--sweep-points " + std::to_string(points) + ": out of range, expected an integer in 2 ... " +
                          std::to_string(length) + " (" + of + ")");
  }
  Sweep thinned = sweep;
  thinned.values = thin_values(sweep.values, points);
  return thinned;
}

}  // namespace ctopt::spacecraft
