// The definitions of WindowProblem<O> (src/window_problem.hpp), included by the translation units
// that instantiate one order each (src/problem_o*.cc).
#pragma once

#include <cmath>
#include <memory>
#include <string>

#include "ctopt/core/format.hpp"
#include "ctopt/expr/integral.hpp"
#include "ctopt/imu/residuals.hpp"
#include "ctopt/solver/loss_function.hpp"
#include "ctopt/spline/basis.hpp"
#include "ctopt/spline/fit.hpp"
#include "ctopt/spline/lie_spline.hpp"
#include "window_problem.hpp"

namespace ctopt::imu::detail {

/// 1/σ · 1 (n × n) as a square-root information matrix.
inline Eigen::MatrixXd isotropic_sqrt_information(int n, double sigma) {
  return Eigen::MatrixXd::Identity(n, n) / sigma;
}


template <int O>
WindowProblem<O>::WindowProblem(const WindowInput& in, const ImuSettings& s)
    : in_(in),
      s_(s),
      q_knots_(KnotSequence::uniform(in.samples.front().t, in.samples.back().t, s.knot_spacing, O)),
      b_knots_(KnotSequence::uniform(in.samples.front().t, in.samples.back().t, s.bias_knot_spacing, O)),
      q_data_(static_cast<std::size_t>(4 * q_knots_.num_control_vertices())),
      b_data_(static_cast<std::size_t>(3 * b_knots_.num_control_vertices())),
      dip_(in.initial_dip),
      q_(q_knots_, q_data_.data(), "q"),
      b_(b_knots_, b_data_.data(), "b") {
  using expr::make_residual_block;
  const std::span<const ImuSample> samples = in.samples;
  const double t0 = samples.front().t, t1 = samples.back().t;

  // Initial vertices: the fit of the initial attitude sequence (Section III.G, sign association
  // included), held constant out to t_max; the bias vertices at the initial bias.
  std::vector<double> times;
  std::vector<S3> attitudes;
  times.reserve(samples.size() + 1);
  attitudes.reserve(samples.size() + 1);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    times.push_back(samples[k].t);
    attitudes.push_back(in.initial_attitude[k]);
  }
  if (q_knots_.t_max() > t1) {
    times.push_back(q_knots_.t_max());
    attitudes.push_back(attitudes.back());
  }
  const std::vector<S3> vertices = fit_control_vertices<S3>(q_knots_, times, attitudes, FitOptions{});
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    Eigen::Map<Eigen::Vector4d>(q_data_.data() + 4 * k) = vertices[k].coeffs();
  }
  for (int k = 0; k < b_knots_.num_control_vertices(); ++k) {
    Eigen::Map<Eigen::Vector3d>(b_data_.data() + 3 * k) = in.initial_bias;
  }

  // The attitude spline's vertex increments once per evaluation pass (ctopt/spline/segment_cache.hpp).
  q_.cache_segments(problem_);

  // J_ω (Eq. 47, 48) at every sample.
  const Eigen::MatrixXd Sg = isotropic_sqrt_information(3, in.gyro_sigma);
  const auto gyro_names = std::make_shared<const ReadingTimeNamer>("gyro reading at t = ", " s");
  for (const ImuSample& x : samples) {
    registry_.add(problem_, make_residual_block(gyro_error(q_, b_, x.t, x.gyro), Sg),
                  ResidualBlockName::at_time(gyro_names, x.t));
  }

  // J_a and J_m (Eq. 44 form) at the bearing samples, robust.
  const auto accel_loss = make_robust_loss(s.loss, s.accel_loss_scale);
  const auto mag_loss = make_robust_loss(s.loss, s.mag_loss_scale);
  const Eigen::MatrixXd Sm = isotropic_sqrt_information(3, s.mag_noise);
  const auto accel_names = std::make_shared<const ReadingTimeNamer>("accelerometer reading at t = ", " s");
  const auto mag_names = std::make_shared<const ReadingTimeNamer>("magnetometer reading at t = ", " s");
  for (std::size_t k = 0; k < samples.size(); ++k) {
    if ((in.first_index + k) % static_cast<std::size_t>(in.bearing_step) != 0) continue;
    const ImuSample& x = samples[k];
    const double a_norm = x.accel.norm();
    if (a_norm > 0.0) {
      registry_.add(problem_, make_residual_block(accel_error(q_, x.t, Eigen::Vector3d(x.accel / a_norm)),
                                                  isotropic_sqrt_information(3, accel_sigma(s, a_norm, in.gravity)),
                                                  accel_loss),
                    ResidualBlockName::at_time(accel_names, x.t));
      ++accel_blocks_;
    }
    const double m_norm = x.mag.norm();
    if (s.use_magnetometer && m_norm > 0.0) {
      registry_.add(problem_, make_residual_block(mag_error(q_, &dip_, x.t, Eigen::Vector3d(x.mag / m_norm)), Sm,
                                                  mag_loss),
                    ResidualBlockName::at_time(mag_names, x.t));
      ++mag_blocks_;
    }
  }

  // J_b = ½ ∫ ḃᵀ ḃ / σ_u² dt (Eq. 49, 50), Simpson with 2 I + 1 nodes.
  const int nodes = 2 * b_knots_.num_knots() + 1;
  const int first_bias_node = problem_.num_residual_blocks();
  const auto node_names = std::make_shared<const expr::QuadratureNodeNamer>("bias random-walk", t0, t1, nodes);
  for (const expr::ResidualBlock& block : expr::integral_residual_blocks(
           [this](double t) { return bias_rate_error(b_, t); }, t0, t1, nodes, expr::QuadratureRule::kSimpson,
           isotropic_sqrt_information(3, s.gyro_bias_walk))) {
    registry_.add(problem_, block, ResidualBlockName::lazy(node_names, problem_.num_residual_blocks() - first_bias_node));
  }

  // Priors at t0 (the sign of μ_A matching the initial q(t0): log is smooth there).
  const LieSpline<S3, O> initial(q_knots_, vertices);
  S3 mean = in.prior_attitude;
  if ((initial.value(t0) * mean.inverse()).w() < 0.0) mean = S3::from_coeffs(-mean.coeffs());
  registry_.add(problem_, make_residual_block(attitude_prior_error(q_, t0, mean),
                                              isotropic_sqrt_information(3, in.prior_attitude_sigma)),
                "attitude prior at t = " + format_double(t0) + " s");
  registry_.add(problem_, make_residual_block(bias_prior_error(b_, t0, in.prior_bias),
                                              isotropic_sqrt_information(3, in.prior_bias_sigma)),
                "bias prior at t = " + format_double(t0) + " s");
  if (s.use_magnetometer && in.dip_prior && mag_blocks_ > 0) {
    registry_.add(problem_, make_residual_block(dip_prior_error(&dip_, in.initial_dip),
                                                isotropic_sqrt_information(1, in.prior_dip_sigma)),
                  "dip-angle prior");
  }
}

template <int O>
WindowSolution WindowProblem<O>::solve(const SolverOptions& options) {
  const Summary summary = ctopt::solve(problem_, options);
  WindowSolution out;
  out.iterations = summary.iterations;
  out.converged = summary.converged();
  out.accel_blocks = accel_blocks_;
  out.mag_blocks = mag_blocks_;
  out.dip = s_.use_magnetometer ? dip_ : 0.0;
  std::vector<S3> vertices;
  vertices.reserve(static_cast<std::size_t>(q_knots_.num_control_vertices()));
  for (int k = 0; k < q_knots_.num_control_vertices(); ++k) {
    vertices.push_back(S3::project(Eigen::Map<const Eigen::Vector4d>(q_data_.data() + 4 * k)));
  }
  const LieSpline<S3, O> q(q_knots_, std::move(vertices));
  out.attitude.reserve(in_.samples.size());
  out.bias.reserve(in_.samples.size());
  for (const ImuSample& x : in_.samples) {
    out.attitude.push_back(q.value(x.t));
    const BasisValues<O> basis = basis_values<O>(b_knots_, x.t);
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    for (int j = 0; j < O; ++j) {
      b += basis.b(j, 0) * Eigen::Map<const Eigen::Vector3d>(b_data_.data() + 3 * (basis.first_vertex + j));
    }
    out.bias.push_back(b);
  }
  return out;
}

template <int O>
WindowSolution solve_window_order(const WindowInput& input, const ImuSettings& settings) {
  SolverOptions options;
  options.max_iterations = settings.max_iterations;
  options.num_threads = settings.threads;
  options.function_tolerance = 1e-6;
  options.parameter_tolerance = 1e-8;
  WindowProblem<O> problem(input, settings);
  return problem.solve(options);
}

}  // namespace ctopt::imu::detail
