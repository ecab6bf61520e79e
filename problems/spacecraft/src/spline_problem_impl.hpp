// The definitions of SplineAttitudeProblem<O> (ctopt/spacecraft/spline_problem.hpp), included by the
// translation units that instantiate it for groups of orders (src/spline_problem_o*.cc).
#pragma once

#include <cmath>
#include <memory>
#include <string>

#include "ctopt/attitude/weights.hpp"
#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/solver/loss_function.hpp"
#include "ctopt/spacecraft/residuals.hpp"
#include "ctopt/spacecraft/spline_problem.hpp"
#include "ctopt/spline/basis.hpp"
#include "ctopt/spline/fit.hpp"

namespace ctopt::spacecraft {

namespace detail {

/// Validates the grid and returns the uniform knots of order O over [0, t_end].
KnotSequence spline_problem_knots(const SplineGrid& grid, int order);
/// The robust loss of the measurement residuals (settings.loss at settings.loss_scale), nullptr for
/// RobustLoss::kNone (ctopt/spacecraft/robust_loss.hpp).
std::shared_ptr<const LossFunction> measurement_loss(const EstimatorSettings& settings);
/// Fills every gap of the initialization sequence longer than 1.5 × max(knot spacing, sensor period)
/// with attitudes interpolated along the geodesic at the knot spacing, so that the rough fit sees
/// every control vertex even where readings are missing (for sorted `times`). Clean data, a reading
/// every sensor period, has no such gap and is left exactly as it is.
void fill_initialization_gaps(std::vector<double>& times, std::vector<S3>& attitudes, double knot_spacing,
                              double sensor_period);
/// The number of Simpson nodes for an integral over a spline with `num_knots` knots: 2 I + 1.
int simpson_nodes(int num_knots);
/// True if reading time t lies in [0, t_end] (with 1e-9 s of round-off at the end).
inline bool in_interval(double t, double t_end) { return t >= 0.0 && t <= t_end + 1e-9; }
/// Lazy names "<kind> reading at t = 12.5 s" (ctopt/solver/residual_block_name.hpp): a problem of
/// millions of readings formats a name only for a message.
inline std::shared_ptr<const ResidualBlockNamer> reading_namer(const std::string& kind) {
  return std::make_shared<const ReadingTimeNamer>(kind + " reading at t = ", " s");
}

}  // namespace detail

template <int O>
SplineAttitudeProblem<O>::SplineAttitudeProblem(const SensorReadings& readings, const EstimatorSettings& settings,
                                                SplineGrid grid, std::span<const double> init_times,
                                                std::span<const S3> init_attitudes)
    : knots_((validate_spline_problem(readings, settings, grid), detail::spline_problem_knots(grid, O))),
      gyro_based_(settings.sensors.gyro),
      gyro_term_(grid.gyro_term),
      t_end_(grid.t_end),
      q_(knots_, std::vector<S3>(static_cast<std::size_t>(knots_.num_control_vertices()), S3::identity()), "q"),
      b_(knots_, settings.prior_bias_mean, "b") {
  // Rough fit of the attitude sequence (Section III.G); the bias starts at its prior mean (above).
  FitOptions fit;
  fit.acceleration_penalty = settings.accel_penalty;
  if (init_times.size() != init_attitudes.size()) {
    throw InvalidArgument("SplineAttitudeProblem: " + std::to_string(init_times.size()) + " initialization times but " +
                          std::to_string(init_attitudes.size()) + " attitudes, expected one attitude per time");
  }
  std::vector<double> times;  // the samples inside the spline's valid range
  std::vector<S3> attitudes;
  for (std::size_t k = 0; k < init_times.size(); ++k) {
    if (knots_.contains(init_times[k])) {
      times.push_back(init_times[k]);
      attitudes.push_back(init_attitudes[k]);
    }
  }
  // Hold the first and last attitude out to the ends of the valid range (linear splines start half a
  // spacing before the first reading; see the header), so that every vertex has samples.
  if (!times.empty() && times.front() > knots_.t_min()) {
    times.insert(times.begin(), knots_.t_min());
    attitudes.insert(attitudes.begin(), attitudes.front());
  }
  if (!times.empty() && times.back() < knots_.t_max()) {
    times.push_back(knots_.t_max());
    attitudes.push_back(attitudes.back());
  }
  detail::fill_initialization_gaps(times, attitudes, grid.knot_spacing, readings.sensor_period);
  q_.set(fit_control_vertices<S3>(knots_, times, attitudes, fit));
  // The increments log(q_{k−1}⁻¹ q_k) and their Jacobian factors once per solver evaluation pass,
  // shared by every reading and quadrature node of the segments around them.
  if (settings.cache_segments) q_.cache_segments(problem_);
  add_terms(readings, settings);
}

template <int O>
void SplineAttitudeProblem<O>::add_terms(const SensorReadings& readings, const EstimatorSettings& settings) {
  using expr::make_residual_block;
  const EstimatorSettings& s = settings;
  const std::shared_ptr<const LossFunction> loss = detail::measurement_loss(s);  // null: least squares
  // J_y: bearing sensors (Eq. 44, 45).
  const auto add_bearings = [&](const std::vector<BearingReading>& list, double sigma, const char* kind) {
    const Eigen::MatrixXd S = attitude::isotropic_sqrt_information(3, sigma);
    const std::shared_ptr<const ResidualBlockNamer> names = detail::reading_namer(kind);
    for (const BearingReading& r : list) {
      if (!detail::in_interval(r.t, t_end_)) continue;
      add_block(make_residual_block(bearing_error(q_, r), S, loss), ResidualBlockName::at_time(names, r.t));
      ++terms_.bearing;
    }
  };
  if (s.sensors.sun) add_bearings(readings.sun, s.noise.sun, "sun");
  if (s.sensors.tam) add_bearings(readings.tam, s.noise.tam, "TAM");

  // Prior on the attitude at t = 0, with the sign of μ_A matching the initial q(0).
  const S3 q0 = attitude().value(0.0);
  S3 mean = s.prior_attitude_mean;
  if ((q0 * mean.inverse()).w() < 0.0) mean = S3::from_coeffs(-mean.coeffs());
  add_block(make_residual_block(attitude_prior_error(q_, 0.0, mean),
                                attitude::isotropic_sqrt_information(3, s.prior_attitude_sigma)),
            "attitude prior at t = 0 s");
  ++terms_.priors;

  const int nodes = detail::simpson_nodes(knots_.num_knots());
  if (gyro_based_) {
    const Eigen::MatrixXd Sg = attitude::isotropic_sqrt_information(3, s.noise.gyro_rate);
    if (gyro_term_ == GyroTerm::kVandersteenStep) {
      // J_step: one discrete kinematic step per pair of consecutive readings, R = σ_g² 1 (see header).
      // Only linear splines have this form (spline_problem_knots rejects other orders), so only
      // SplineAttitudeProblem<2> instantiates it.
      if constexpr (O == 2) {
        const std::vector<GyroReading>& g = readings.gyro;
        for (std::size_t k = 0; k + 1 < g.size(); ++k) {
          if (!detail::in_interval(g[k].t, t_end_) || !detail::in_interval(g[k + 1].t, t_end_)) continue;
          add_block(make_residual_block(vandersteen_step_error(q_, b_, g[k], g[k + 1]), Sg, loss),
                    "gyro step from t = " + format_double(g[k].t) + " s to t = " + format_double(g[k + 1].t) + " s");
          ++terms_.gyro_steps;
        }
      }
    } else {
      // J_ω (Eq. 47, 48).
      const std::shared_ptr<const ResidualBlockNamer> names = detail::reading_namer("gyro");
      for (const GyroReading& r : readings.gyro) {
        if (!detail::in_interval(r.t, t_end_)) continue;
        add_block(make_residual_block(gyro_error(q_, b_, r), Sg, loss), ResidualBlockName::at_time(names, r.t));
        ++terms_.gyro;
      }
    }
    // J_b = ½ ∫ ḃᵀ Q_b⁻¹ ḃ dt (Eq. 49, 50).
    const auto node_names = std::make_shared<const expr::QuadratureNodeNamer>("bias random-walk", 0.0, t_end_, nodes);
    for (const expr::ResidualBlock& block : expr::integral_residual_blocks(
             [this](double t) { return bias_rate_error(b_, t); }, 0.0, t_end_, nodes, expr::QuadratureRule::kSimpson,
             attitude::isotropic_sqrt_information(3, s.noise.gyro_bias_walk))) {
      add_block(block, ResidualBlockName::lazy(node_names, terms_.bias_rate));
      ++terms_.bias_rate;
    }
    // Prior on the bias at t = 0.
    add_block(make_residual_block(bias_prior_error(b_, 0.0, s.prior_bias_mean),
                                  attitude::isotropic_sqrt_information(3, s.prior_bias_sigma)),
              "bias prior at t = 0 s");
    ++terms_.priors;
  } else {
    // J_d = ½ ∫ e_dᵀ Q_d⁻¹ e_d dt (Eq. 54, 55).
    const SpacecraftModel& model = s.model;
    const auto node_names = std::make_shared<const expr::QuadratureNodeNamer>("dynamics", 0.0, t_end_, nodes);
    for (const expr::ResidualBlock& block : expr::integral_residual_blocks(
             [this, &model](double t) { return dynamics_error(q_, model, t); }, 0.0, t_end_, nodes,
             expr::QuadratureRule::kSimpson, attitude::isotropic_sqrt_information(3, model.torque_noise_density))) {
      add_block(block, ResidualBlockName::lazy(node_names, terms_.dynamics));
      ++terms_.dynamics;
    }
  }
}

template <int O>
Summary SplineAttitudeProblem<O>::solve(const SolverOptions& options) {
  return ctopt::solve(problem_, options);
}

template <int O>
LieSpline<S3, O> SplineAttitudeProblem<O>::attitude() const {
  // The left-chart updates keep |q| = 1 up to round-off; to_spline projects that round-off away.
  return q_.to_spline();
}

template <int O>
Eigen::Vector3d SplineAttitudeProblem<O>::bias(double t) const {
  if (!gyro_based_) return Eigen::Vector3d::Zero();
  return b_.evaluate(t);
}

}  // namespace ctopt::spacecraft
