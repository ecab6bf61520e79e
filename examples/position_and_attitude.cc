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
//
// Conventions: docs/CONVENTIONS.md ([x, y, z, w] quaternions, left chart, S3::exp rotates by 2|φ|).
// Units: s, m, rad.
#include <cmath>
#include <cstdio>
#include <numbers>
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

constexpr int kOrder = 4;      // both splines cubic
constexpr double kRadius = 10.0, kTurnRate = 0.5;  // circle of 10 m at 0.5 rad/s (5 m/s)
const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);   // g_W, m/s²

// The true motion: p(t) on a circle with a vertical bob; the body's x axis along the velocity
// (heading ψ = Ω t + π/2) and banked by a roll φ(t). R_WB = Rz(ψ) Rx(φ), q_BW with C = R_WBᵀ,
// ω_b = Rx(φ)ᵀ ψ̇ e_z + φ̇ e_x.
Eigen::Vector3d true_position(double t) {
  return {kRadius * std::cos(kTurnRate * t), kRadius * std::sin(kTurnRate * t), 0.5 * std::sin(2 * kTurnRate * t)};
}
Eigen::Vector3d true_acceleration(double t) {
  const double w2 = kTurnRate * kTurnRate;
  return {-kRadius * w2 * std::cos(kTurnRate * t), -kRadius * w2 * std::sin(kTurnRate * t),
          -2.0 * w2 * std::sin(2 * kTurnRate * t)};
}
double roll(double t) { return 0.2 + 0.1 * std::sin(1.3 * t); }
S3 true_attitude(double t) {
  const double heading = kTurnRate * t + std::numbers::pi / 2;
  const Eigen::Matrix3d R_WB = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                               Eigen::AngleAxisd(roll(t), Eigen::Vector3d::UnitX()).toRotationMatrix();
  return S3::from_rotation_matrix(R_WB.transpose());
}
Eigen::Vector3d true_omega_body(double t) {
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(roll(t), Eigen::Vector3d::UnitX()).toRotationMatrix();
  return Rx.transpose() * (kTurnRate * Eigen::Vector3d::UnitZ()) + 0.13 * std::cos(1.3 * t) * Eigen::Vector3d::UnitX();
}

Eigen::Vector3d noise3(std::mt19937& rng, double sigma) {
  std::normal_distribution<double> n(0.0, sigma);
  return Eigen::Vector3d(n(rng), n(rng), n(rng));
}
double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

struct Reading {
  double t;
  Eigen::Vector3d value;
};

}  // namespace

int main() {
  // 1. Simulate 20 s: position fixes at 5 Hz (σ 0.1 m), accelerometer and gyro at 50 Hz
  //    (σ 0.05 m/s², 0.005 rad/s), all per axis.
  const double t_end = 20.0, sigma_p = 0.1, sigma_a = 0.05, sigma_w = 0.005;
  std::mt19937 rng(2024);
  std::vector<Reading> fixes, accel, gyro;
  for (int k = 0; k <= 100; ++k) fixes.push_back({0.2 * k, true_position(0.2 * k) + noise3(rng, sigma_p)});
  for (int k = 0; k <= 1000; ++k) {
    const double t = 0.02 * k;
    accel.push_back({t, true_attitude(t).act(true_acceleration(t) - kGravity) + noise3(rng, sigma_a)});
    gyro.push_back({t, true_omega_body(t) + noise3(rng, sigma_w)});
  }
  std::printf("input: %zu position fixes (sigma %g m), %zu accelerometer (sigma %g m/s^2) and %zu gyro readings "
              "(sigma %g rad/s) over %g s\n",
              fixes.size(), sigma_p, accel.size(), sigma_a, gyro.size(), sigma_w, t_end);

  // 2. One knot sequence for both splines (order 4, every 0.2 s) and the vertex memory:
  //    K position vertices of 3 doubles, K attitude vertices of 4 doubles.
  const ctopt::KnotSequence knots = ctopt::KnotSequence::uniform(0.0, t_end, 0.2, kOrder);
  const int K = knots.num_control_vertices();
  std::vector<double> p_data(3 * static_cast<std::size_t>(K)), q_data(4 * static_cast<std::size_t>(K));

  // 3. Initial guesses. Position: an ordinary B-spline fit to the fixes (fit_additive_spline, the
  //    control points as columns). Attitude: dead-reckon the gyro, q(t + h) = exp(−½ ϖ h) q(t)
  //    (the kinematics of Eq. 36 for a constant rate), from a level start with heading 0 (the truth
  //    is 90° and banked 0.2 rad), then fit an S3 spline through it.
  ctopt::FitOptions fit;
  fit.acceleration_penalty = 1e-3;
  std::vector<double> fix_times;
  Eigen::MatrixXd fix_values(3, static_cast<Eigen::Index>(fixes.size()));
  for (std::size_t k = 0; k < fixes.size(); ++k) {
    fix_times.push_back(fixes[k].t);
    fix_values.col(static_cast<Eigen::Index>(k)) = fixes[k].value;
  }
  Eigen::Map<Eigen::MatrixXd>(p_data.data(), 3, K) = ctopt::fit_additive_spline(knots, fix_times, fix_values, fit);
  std::vector<double> gyro_times{gyro[0].t};
  std::vector<S3> dead_reckoned{S3::identity()};
  for (std::size_t k = 0; k + 1 < gyro.size(); ++k) {
    const double h = gyro[k + 1].t - gyro[k].t;
    const Eigen::Vector3d mean_rate = 0.5 * (gyro[k].value + gyro[k + 1].value);
    dead_reckoned.push_back(S3::exp(-0.5 * h * mean_rate) * dead_reckoned.back());
    gyro_times.push_back(gyro[k + 1].t);
  }
  const std::vector<S3> initial = ctopt::fit_control_vertices<S3>(knots, gyro_times, dead_reckoned, fit);
  for (int k = 0; k < K; ++k) Eigen::Vector4d::Map(q_data.data() + 4 * k) = initial[k].coeffs();
  std::printf("initial attitude error at t = 0: %.1f deg\n",
              deg(ctopt::rotation_angle_between(initial.front(), true_attitude(0.0))));

  // 4. The two splines as expression leaves over that memory.
  const expr::VectorSplineVariables<3, kOrder> p(knots, p_data.data(), "p");
  const expr::GroupSplineVariables<S3, kOrder> q(knots, q_data.data(), "q");

  // 5. Residual blocks: every accelerometer block touches O position AND O attitude vertices; the
  //    registry adds the 2K vertex blocks to the problem the first time it sees them.
  ctopt::Problem problem;
  expr::ParameterBlockRegistry registry;
  const Eigen::MatrixXd S_p = Eigen::Matrix3d::Identity() / sigma_p, S_a = Eigen::Matrix3d::Identity() / sigma_a,
                        S_w = Eigen::Matrix3d::Identity() / sigma_w;
  for (const Reading& r : fixes) registry.add(problem, expr::make_residual_block(r.value - p.value(r.t), S_p));
  for (const Reading& r : accel) {
    const auto specific_force = expr::rotate(q.value(r.t), p.derivative<2>(r.t) - kGravity);  // C(q)(p̈ − g)
    registry.add(problem, expr::make_residual_block(r.value - specific_force, S_a));
  }
  for (const Reading& r : gyro)
    registry.add(problem, expr::make_residual_block(r.value - q.angular_velocity_body(r.t), S_w));
  std::printf("problem: %d parameter blocks (2 x %d vertices), %d residual blocks\n", problem.num_parameter_blocks(),
              K, problem.num_residual_blocks());

  // 6. Solve.
  ctopt::SolverOptions options;
  options.max_iterations = 50;
  const ctopt::Summary summary = ctopt::solve(problem, options);
  std::printf("%s\n", summary.brief_report().c_str());

  // 7. Errors against the truth every 0.05 s. The estimated attitude spline is rebuilt from the
  //    solved vertices; the position is evaluated through a LieSpline<R3, 4> built from them (its
  //    R³ group elements are the points themselves, and the R³ Lie spline is the ordinary B-spline).
  std::vector<S3> q_vertices;
  std::vector<ctopt::R3> p_vertices;
  for (int k = 0; k < K; ++k) {
    q_vertices.push_back(S3::project(Eigen::Vector4d::Map(q_data.data() + 4 * k)));
    p_vertices.push_back(ctopt::R3::exp(Eigen::Vector3d::Map(p_data.data() + 3 * k)));
  }
  const ctopt::LieSpline<S3, kOrder> attitude(knots, q_vertices);
  const ctopt::LieSpline<ctopt::R3, kOrder> position(knots, p_vertices);
  double p_sq = 0.0, q_sq = 0.0, q_max = 0.0;
  int n = 0;
  for (double t = 0.0; t <= t_end; t += 0.05, ++n) {
    p_sq += (position.value(t).translation() - true_position(t)).squaredNorm();
    const double angle = ctopt::rotation_angle_between(attitude.value(t), true_attitude(t));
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
