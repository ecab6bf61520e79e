/// \file
/// ctopt/experiments/spacecraft/sweep.hpp — the open parameter of an experiment of Section V: the quantity on
/// the abscissa of a figure and the values it takes.
///
/// "We defined several experiments by picking a simulator configuration and an estimator
/// configuration up to one open parameter. This parameter will be varied in a specific interval and
/// make up the abscissa of the two-dimensional result plots." (Section V). A Sweep names that
/// parameter and its values; ExperimentConfig::sweep (experiment.hpp) carries it, and the runner
/// runs the whole seed ensemble for every estimator at every value:
///
///     ExperimentConfig config = preset_config("fig5");        // noise factor 1 ... 100
///     config.sweep = thin_sweep(*config.sweep, 3);             // 1, 10, 100
///     const ExperimentResults r = run_experiment(config);      // 3 values x 5 estimators
///
/// The parameters, their names (the JSON "parameter"."name"), units and what a value sets:
///
///     duration_h        observation time T, h                    ExperimentConfig::duration = 3600 v
///     prior_error_deg   angle of the prior mean from the truth   prior_error_deg = v
///     noise_factor      F on every sensor σ and σ_u              noise_factor = v
///     thruster_factor   f_τ of Eq. (61), 1 = 100 %               thruster_factor = v
///     sensor_period_s   period of every sensor, s                sensor_period = v
///     knot_spacing_s    knot spacing of every spline, s          knot_spacing = v
///
/// Values keep the units of the command-line flag of the parameter (`--duration` in hours,
/// `--thruster-factor` as a factor, not in percent). A sweep's values are finite and strictly
/// increasing, so "ordered by value" and "in list order" are the same (validate_experiment).
#pragma once

#include <string_view>
#include <vector>

namespace ctopt::spacecraft {

/// The parameter a sweep varies (see header).
enum class SweepParameter { kDuration, kPriorError, kNoiseFactor, kThrusterFactor, kSensorPeriod, kKnotSpacing };

/// How a parameter is named and labelled.
struct SweepParameterInfo {
  std::string_view name;    ///< JSON "parameter"."name", e.g. "noise_factor"
  std::string_view label;   ///< axis label with unit, e.g. "observation time T [h]"
  std::string_view unit;    ///< "h", "deg", "s", or "" for a dimensionless factor
  std::string_view flag;    ///< the command-line flag setting the parameter, e.g. "--noise-factor"
  std::string_view column;  ///< short column title of the results table, e.g. "T h"
};

/// The names, label, unit and flag of `parameter`.
const SweepParameterInfo& sweep_parameter_info(SweepParameter parameter);

/// Every parameter, in the order of the enum.
const std::vector<SweepParameter>& sweep_parameters();

/// The open parameter of an experiment and its values (see header).
struct Sweep {
  SweepParameter parameter = SweepParameter::kNoiseFactor;  ///< what is varied
  std::vector<double> values;  ///< in the flag's unit, finite, strictly increasing
  bool log_scale = false;      ///< the figure's abscissa is logarithmic (for plots only)
};

/// `points` of `values` evenly spread over their L indices: the values at round(i (L − 1) /
/// (points − 1)), i = 0 … points − 1 (halves rounded up; the first and the last are kept). Throws
/// ctopt::InvalidArgument naming the numbers unless 2 <= points <= L.
std::vector<double> thin_values(const std::vector<double>& values, int points);

/// The sweep reduced to `points` values evenly spread over its list: the values at the indices
/// round(i (L − 1) / (points − 1)), i = 0 … points − 1, of the L values (the first and the last
/// are always kept; points = L keeps all). Throws ctopt::InvalidArgument naming `--sweep-points`,
/// the number and the valid range 2 … L for points < 2 or points > L.
Sweep thin_sweep(const Sweep& sweep, int points);

}  // namespace ctopt::spacecraft
