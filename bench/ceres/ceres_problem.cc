// make_side_by_side, CeresSplineProblem and build_ceres_problem (ceres_problem.hpp).
#include "ceres_problem.hpp"

#include <string>

#include "ctopt/core/error.hpp"

namespace ctopt::bench {

namespace {

/// SplineAttitudeProblem's interval test (t in [0, t_end] with 1e-9 s of round-off at the end).
bool in_interval(double t, double t_end) { return t >= 0.0 && t <= t_end + 1e-9; }

}  // namespace

SideBySideProblem make_side_by_side(const spacecraft::SensorReadings& readings,
                                    const spacecraft::EstimatorSettings& settings, const KnotSequence& knots,
                                    double t_end, const S3& q0, const std::vector<double>& q_vertices,
                                    const std::vector<double>& b_vertices) {
  SideBySideProblem spec(knots);
  const std::size_t K = static_cast<std::size_t>(knots.num_control_vertices());
  if (q_vertices.size() != 4 * K || b_vertices.size() != 3 * K) {
    throw InvalidArgument("make_side_by_side: " + std::to_string(q_vertices.size()) + " attitude and " +
                          std::to_string(b_vertices.size()) + " bias coefficients, expected " +
                          std::to_string(4 * K) + " and " + std::to_string(3 * K) + " for " + std::to_string(K) +
                          " control vertices");
  }
  spec.gyro_based = settings.sensors.gyro;
  spec.t_end = t_end;
  spec.q_init = q_vertices;
  spec.b_init = b_vertices;
  const auto add_bearings = [&](const std::vector<spacecraft::BearingReading>& list, double sigma) {
    for (const spacecraft::BearingReading& r : list) {
      if (in_interval(r.t, t_end)) spec.bearings.push_back({r, sigma});
    }
  };
  if (settings.sensors.sun) add_bearings(readings.sun, settings.noise.sun);
  if (settings.sensors.tam) add_bearings(readings.tam, settings.noise.tam);
  if (spec.gyro_based) {
    for (const spacecraft::GyroReading& r : readings.gyro) {
      if (in_interval(r.t, t_end)) spec.gyro.push_back(r);
    }
  }
  spec.gyro_sigma = settings.noise.gyro_rate;
  // "Twice as many evaluations as knots" (Section IV.E): 2 I + 1 Simpson nodes, as ctopt.
  spec.nodes = expr::quadrature_points(0.0, t_end, 2 * knots.num_knots() + 1, expr::QuadratureRule::kSimpson);
  spec.bias_walk_sigma = settings.noise.gyro_bias_walk;
  spec.model = settings.model;
  S3 mean = settings.prior_attitude_mean;
  if ((q0 * mean.inverse()).w() < 0.0) mean = S3::from_coeffs(-mean.coeffs());
  spec.attitude_prior_mean = mean;
  spec.attitude_prior_sigma = settings.prior_attitude_sigma;
  spec.bias_prior_mean = settings.prior_bias_mean;
  spec.bias_prior_sigma = settings.prior_bias_sigma;
  return spec;
}

ceres::Problem::Options CeresSplineProblem::problem_options() {
  ceres::Problem::Options options;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // the one manifold_ member
  return options;
}

CeresSplineProblem::CeresSplineProblem(const SideBySideProblem& spec)
    : q_(spec.q_init), b_(spec.b_init), problem_(problem_options()) {}

void CeresSplineProblem::reset(const SideBySideProblem& spec) {
  q_ = spec.q_init;  // same size: the block pointers stay valid
  b_ = spec.b_init;
}

void CeresSplineProblem::add_parameter_blocks(bool gyro_based) {
  const int K = static_cast<int>(q_.size() / 4);
  for (int k = 0; k < K; ++k) problem_.AddParameterBlock(q(k), 4, &manifold_);
  if (gyro_based) {
    for (int k = 0; k < K; ++k) problem_.AddParameterBlock(b(k), 3);
  }
}

std::unique_ptr<CeresSplineProblem> build_ceres_problem(int order, const SideBySideProblem& spec) {
  auto problem = std::make_unique<CeresSplineProblem>(spec);
  problem->add_parameter_blocks(spec.gyro_based);
  switch (order) {
    case 2: add_ceres_residuals<2>(*problem, spec); break;
    case 4: add_ceres_residuals<4>(*problem, spec); break;
    case 6: add_ceres_residuals<6>(*problem, spec); break;
    case 9: add_ceres_residuals<9>(*problem, spec); break;
    default:
      throw InvalidArgument("build_ceres_problem: spline order " + std::to_string(order) +
                            ", expected 2, 4, 6 or 9 (the orders compiled in ceres_o<O>.cc)");
  }
  return problem;
}

}  // namespace ctopt::bench
