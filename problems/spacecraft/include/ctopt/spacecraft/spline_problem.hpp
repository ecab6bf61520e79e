/// \file
/// ctopt/spacecraft/spline_problem.hpp — the two spline estimation problems of Section IV as one
/// nonlinear least-squares problem builder.
///
///     SplineAttitudeProblem<6> p(readings, settings, {t_end, knot_spacing}, init_times, init_attitudes);
///     const Summary s = p.solve(options);
///     LieSpline<S3, 6> q = p.attitude();
///
/// Design variables: the K control vertices of the attitude spline q_BI(t), an S3 spline of order O
/// on uniform knots with the given spacing whose valid range starts at 0 and covers [0, t_end]
/// (KnotSequence::uniform), each an S3 parameter block updated in the left chart. Linear splines
/// (O = 2) start half a spacing earlier, at −s/2: with the default spacing (the sensor period) every
/// reading then lies in the middle of a knot interval, where the constant rate of the geodesic
/// segment equals the mean rate over the interval (the midpoint rule); with knots at the readings the
/// rate at a reading would be a one-sided derivative, a first-order integration error that costs
/// several times the attainable accuracy in the default configuration. The splVan form
/// (grid.gyro_term = GyroTerm::kVandersteenStep, order 2 only) starts its knots at 0 instead: with the
/// sensor period as spacing they lie at the readings t_k = k h, so that vertex k is the attitude
/// q(t_k), and the gyro enters through discrete kinematic steps between them (below). In the gyro-based
/// form also the K control vertices of the gyro-bias spline b(t), an R³ B-spline with the same order
/// and knots (Section IV.A).
///
/// Objective (the terms of ctopt/spacecraft/residuals.hpp, readings with t ≤ t_end):
///
///     gyro-based (settings.sensors.gyro):   J = J_y + J_ω + J_b + priors       (Eq. 45, 48, 50, 51)
///     dynamics-based (otherwise):           J = J_y + J_d + attitude prior     (Eq. 45, 55, 56)
///     splVan (GyroTerm::kVandersteenStep):  J = J_y + J_step + J_b + priors, J_step = ½ Σ_k e_kᵀ R⁻¹ e_k
///         with e_k = vandersteen_step_error for each pair of consecutive gyro readings in [0, t_end]
///         and R = σ_g² 1 (one reading's information per step: σ_g² = σ_v²/h is the variance of the
///         mean rate over a step of length h for the rate-noise density σ_v of Eq. 46)
///
/// with R = σ² 1 from settings.noise for each sensor, Q_b = σ_u² 1, Q_d = σ_d² 1
/// (settings.model.torque_noise_density), the integrals J_b and J_d by the composite Simpson rule on
/// [0, t_end] with 2 I + 1 nodes for I knots ("twice as many evaluations as knots", Section IV.E,
/// rounded up to the odd count Simpson needs), and the priors at t = 0: N(μ_A, σ_A² 1) on the
/// rotation vector of q(0) μ_A⁻¹ and, gyro-based only, N(μ_b, σ_b² 1) on b(0).
///
/// Initialization (Section III.G): the attitude vertices are the rough fit of the given attitude
/// sequence (sign association, additive fit with settings.accel_penalty, projection), the sequence
/// restricted to the valid range and extended to its ends by holding its first and last element; the bias
/// vertices start at μ_b. Because q and −q are the same rotation, the prior's mean is taken with the
/// sign that makes q(0) μ_A⁻¹ have a non-negative scalar part at the initial point (log is smooth
/// there; the sign of an S3 spline's vertices is arbitrary).
///
/// The object owns the vertex memory the solver writes (it is neither copyable nor movable). Errors:
/// ctopt::InvalidArgument naming the value for t_end ≤ 0, a non-positive knot spacing, no bearing
/// sensor in settings.sensors, a used sensor without readings in [0, t_end], non-positive noise
/// σ's, and whatever the fit rejects (ctopt/spline/fit.hpp); for GyroTerm::kVandersteenStep also an
/// order other than 2, no gyro in settings.sensors, fewer than two gyro readings in [0, t_end] and
/// two consecutive ones at the same time.
///
/// With EstimatorSettings::loss ≠ RobustLoss::kNone every J_y, J_ω and J_step block carries that
/// robust loss at EstimatorSettings::loss_scale (ctopt/spacecraft/robust_loss.hpp); the priors and the
/// integrals stay least squares. The problem takes the readings as they are: the estimators screen
/// bad readings first (ctopt/spacecraft/screening.hpp); a direct user should too.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ctopt/expr.hpp"
#include "ctopt/expr/integral.hpp"
#include "ctopt/expr/spline.hpp"
#include "ctopt/expr/spline_parameters.hpp"
#include "ctopt/expr/residual.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/solver/problem.hpp"
#include "ctopt/solver/solver.hpp"
#include "ctopt/spacecraft/estimator.hpp"
#include "ctopt/spacecraft/readings.hpp"
#include "ctopt/spline/knot_sequence.hpp"
#include "ctopt/spline/lie_spline.hpp"

namespace ctopt::spacecraft {

/// How the gyroscope enters the gyro-based problem (and where a linear spline's knots start).
enum class GyroTerm {
  /// J_ω: e = ϖ − ω_b(t) − b(t) at every reading (Eq. 47, 48); linear splines' knots start at −s/2.
  kRate,
  /// splVan: one vandersteen_step_error per pair of consecutive readings; order 2 only, knots from 0
  /// (at the readings when the spacing is the sensor period).
  kVandersteenStep,
};

/// The estimation interval and the knot grid of a spline problem.
struct SplineGrid {
  double t_end = 0.0;         ///< estimate over [0, t_end], s
  double knot_spacing = 0.0;  ///< uniform knot spacing, s
  GyroTerm gyro_term = GyroTerm::kRate;  ///< the form of the gyro term (and the knot origin, see GyroTerm)
};

/// Counts of the residual blocks of a built problem, by term.
struct SplineProblemTerms {
  int bearing = 0;   ///< J_y (sun and TAM readings)
  int gyro = 0;      ///< J_ω (GyroTerm::kRate)
  int gyro_steps = 0; ///< J_step, Vandersteen steps (GyroTerm::kVandersteenStep)
  int bias_rate = 0; ///< J_b quadrature nodes
  int dynamics = 0;  ///< J_d quadrature nodes
  int priors = 0;    ///< attitude (and bias) prior at t = 0
};

/// Checks what SplineAttitudeProblem's constructor checks before building anything (see header):
/// throws ctopt::InvalidArgument naming the value. Order-independent, cheap.
void validate_spline_problem(const SensorReadings& readings, const EstimatorSettings& settings, SplineGrid grid);

/// The gyro-based or dynamics-based spline problem of Section IV (see header).
template <int O>
class SplineAttitudeProblem {
 public:
  /// Builds knots, the initial vertices (fit of init_times/init_attitudes) and every residual block.
  SplineAttitudeProblem(const SensorReadings& readings, const EstimatorSettings& settings, SplineGrid grid,
                        std::span<const double> init_times, std::span<const S3> init_attitudes);
  SplineAttitudeProblem(const SplineAttitudeProblem&) = delete;
  SplineAttitudeProblem& operator=(const SplineAttitudeProblem&) = delete;

  /// Runs the solver on the problem (vertices are updated in place).
  Summary solve(const SolverOptions& options);

  /// The attitude spline at the current vertices.
  LieSpline<S3, O> attitude() const;
  /// The gyro bias b(t) at the current vertices (gyro-based form; zero otherwise).
  Eigen::Vector3d bias(double t) const;
  /// True for the gyro-based form (J_ω or J_step, + J_b), false for the dynamics-based one (J_d).
  bool gyro_based() const { return gyro_based_; }
  /// The form of the gyro term (meaningful for the gyro-based form).
  GyroTerm gyro_term() const { return gyro_term_; }
  /// The knot sequence shared by the attitude and bias splines.
  const KnotSequence& knots() const { return knots_; }
  /// Residual-block counts per term.
  const SplineProblemTerms& terms() const { return terms_; }

  /// The attitude spline's design variables, for adding more error terms.
  const expr::GroupSplineVariables<S3, O>& attitude_variables() const { return q_; }
  /// The bias spline's design variables (gyro-based form).
  const expr::VectorSplineVariables<3, O>& bias_variables() const { return b_; }
  /// The solver problem and the registry mapping expression leaves to its parameter blocks: add
  /// further residual blocks with registry().add(problem(), make_residual_block(...)).
  Problem& problem() { return problem_; }
  /// The registry of the expression leaves' parameter blocks (see problem()).
  expr::ParameterBlockRegistry& registry() { return registry_; }

 private:
  void add_terms(const SensorReadings& readings, const EstimatorSettings& settings);
  void add_block(const expr::ResidualBlock& block, ResidualBlockName name) {
    registry_.add(problem_, block, std::move(name));
  }

  KnotSequence knots_;
  bool gyro_based_;
  GyroTerm gyro_term_;
  double t_end_;
  expr::SplineParameters<S3, O> q_;        // the attitude spline, owning its K vertices
  expr::VectorSplineParameters<3, O> b_;   // the bias spline (gyro-based form), same knots
  Problem problem_;
  expr::ParameterBlockRegistry registry_;
  SplineProblemTerms terms_;
};

/// Declares SplineAttitudeProblem<O> explicitly instantiated (orders 2 … 16 in
/// src/spline_problem_o*.cc).
#define CTOPT_SPACECRAFT_EXTERN_PROBLEM(O) extern template class SplineAttitudeProblem<O>;
CTOPT_SPACECRAFT_EXTERN_PROBLEM(2)
CTOPT_SPACECRAFT_EXTERN_PROBLEM(3)
CTOPT_SPACECRAFT_EXTERN_PROBLEM(4)
CTOPT_SPACECRAFT_EXTERN_PROBLEM(5)
CTOPT_SPACECRAFT_EXTERN_PROBLEM(6)
CTOPT_SPACECRAFT_EXTERN_PROBLEM(7)
CTOPT_SPACECRAFT_EXTERN_PROBLEM(8)
CTOPT_SPACECRAFT_EXTERN_PROBLEM(9)
CTOPT_SPACECRAFT_EXTERN_PROBLEM(10)
CTOPT_SPACECRAFT_EXTERN_PROBLEM(11)
CTOPT_SPACECRAFT_EXTERN_PROBLEM(12)
CTOPT_SPACECRAFT_EXTERN_PROBLEM(13)
CTOPT_SPACECRAFT_EXTERN_PROBLEM(14)
CTOPT_SPACECRAFT_EXTERN_PROBLEM(15)
CTOPT_SPACECRAFT_EXTERN_PROBLEM(16)
#undef CTOPT_SPACECRAFT_EXTERN_PROBLEM

}  // namespace ctopt::spacecraft
