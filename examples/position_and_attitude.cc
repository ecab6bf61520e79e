// examples/position_and_attitude.cc — two splines in one problem: an R³ position spline p(t) and an
// S3 attitude spline q(t), estimated together from GPS-like position fixes, an accelerometer and a
// gyro on a vehicle driving in circles.
//
// Frames: W, the world frame (z up, gravity g_W = (0, 0, −9.81) m/s²), and B, the body frame;
// q = q_BW maps world to body coordinates, C(q) its rotation matrix (Eq. 32). Errors:
//
//   position fix   e_p = p̃ − p(t)                        m
//   accelerometer  e_a = ã − C(q(t)) (p̈(t) − g_W)        m/s² (the specific force in the body frame)
//   gyro           e_ω = ϖ − ω_b(t)                       rad/s (Eq. 36)
//
// The accelerometer ties the two splines together: it sees gravity (roll and pitch) and the
// centripetal acceleration of the turn that the position fixes also see (heading). The gyro
// fills in the rotation between. No sensor measures the heading directly, and the initial guess
// is 90° off in heading: the solver recovers it from the accelerometer.
// Conventions: docs/CONVENTIONS.md ([x, y, z, w] quaternions, left chart, S3::exp rotates by 2|φ|).
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include <ctopt/expr.hpp>
#include <ctopt/expr/residual.hpp>
#include <ctopt/expr/spline_parameters.hpp>
#include <ctopt/lie/s3.hpp>
#include <ctopt/solver/solver.hpp>

using ctopt::rotation_angle_between;
using ctopt::S3;
namespace expr = ctopt::expr;
using Eigen::Vector3d;

namespace {

constexpr int kOrder = 4;                          // both splines cubic
constexpr double kRadius = 10.0, kTurnRate = 0.5;  // circle of 10 m at 0.5 rad/s (5 m/s)
const Vector3d kGravity(0.0, 0.0, -9.81);   // g_W, m/s²

// The true motion: p(t) on a circle with a vertical bob; the body's x axis along the velocity
// (heading ψ = Ω t + π/2) and banked by a roll φ(t). R_WB = Rz(ψ) Rx(φ), q_BW with C = R_WBᵀ,
// ω_b = Rx(φ)ᵀ ψ̇ e_z + φ̇ e_x.
Vector3d true_position(double t) {
  return {kRadius * std::cos(kTurnRate * t), kRadius * std::sin(kTurnRate * t), 0.5 * std::sin(2 * kTurnRate * t)};
}
Vector3d true_acceleration(double t) {  // p̈
  const double w = kTurnRate;
  return -w * w * Vector3d(kRadius * std::cos(w * t), kRadius * std::sin(w * t), 2.0 * std::sin(2 * w * t));
}
double roll(double t) { return 0.2 + 0.1 * std::sin(1.3 * t); }
Eigen::Matrix3d rx(double t) { return Eigen::AngleAxisd(roll(t), Vector3d::UnitX()).toRotationMatrix(); }
S3 true_attitude(double t) {
  const double heading = kTurnRate * t + std::numbers::pi / 2;
  const Eigen::Matrix3d R_WB = Eigen::AngleAxisd(heading, Vector3d::UnitZ()).toRotationMatrix() * rx(t);
  return S3::from_rotation_matrix(R_WB.transpose());
}
Vector3d true_omega_body(double t) {
  return rx(t).transpose() * (kTurnRate * Vector3d::UnitZ()) + 0.13 * std::cos(1.3 * t) * Vector3d::UnitX();
}
double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

struct Readings { std::vector<double> t; std::vector<Vector3d> v; };  // one sensor's times and 3-vectors

}  // namespace

int main() {
  // 1. Simulate 20 s: position fixes at 5 Hz (σ 0.1 m), accelerometer and gyro at 50 Hz
  //    (σ 0.05 m/s², 0.005 rad/s), all per axis.
  const double t_end = 20.0, sigma_p = 0.1, sigma_a = 0.05, sigma_w = 0.005;
  std::mt19937 rng(2024);
  const auto noise = [&rng](double sigma) {
    std::normal_distribution<double> n(0.0, sigma);
    return Vector3d(n(rng), n(rng), n(rng));
  };
  Readings fixes, accel, gyro;
  for (int k = 0; k <= 100; ++k) fixes.t.push_back(0.2 * k), fixes.v.push_back(true_position(0.2 * k) + noise(sigma_p));
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.02 * k;
    accel.t.push_back(t), accel.v.push_back(true_attitude(t).act(true_acceleration(t) - kGravity) + noise(sigma_a));
    gyro.t.push_back(t), gyro.v.push_back(true_omega_body(t) + noise(sigma_w));
  }
  std::printf("input over %g s: %zu position fixes (sigma %g m), %zu accelerometer (%g m/s^2), %zu gyro (%g rad/s)\n",
              t_end, fixes.t.size(), sigma_p, accel.t.size(), sigma_a, gyro.t.size(), sigma_w);

  // 2. The two splines (order 4, one knot sequence, every 0.2 s), each owning its vertex memory and
  //    starting at a fit (Section III.G). Position: an ordinary B-spline fit to the fixes. Attitude:
  //    dead-reckon the gyro, q(t + h) = exp(−½ ϖ h) q(t) (the kinematics of Eq. 36 for a constant
  //    rate), from a level start with heading 0 (the truth is 90° and banked 0.2 rad), then fit.
  const ctopt::KnotSequence knots = ctopt::KnotSequence::uniform(0.0, t_end, 0.2, kOrder);
  const ctopt::FitOptions fit{.acceleration_penalty = 1e-3};
  auto p = expr::VectorSplineParameters<3, kOrder>::fit(knots, fixes.t, fixes.v, "p", fit);
  std::vector<S3> dead_reckoned{S3::identity()};
  for (std::size_t k = 0; k + 1 < gyro.t.size(); ++k)  // the mean rate of the two readings
    dead_reckoned.push_back(S3::exp(-0.25 * (gyro.t[k + 1] - gyro.t[k]) * (gyro.v[k] + gyro.v[k + 1])) *
                            dead_reckoned.back());
  auto q = expr::SplineParameters<S3, kOrder>::fit(knots, gyro.t, dead_reckoned, "q", fit);
  const double initial_error = rotation_angle_between(q.vertex(0), true_attitude(0.0));
  std::printf("initial attitude error at t = 0: %.1f deg\n", deg(initial_error));

  // 3. Residual blocks (each accelerometer block touches O position AND O attitude vertices), solve.
  ctopt::Problem problem;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  for (std::size_t k = 0; k < fixes.t.size(); ++k)
    expr::add_residual(problem, fixes.v[k] - p.value(fixes.t[k]), I / sigma_p);
  for (std::size_t k = 0; k < accel.t.size(); ++k) {  // ã − C(q)(p̈ − g)
    const double t = accel.t[k];
    expr::add_residual(problem, accel.v[k] - expr::rotate(q.value(t), p.derivative<2>(t) - kGravity), I / sigma_a);
  }
  for (std::size_t k = 0; k < gyro.t.size(); ++k)
    expr::add_residual(problem, gyro.v[k] - q.angular_velocity_body(gyro.t[k]), I / sigma_w);
  std::printf("problem: %d parameter blocks (2 x %d vertices), %d residual blocks\n", problem.num_parameter_blocks(),
              q.num_vertices(), problem.num_residual_blocks());
  const ctopt::Summary summary = ctopt::solve(problem, ctopt::SolverOptions{.max_iterations = 50});
  std::printf("%s\n", summary.brief_report().c_str());

  // 4. Errors against the truth every 0.05 s, of the solved attitude as a LieSpline and the position.
  const ctopt::LieSpline<S3, kOrder> attitude = q.to_spline();
  double p_sq = 0.0, q_sq = 0.0, q_max = 0.0, n = 0.0;
  for (double t = 0.0; t <= t_end; t += 0.05, n += 1.0) {
    p_sq += (p.evaluate(t) - true_position(t)).squaredNorm();
    const double angle = rotation_angle_between(attitude.value(t), true_attitude(t));
    q_sq += angle * angle;
    q_max = std::max(q_max, angle);
  }
  const double p_rms = std::sqrt(p_sq / n), q_rms = std::sqrt(q_sq / n);
  std::printf("position: RMS error %.4f m (fixes: %.3f m per axis)\n", p_rms, sigma_p);
  std::printf("attitude: RMS error %.4f deg, max %.4f deg\n", deg(q_rms), deg(q_max));

  // The check: converged from 90° off, position better than the fixes alone, attitude within 0.5°
  // RMS and 1° everywhere (one accelerometer reading, 0.05 m/s² against 9.81 m/s², is worth 0.3°).
  const bool ok = summary.converged() && p_rms < sigma_p && deg(q_rms) < 0.5 && deg(q_max) < 1.0;
  std::printf("%s\n", ok ? "OK" : "FAILED");
  return ok ? 0 : 1;
}
