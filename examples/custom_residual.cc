// examples/custom_residual.cc — a new residual written as an expression, turned into residual
// blocks and solved: calibrate a star tracker's mounting rotation together with the attitude.
//
// The problem. A spacecraft carries a star tracker and a gyro. The star tracker measures the
// attitude of ITS OWN frame S, q̃_SI = q_SB q_BI(t) (+ noise), where the mounting rotation q_SB is
// not known; the gyro measures the body angular velocity ϖ = ω_b(t) + b + noise with an unknown
// constant bias b. Unknowns: the attitude spline q_BI(t) (S3, order 4), the constant rotation q_SB
// (one S3 design variable) and b (one R³ design variable). Errors, as expressions:
//
//   star tracker   e_st = 2 log(q̃_SI (q_SB q(t))⁻¹)   rotation vector of the left-chart error, rad
//   gyro           e_g  = ϖ − ω_b(t) − b              rad/s (ω_b of Eq. 36)
//
// The mounting is observable because the gyro sees the rotation in the body frame and the star
// tracker sees it in the sensor frame: with a rotation axis that changes over time, only one q_SB
// maps one onto the other (the hand–eye calibration problem).
//
// Conventions (docs/CONVENTIONS.md): q_BI maps inertial to body coordinates, [x, y, z, w]; group
// design variables are updated in the left chart q ← exp(δ) q; S3::exp(φ) rotates by 2|φ|, so the
// rotation vector of a quaternion error x is 2 log(x). Units: s, rad, rad/s.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <iostream>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include <ctopt/expr.hpp>
#include <ctopt/expr/residual.hpp>
#include <ctopt/expr/spline.hpp>
#include <ctopt/lie/s3.hpp>
#include <ctopt/solver/solver.hpp>
#include <ctopt/spline/fit.hpp>
#include <ctopt/spline/lie_spline.hpp>

using ctopt::S3;
namespace expr = ctopt::expr;

namespace {

// The true motion (the same as in fit_quaternion_spline.cc): R_IB(t) = Rz(0.3 t) Rx(0.4 sin 0.5 t),
// q_BI with C(q_BI) = R_IBᵀ, ω_b = Rx(φ)ᵀ ψ̇ e_z + φ̇ e_x.
S3 true_attitude(double t) {
  const Eigen::Matrix3d R_IB = Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                               Eigen::AngleAxisd(0.4 * std::sin(0.5 * t), Eigen::Vector3d::UnitX()).toRotationMatrix();
  return S3::from_rotation_matrix(R_IB.transpose());
}
Eigen::Vector3d true_omega_body(double t) {
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(0.4 * std::sin(0.5 * t), Eigen::Vector3d::UnitX()).toRotationMatrix();
  return Rx.transpose() * (0.3 * Eigen::Vector3d::UnitZ()) + 0.2 * std::cos(0.5 * t) * Eigen::Vector3d::UnitX();
}

// The rotation vector (rad) of a sensor error: S3::exp rotates by twice its argument's norm.
Eigen::Vector3d rotation_vector_noise(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return Eigen::Vector3d(n(rng), n(rng), n(rng));
}

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace

int main() {
  // 1. Simulate 60 s: star tracker at 1 Hz (20 arcsec ≈ 1e-4 rad per axis), gyro at 10 Hz
  //    (1e-4 rad/s per axis). The true mounting is 20° about (1, 1, 0)/√2, the true bias (0.01, −0.005, 0.002)
  //    rad/s.
  const double t_end = 60.0, sigma_st = 1e-4, sigma_g = 1e-4;
  const S3 true_mount = S3::exp(0.5 * (20.0 * std::numbers::pi / 180.0) * Eigen::Vector3d(1, 1, 0).normalized());
  const Eigen::Vector3d true_bias(0.01, -0.005, 0.002);
  std::mt19937 rng(7);
  struct StarReading { double t; S3 q_SI; };
  struct GyroReading { double t; Eigen::Vector3d rate; };
  std::vector<StarReading> stars;
  std::vector<GyroReading> gyro;
  for (int k = 0; k <= 60; ++k) {
    const double t = k;
    stars.push_back({t, S3::exp(0.5 * rotation_vector_noise(rng, sigma_st)) * true_mount * true_attitude(t)});
  }
  for (int k = 0; k <= 600; ++k) {
    const double t = 0.1 * k;
    gyro.push_back({t, true_omega_body(t) + true_bias + rotation_vector_noise(rng, sigma_g)});
  }
  std::printf("input: %zu star-tracker readings (sigma %.0e rad), %zu gyro readings (sigma %.0e rad/s) over %g s\n",
              stars.size(), sigma_st, gyro.size(), sigma_g, t_end);
  std::printf("truth: mounting %.3f deg from identity, bias [%+.4f %+.4f %+.4f] rad/s\n",
              deg(true_mount.rotation_angle()), true_bias.x(), true_bias.y(), true_bias.z());

  // 2. The design variables live in memory we own; the expressions and the solver read and update
  //    it in place. Spline: order 4, knots every 0.5 s, K control vertices of 4 doubles each (at 1 s
  //    the spline could not follow this motion to the star tracker's 1e-4 rad: the final cost would
  //    be 4× its expected value of about half the number of residuals).
  const ctopt::KnotSequence knots = ctopt::KnotSequence::uniform(0.0, t_end, 0.5, 4);
  const int K = knots.num_control_vertices();
  std::vector<double> q_data(4 * static_cast<std::size_t>(K));
  Eigen::Vector4d mount_data = S3::identity().coeffs();  // initial guess: no mounting rotation
  Eigen::Vector3d bias_data = Eigen::Vector3d::Zero();   // initial guess: no bias

  // 3. Initial attitude: with the mounting guess (identity), q_BI ≈ q̃_SI; fit a spline through the
  //    star-tracker readings (ctopt/spline/fit.hpp) and copy its vertices into q_data.
  std::vector<double> fit_times;
  std::vector<S3> fit_samples;
  for (const StarReading& r : stars) {
    fit_times.push_back(r.t);
    fit_samples.push_back(S3::from_coeffs(mount_data).inverse() * r.q_SI);
  }
  const std::vector<S3> initial = ctopt::fit_control_vertices<S3>(knots, fit_times, fit_samples);
  for (int k = 0; k < K; ++k) Eigen::Vector4d::Map(q_data.data() + 4 * k) = initial[k].coeffs();

  // 4. Expression leaves over that memory: the spline (its vertices are the design variables), the
  //    mounting (a group variable, left chart) and the bias (a vector variable).
  const expr::GroupSplineVariables<S3, 4> q(knots, q_data.data(), "q_BI");
  const auto q_SB = expr::group_variable<S3>(mount_data, "q_SB");
  const auto b = expr::vector_variable<3>(bias_data, "b");

  // 5. The residual blocks. make_residual_block(error, S) takes the error expression and the square
  //    root of its information matrix S = 1/σ; the registry adds each distinct memory block (every
  //    spline vertex, q_SB, b) to the Problem once, with its chart, and then the residual block.
  ctopt::Problem problem;
  expr::ParameterBlockRegistry registry;
  const Eigen::MatrixXd S_st = Eigen::Matrix3d::Identity() / sigma_st;
  const Eigen::MatrixXd S_g = Eigen::Matrix3d::Identity() / sigma_g;
  const ctopt::LieSpline<S3, 4> initial_spline(knots, initial);
  for (const StarReading& r : stars) {
    // log is smooth away from q = −1 only: take the reading with the sign of the prediction at the
    // initial point (q and −q are the same rotation); the solver then moves q continuously.
    S3 measured = r.q_SI;
    const S3 predicted = S3::from_coeffs(mount_data) * initial_spline.value(r.t);
    if (measured.coeffs().dot(predicted.coeffs()) < 0.0) measured = S3::from_coeffs(-measured.coeffs());
    // e_st = 2 log(q̃_SI (q_SB q(t))⁻¹): a constant, a group variable and a spline leaf composed.
    auto e_st = 2.0 * expr::log(expr::constant(measured, "q_SI~") * expr::inverse(q_SB * q.value(r.t)));
    const expr::ResidualBlock block = expr::make_residual_block(e_st, S_st);
    if (r.t == 0.0) std::printf("star-tracker error at t = 0:  %s\n", block.description().c_str());
    registry.add(problem, block);
  }
  for (const GyroReading& r : gyro) {
    // e_g = ϖ − ω_b(t) − b: a plain vector minus two vector expressions.
    const expr::ResidualBlock block = expr::make_residual_block(r.rate - q.angular_velocity_body(r.t) - b, S_g);
    if (r.t == 0.0) std::printf("gyro error at t = 0:          %s\n", block.description().c_str());
    registry.add(problem, block);
  }
  std::printf("problem: %d parameter blocks (%d spline vertices, q_SB, b), %d residual blocks\n",
              problem.num_parameter_blocks(), K, problem.num_residual_blocks());

  // 6. Solve (Levenberg–Marquardt by default) and print the solver's report.
  ctopt::SolverOptions options;
  options.max_iterations = 30;
  const ctopt::Summary summary = ctopt::solve(problem, options);
  std::cout << "\n" << summary.full_report() << "\n";

  // 7. Compare with the truth: the mounting, the bias, and the attitude over the whole interval.
  const S3 mount = S3::project(mount_data);
  const double mount_error = ctopt::rotation_angle_between(mount, true_mount);
  const double bias_error = (bias_data - true_bias).norm();
  std::vector<S3> vertices;
  for (int k = 0; k < K; ++k) vertices.push_back(S3::project(Eigen::Vector4d::Map(q_data.data() + 4 * k)));
  const ctopt::LieSpline<S3, 4> attitude(knots, vertices);
  double max_attitude_error = 0.0;
  for (double t = 0.0; t <= t_end; t += 0.1)
    max_attitude_error =
        std::max(max_attitude_error, ctopt::rotation_angle_between(attitude.value(t), true_attitude(t)));
  std::printf("mounting: estimated %.4f deg from identity, error %.5f deg\n", deg(mount.rotation_angle()),
              deg(mount_error));
  std::printf("bias:     estimated [%+.5f %+.5f %+.5f] rad/s, error %.2e rad/s\n", bias_data.x(), bias_data.y(),
              bias_data.z(), bias_error);
  std::printf("attitude: max error over [0, %g] s %.5f deg\n", t_end, deg(max_attitude_error));

  // The check: converged from a guess 20° off, mounting within 0.03° and attitude within 0.05°, bias
  // within 1e-4 rad/s. (The mounting is calibrated through the gyro's view of the rotation axis, so
  // it comes out a few star-tracker σ off, not better than one reading; the attitude error includes
  // it, since q_BI = q_SB⁻¹ q_SI.)
  const bool ok = summary.converged() && deg(mount_error) < 0.03 && deg(max_attitude_error) < 0.05 && bias_error < 1e-4;
  std::printf("%s\n", ok ? "OK" : "FAILED");
  return ok ? 0 : 1;
}
