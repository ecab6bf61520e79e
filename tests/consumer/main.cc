// The consumer project's program: a quaternion-spline estimate written against the installed headers
// only (<ctopt/...>), solved with the default linear solver of the installed build.
//
// Truth: a rotation about a fixed axis with a constant rate. Data: attitude fixes every 0.5 s and
// gyro readings every 0.1 s, noise-free. Unknowns: the control vertices of a cubic (order 4) S3
// spline on 1 s knots. Residuals, written as expressions:
//   attitude fix  e = 2 log(q(t) q_meas⁻¹)      (rotation vector of the error, rad)
//   gyro          e = ϖ − ω_b(t)                  (seed paper Eq. 47 without bias)
// The program prints the solver's report and exits 0 only if the estimate reproduces the truth and the
// backend is the one the package says it was built with.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Core>

#include <ctopt/core/version.hpp>
#include <ctopt/expr.hpp>
#include <ctopt/expr/residual.hpp>
#include <ctopt/expr/spline.hpp>
#include <ctopt/lie/s3.hpp>
#include <ctopt/solver/linear_solver.hpp>
#include <ctopt/solver/solver.hpp>
#include <ctopt/spline/knot_sequence.hpp>
#include <ctopt/spline/lie_spline.hpp>

namespace {

constexpr int kOrder = 4;
const Eigen::Vector3d kAxis = Eigen::Vector3d(1.0, 2.0, 2.0) / 3.0;
constexpr double kRate = 0.3;  // rad/s

// q_BI(t) for a body turning at kRate about kAxis: the S3 exponential takes half the rotation vector,
// and a body rotating by +θ about n sees the inertial frame rotate by −θ.
ctopt::S3 true_attitude(double t) { return ctopt::S3::exp(-0.5 * kRate * t * kAxis); }

}  // namespace

int main() {
  using namespace ctopt;
  std::printf("ctopt %s, default linear solver: %s\n", version(), to_string(default_linear_solver_type()));
  const bool has_cholmod = default_linear_solver_type() == LinearSolverType::kCholmod;
  if (has_cholmod != bool(CONSUMER_EXPECTS_CHOLMOD)) {
    std::printf("FAIL: the package says CHOLMOD=%d but the library's default backend differs\n",
                CONSUMER_EXPECTS_CHOLMOD);
    return 1;
  }

  const double t_end = 10.0;
  const KnotSequence knots = KnotSequence::uniform(0.0, t_end, 1.0, kOrder);
  std::vector<double> vertices(4 * knots.num_control_vertices());
  for (std::size_t i = 0; i < vertices.size(); i += 4) vertices[i + 3] = 1.0;  // all vertices at identity
  expr::GroupSplineVariables<S3, kOrder> q(knots, vertices.data(), "q");

  Problem problem;
  expr::ParameterBlockRegistry registry;
  for (double t = 0.0; t <= t_end + 1e-9; t += 0.5) {
    const S3 measured = true_attitude(t);
    registry.add(problem, expr::make_residual_block(
                              2.0 * expr::log(q.value(t) * expr::constant(measured.inverse(), "q_meas^-1"))));
  }
  const Eigen::Vector3d gyro = kRate * kAxis;
  for (double t = 0.0; t <= t_end + 1e-9; t += 0.1)
    registry.add(problem, expr::make_residual_block(gyro - q.angular_velocity_body(t)));

  const Summary summary = solve(problem);
  std::printf("%s\n", summary.brief_report().c_str());

  std::vector<S3> solved;
  for (std::size_t i = 0; i < vertices.size(); i += 4)
    solved.push_back(S3::project(Eigen::Vector4d(vertices[i], vertices[i + 1], vertices[i + 2], vertices[i + 3])));
  const LieSpline<S3, kOrder> spline(knots, solved);
  double worst_deg = 0.0;
  for (double t = 0.0; t <= t_end; t += 0.05) {
    const S3 estimate = spline.value(t);
    worst_deg = std::max(worst_deg, 2.0 * (estimate * true_attitude(t).inverse()).log().norm() * 180.0 / M_PI);
  }
  std::printf("worst attitude error over [0, %g] s: %.3g deg\n", t_end, worst_deg);
  if (!summary.converged() || !(worst_deg < 1e-3)) {
    std::printf("FAIL: expected a converged solve and an error below 1e-3 deg\n");
    return 1;
  }
  std::printf("OK\n");
  return 0;
}
