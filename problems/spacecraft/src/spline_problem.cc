// The order-independent parts of SplineAttitudeProblem (ctopt/spacecraft/spline_problem.hpp).
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "spline_problem_impl.hpp"

namespace ctopt::spacecraft::detail {

namespace {
void check_positive(double value, const char* name) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    throw InvalidArgument(std::string("SplineAttitudeProblem: ") + name + " = " + format_double(value) +
                          ", expected a finite value > 0");
  }
}
bool any_reading_in(const auto& list, double t_end) {
  for (const auto& r : list)
    if (in_interval(r.t, t_end)) return true;
  return false;
}
/// GyroTerm::kVandersteenStep: the gyro is used and gives at least one step of positive length.
void check_vandersteen_steps(const SensorReadings& readings, const EstimatorSettings& s, double t_end) {
  if (!s.sensors.gyro) {
    throw InvalidArgument(
        "SplineAttitudeProblem: the Vandersteen step form (splVan) needs the gyroscope, but gyro is not among "
        "the sensors");
  }
  const std::vector<GyroReading>& g = readings.gyro;
  int in = 0;
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (!in_interval(g[k].t, t_end)) continue;
    ++in;
    if (k + 1 < g.size() && in_interval(g[k + 1].t, t_end) && !(g[k + 1].t > g[k].t)) {
      throw InvalidArgument("SplineAttitudeProblem: gyro readings " + std::to_string(k) + " and " +
                            std::to_string(k + 1) + " at t = " + format_double(g[k].t) + " s and " +
                            format_double(g[k + 1].t) +
                            " s, expected increasing times (the Vandersteen step needs a positive length)");
    }
  }
  if (in < 2) {
    throw InvalidArgument("SplineAttitudeProblem: " + std::to_string(in) + " gyro reading(s) in [0, " +
                          format_double(t_end) + "] s, expected at least two for a Vandersteen step");
  }
}
}  // namespace

KnotSequence spline_problem_knots(const SplineGrid& grid, int order) {
  check_positive(grid.t_end, "t_end");
  check_positive(grid.knot_spacing, "knot spacing");
  if (grid.knot_spacing > grid.t_end) {
    throw InvalidArgument("SplineAttitudeProblem: knot spacing " + format_double(grid.knot_spacing) +
                          " s is longer than the estimation interval [0, " + format_double(grid.t_end) +
                          "] s, expected a spacing <= " + format_double(grid.t_end) + " s");
  }
  if (grid.gyro_term == GyroTerm::kVandersteenStep && order != 2) {
    throw InvalidArgument("SplineAttitudeProblem: the Vandersteen step form (splVan) is a linear spline, got order " +
                          std::to_string(order) + ", expected order 2");
  }
  // Linear splines: knots half a spacing before the readings (see spline_problem.hpp); splVan's
  // knots at the readings.
  const double t_begin = order == 2 && grid.gyro_term == GyroTerm::kRate ? -0.5 * grid.knot_spacing : 0.0;
  return KnotSequence::uniform(t_begin, grid.t_end, grid.knot_spacing, order);
}

}  // namespace ctopt::spacecraft::detail

namespace ctopt::spacecraft {

void validate_spline_problem(const SensorReadings& readings, const EstimatorSettings& s, SplineGrid grid) {
  (void)detail::spline_problem_knots(grid, 2);  // t_end and spacing (the order does not matter)
  const double t_end = grid.t_end;
  using detail::any_reading_in;
  using detail::check_positive;
  if (s.sensors.num_bearing() == 0) {
    throw InvalidArgument(
        "SplineAttitudeProblem: no bearing sensor, expected sun or tam among the sensors (the gyro alone "
        "cannot observe the attitude)");
  }
  const auto need = [&](bool used, bool present, const char* name) {
    if (used && !present) {
      throw InvalidArgument(std::string("SplineAttitudeProblem: sensor ") + name + " is used but has no reading in [0, " +
                            format_double(t_end) + "] s");
    }
  };
  need(s.sensors.gyro, any_reading_in(readings.gyro, t_end), "gyro");
  need(s.sensors.sun, any_reading_in(readings.sun, t_end), "sun");
  need(s.sensors.tam, any_reading_in(readings.tam, t_end), "tam");
  if (grid.gyro_term == GyroTerm::kVandersteenStep) detail::check_vandersteen_steps(readings, s, t_end);
  if (s.sensors.gyro) {
    check_positive(s.noise.gyro_rate, "noise.gyro_rate");
    check_positive(s.noise.gyro_bias_walk, "noise.gyro_bias_walk");
    check_positive(s.prior_bias_sigma, "prior_bias_sigma");
  } else {
    check_positive(s.model.torque_noise_density, "model.torque_noise_density");
  }
  if (s.sensors.sun) check_positive(s.noise.sun, "noise.sun");
  if (s.sensors.tam) check_positive(s.noise.tam, "noise.tam");
  check_positive(s.prior_attitude_sigma, "prior_attitude_sigma");
  if (!std::isfinite(s.accel_penalty) || s.accel_penalty < 0.0) {
    throw InvalidArgument("SplineAttitudeProblem: accel_penalty = " + format_double(s.accel_penalty) +
                          ", expected a finite value >= 0");
  }
}

}  // namespace ctopt::spacecraft

namespace ctopt::spacecraft::detail {

int simpson_nodes(int num_knots) { return 2 * num_knots + 1; }

void fill_initialization_gaps(std::vector<double>& times, std::vector<S3>& attitudes, double knot_spacing,
                              double sensor_period) {
  const double longest = 1.5 * std::max(knot_spacing, sensor_period);  // NaN period: the knot spacing
  std::vector<double> t_out;
  std::vector<S3> q_out;
  for (std::size_t k = 0; k < times.size(); ++k) {
    if (k > 0 && times[k] - times[k - 1] > longest) {
      if (t_out.empty()) {
        t_out.assign(times.begin(), times.begin() + static_cast<std::ptrdiff_t>(k));
        q_out.assign(attitudes.begin(), attitudes.begin() + static_cast<std::ptrdiff_t>(k));
      }
      const double t0 = times[k - 1], gap = times[k] - t0;
      S3 d = attitudes[k] * attitudes[k - 1].inverse();  // left chart: q(u) = exp(u log d) q0
      if (d.w() < 0.0) d = S3::from_coeffs(-d.coeffs());
      const Eigen::Vector3d step = d.log();
      const int n = static_cast<int>(std::ceil(gap / knot_spacing));
      for (int i = 1; i < n; ++i) {
        const double u = static_cast<double>(i) / n;
        t_out.push_back(t0 + u * gap);
        q_out.push_back(S3::exp(u * step) * attitudes[k - 1]);
      }
    }
    if (!t_out.empty()) {
      t_out.push_back(times[k]);
      q_out.push_back(attitudes[k]);
    }
  }
  if (t_out.empty()) return;
  times = std::move(t_out);
  attitudes = std::move(q_out);
}

std::shared_ptr<const LossFunction> measurement_loss(const EstimatorSettings& settings) {
  return make_robust_loss(settings.loss, settings.loss_scale);
}

}  // namespace ctopt::spacecraft::detail
