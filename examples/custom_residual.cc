// examples/custom_residual.cc — a new residual written as an expression, turned into residual
// blocks and solved: calibrate a star tracker's mounting rotation together with the attitude.
//
// The problem. A spacecraft carries a star tracker and a gyro. The star tracker measures the
// attitude of ITS OWN frame S, q̃_SI = q_SB q_BI(t) (+ noise), where the mounting rotation q_SB is
// not known; the gyro measures ϖ = ω_b(t) + b + noise with an unknown constant bias b. Unknowns:
// the attitude spline q_BI(t) (S3, order 4), the constant rotation q_SB and b. Errors:
//
//   star tracker   e_st = 2 log(q̃_SI (q_SB q(t))⁻¹)   rotation vector of the left-chart error, rad
//   gyro           e_g  = ϖ − ω_b(t) − b              rad/s (ω_b of Eq. 36)
//
// The mounting is observable because the gyro sees the rotation in the body frame and the star
// tracker in the sensor frame: with a rotation axis that changes over time, only one q_SB maps one
// onto the other (the hand–eye calibration problem). Conventions: docs/CONVENTIONS.md (q_BI maps
// inertial to body coordinates, [x, y, z, w], left chart q ← exp(δ) q). Units: s, rad, rad/s.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include <ctopt/expr.hpp>
#include <ctopt/expr/parameter.hpp>
#include <ctopt/expr/residual.hpp>
#include <ctopt/expr/rotation_error.hpp>
#include <ctopt/expr/spline_parameters.hpp>
#include <ctopt/lie/s3.hpp>
#include <ctopt/solver/solver.hpp>

using ctopt::rotation_angle_between;
using ctopt::S3;
namespace expr = ctopt::expr;
using Eigen::AngleAxisd;
using Eigen::Vector3d;

namespace {

// The true motion (as in fit_quaternion_spline.cc): R_IB(t) = Rz(0.3 t) Rx(0.4 sin 0.5 t),
// q_BI with C(q_BI) = R_IBᵀ, ω_b = Rx(φ)ᵀ ψ̇ e_z + φ̇ e_x.
Eigen::Matrix3d rx(double t) { return AngleAxisd(0.4 * std::sin(0.5 * t), Vector3d::UnitX()).toRotationMatrix(); }
S3 true_attitude(double t) {
  return S3::from_rotation_matrix((AngleAxisd(0.3 * t, Vector3d::UnitZ()).toRotationMatrix() * rx(t)).transpose());
}
Vector3d true_omega_body(double t) {
  return rx(t).transpose() * (0.3 * Vector3d::UnitZ()) + 0.2 * std::cos(0.5 * t) * Vector3d::UnitX();
}
double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

}  // namespace

int main() {
  // 1. Simulate 60 s: star tracker at 1 Hz (1e-4 rad per axis of the rotation vector), gyro at 10 Hz
  //    (1e-4 rad/s per axis); the mounting is 20° about (1, 1, 0)/√2, the bias (0.01, −0.005, 0.002) rad/s.
  const double t_end = 60.0, sigma_st = 1e-4, sigma_g = 1e-4;
  const S3 true_mount = S3::exp(0.5 * (20.0 * std::numbers::pi / 180.0) * Vector3d(1, 1, 0).normalized());
  const Vector3d true_bias(0.01, -0.005, 0.002);
  std::mt19937 rng(7);
  const auto noise = [&rng](double sigma) {
    std::normal_distribution<double> n(0.0, sigma);
    return Vector3d(n(rng), n(rng), n(rng));
  };
  struct StarReading { double t; S3 q_SI; };
  struct GyroReading { double t; Vector3d rate; };
  std::vector<StarReading> stars;
  std::vector<GyroReading> gyro;
  for (int k = 0; k <= 60; ++k)
    stars.push_back({1.0 * k, S3::exp(0.5 * noise(sigma_st)) * true_mount * true_attitude(k)});
  for (int k = 0; k <= 600; ++k) gyro.push_back({0.1 * k, true_omega_body(0.1 * k) + true_bias + noise(sigma_g)});
  std::printf("input: %zu star-tracker readings (sigma %.0e rad), %zu gyro readings (sigma %.0e rad/s) over %g s\n",
              stars.size(), sigma_st, gyro.size(), sigma_g, t_end);
  std::printf("truth: mounting %.3f deg from identity, bias [%+.4f %+.4f %+.4f] rad/s\n",
              deg(true_mount.rotation_angle()), true_bias.x(), true_bias.y(), true_bias.z());

  // 2. The design variables, each owning its memory. The spline (order 4, knots every 0.5 s: at 1 s
  //    it could not follow this motion to the star tracker's 1e-4 rad) starts at the fit of Section
  //    III.G through the star-tracker readings, taking the mounting guess (identity) for q_SB.
  std::vector<double> times;
  std::vector<S3> samples;
  for (const StarReading& r : stars) times.push_back(r.t), samples.push_back(r.q_SI);
  auto q = expr::SplineParameters<S3, 4>::fit(ctopt::KnotSequence::uniform(0.0, t_end, 0.5, 4), times, samples, "q_BI");
  const expr::GroupParameter<S3> q_SB(S3::identity(), "q_SB");  // initial guess: no mounting rotation
  const expr::VectorParameter<3> b(Vector3d::Zero(), "b");        // initial guess: no bias

  // 3. The residual blocks: add_residual(problem, error, S) adds the error with S = 1/σ and every
  //    design variable it touches (spline vertices, q_SB, b) the problem does not have yet, with its
  //    chart. rotation_measurement_error is 2 log(q̃ q̂⁻¹) with q̃'s sign taken from the prediction.
  ctopt::Problem problem;
  const Eigen::MatrixXd S_st = Eigen::Matrix3d::Identity() / sigma_st, S_g = Eigen::Matrix3d::Identity() / sigma_g;
  for (const StarReading& r : stars) {
    const auto e_st = expr::rotation_measurement_error(r.q_SI, q_SB * q.value(r.t), "q_SI~");
    if (r.t == 0.0) std::printf("star-tracker error at t = 0:  %s\n", expr::to_string(e_st).c_str());
    expr::add_residual(problem, e_st, S_st);
  }
  for (const GyroReading& r : gyro) {
    const auto e_g = r.rate - q.angular_velocity_body(r.t) - b;
    if (r.t == 0.0) std::printf("gyro error at t = 0:          %s\n", expr::to_string(e_g).c_str());
    expr::add_residual(problem, e_g, S_g);
  }
  std::printf("problem: %d parameter blocks (%d spline vertices, q_SB, b), %d residual blocks\n",
              problem.num_parameter_blocks(), q.num_vertices(), problem.num_residual_blocks());

  // 4. Solve (Levenberg–Marquardt by default) and print the solver's report.
  const ctopt::Summary summary = ctopt::solve(problem, ctopt::SolverOptions{.max_iterations = 30});
  std::cout << "\n" << summary.full_report() << "\n";

  // 5. Compare with the truth: the mounting, the bias, and the attitude over the whole interval.
  const S3 mount = q_SB.get();
  const Vector3d bias = b.get();
  const double mount_error = rotation_angle_between(mount, true_mount);
  const double bias_error = (bias - true_bias).norm();
  const ctopt::LieSpline<S3, 4> attitude = q.to_spline();
  double max_attitude_error = 0.0;
  for (double t = 0.0; t <= t_end; t += 0.1)
    max_attitude_error = std::max(max_attitude_error, rotation_angle_between(attitude.value(t), true_attitude(t)));
  std::printf("mounting: estimated %.4f deg from identity, error %.5f deg\n", deg(mount.rotation_angle()),
              deg(mount_error));
  std::printf("bias:     estimated [%+.5f %+.5f %+.5f] rad/s, error %.2e rad/s\n", bias.x(), bias.y(), bias.z(),
              bias_error);
  std::printf("attitude: max error over [0, %g] s %.5f deg\n", t_end, deg(max_attitude_error));

  // The check: converged from a guess 20° off, mounting within 0.03° and attitude within 0.05°, bias
  // within 1e-4 rad/s. (The mounting is calibrated through the gyro's view of the rotation axis, so
  // it comes out a few star-tracker σ off; the attitude error includes it, since q_BI = q_SB⁻¹ q_SI.)
  const bool ok = summary.converged() && deg(mount_error) < 0.03 && deg(max_attitude_error) < 0.05 && bias_error < 1e-4;
  std::printf("%s\n", ok ? "OK" : "FAILED");
  return ok ? 0 : 1;
}
