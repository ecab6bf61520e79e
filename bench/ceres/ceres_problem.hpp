/// \file
/// bench/ceres/ceres_problem.hpp — the spacecraft spline problems of ctopt
/// (ctopt/spacecraft/spline_problem.hpp) rebuilt as a ceres::Problem, for the side-by-side benchmark
/// (ceres_bench.cc).
///
///     SideBySideProblem spec = make_side_by_side(readings, settings, ctopt_problem.knots(), T, q0,
///                                                q_vertices, b_vertices);
///     std::unique_ptr<CeresSplineProblem> ceres_problem = build_ceres_problem(order, spec);
///     ceres::Solve(options, &ceres_problem->problem(), &summary);
///
/// SideBySideProblem is the order-independent description of the objective that ctopt's
/// SplineAttitudeProblem<O> minimizes: the readings it uses (t in [0, t_end]), the weights
/// (isotropic σ's: sqrt-information 1/σ), the Simpson nodes and weights of J_b / J_d (those of
/// expr::quadrature_points(0, t_end, 2 I + 1, kSimpson) for I knots, sqrt-information sqrt(w_i)/σ),
/// the priors at t = 0 (the attitude prior's mean with the sign SplineAttitudeProblem picks: the one
/// that gives q(0) μ_A⁻¹ a non-negative scalar part at the initial vertices), the knots and the
/// initial vertices copied from the ctopt problem (q stored [x, y, z, w], bias 3 doubles).
///
/// build_ceres_problem(O, spec) makes one parameter block per vertex (quaternion blocks of 4 with
/// S3LeftManifold, bias blocks of 3, Euclidean) and one ceres::AutoDiffCostFunction per reading and
/// per quadrature node, each over the O (or 2 O) blocks active at its time (ceres_functors.hpp); the
/// order's functors are compiled in ceres_o<O>.cc. Orders 2, 4, 6 and 9 only (InvalidArgument
/// otherwise). Units: s, rad, rad/s, nT, N m (those of the readings).
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <ceres/ceres.h>

#include "ctopt/expr/integral.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/spacecraft/estimator.hpp"
#include "ctopt/spacecraft/model.hpp"
#include "ctopt/spacecraft/readings.hpp"
#include "ctopt/spline/knot_sequence.hpp"
#include "s3_left_manifold.hpp"

namespace ctopt::bench {

/// One bearing reading (sun or TAM) with its σ.
struct WeightedBearing {
  spacecraft::BearingReading reading;  ///< t, measured y (body), reference b_I (inertial)
  double sigma = 0.0;                  ///< R = σ² 1
};

/// The objective of SplineAttitudeProblem<O> in plain data (see header).
struct SideBySideProblem {
  /// A problem on `knots` (the ctopt problem's knot sequence).
  explicit SideBySideProblem(KnotSequence k) : knots(std::move(k)) {}

  bool gyro_based = true;                   ///< J_y + J_ω + J_b + priors; else J_y + J_d + attitude prior
  KnotSequence knots;                       ///< shared by the attitude and bias splines
  double t_end = 0.0;                       ///< estimation interval [0, t_end], s
  std::vector<double> q_init;               ///< K × 4 initial attitude vertices [x, y, z, w]
  std::vector<double> b_init;               ///< K × 3 initial bias vertices, rad/s
  std::vector<WeightedBearing> bearings;    ///< J_y: sun readings, then TAM readings
  std::vector<spacecraft::GyroReading> gyro;  ///< J_ω readings (gyro-based)
  double gyro_sigma = 0.0;                  ///< R_gω = σ² 1
  std::vector<expr::QuadraturePoint> nodes; ///< Simpson nodes of J_b (gyro) or J_d (dynamics)
  double bias_walk_sigma = 0.0;             ///< Q_b = σ_u² 1
  spacecraft::SpacecraftModel model;        ///< inertia, known torque u(t), Q_d = σ_d² 1
  S3 attitude_prior_mean;                   ///< μ_A, sign-matched to the initial q(0)
  double attitude_prior_sigma = 0.0;        ///< P_A = σ² 1 on the rotation vector, rad
  Eigen::Vector3d bias_prior_mean = Eigen::Vector3d::Zero();  ///< μ_b, rad/s
  double bias_prior_sigma = 0.0;            ///< P_b = σ² 1, rad/s

  /// Number of control vertices K.
  int num_vertices() const { return knots.num_control_vertices(); }
};

/// The description of the ctopt problem built from (readings, settings) on `knots` over [0, t_end],
/// whose initial vertices are q_vertices (K × 4) and b_vertices (K × 3) and whose initial attitude at
/// t = 0 is q0 (for the prior's sign). Throws ctopt::InvalidArgument for vertex arrays of the wrong size.
SideBySideProblem make_side_by_side(const spacecraft::SensorReadings& readings,
                                    const spacecraft::EstimatorSettings& settings, const KnotSequence& knots,
                                    double t_end, const S3& q0, const std::vector<double>& q_vertices,
                                    const std::vector<double>& b_vertices);

/// A ceres::Problem over its own copy of the vertices (see header). Not copyable or movable (the
/// problem holds pointers into the vertex arrays and to the manifold).
class CeresSplineProblem {
 public:
  /// An empty problem with the initial vertices of spec (residuals are added by build_ceres_problem).
  explicit CeresSplineProblem(const SideBySideProblem& spec);
  CeresSplineProblem(const CeresSplineProblem&) = delete;
  CeresSplineProblem& operator=(const CeresSplineProblem&) = delete;

  /// Resets every vertex to the initial one of spec (to solve again from the same start).
  void reset(const SideBySideProblem& spec);
  /// The Ceres problem.
  ceres::Problem& problem() { return problem_; }
  /// The parameter block of attitude vertex k (4 doubles [x, y, z, w]).
  double* q(int k) { return q_.data() + 4 * k; }
  /// The parameter block of bias vertex k (3 doubles).
  double* b(int k) { return b_.data() + 3 * k; }
  /// Registers the K attitude blocks with the manifold and the K bias blocks (gyro-based).
  void add_parameter_blocks(bool gyro_based);
  /// Number of residual blocks added so far.
  int num_residual_blocks() const { return problem_.NumResidualBlocks(); }

 private:
  static ceres::Problem::Options problem_options();
  std::vector<double> q_, b_;
  S3LeftManifold manifold_;  // declared before problem_: outlives it
  ceres::Problem problem_;
};

/// Builds the Ceres problem of spec at spline order `order` (2, 4, 6 or 9; InvalidArgument naming the
/// order otherwise).
std::unique_ptr<CeresSplineProblem> build_ceres_problem(int order, const SideBySideProblem& spec);

/// Adds every residual block of spec at order O (defined in ceres_functors.hpp, instantiated in
/// ceres_o<O>.cc for O = 2, 4, 6, 9).
template <int O>
void add_ceres_residuals(CeresSplineProblem& problem, const SideBySideProblem& spec);

extern template void add_ceres_residuals<2>(CeresSplineProblem&, const SideBySideProblem&);
extern template void add_ceres_residuals<4>(CeresSplineProblem&, const SideBySideProblem&);
extern template void add_ceres_residuals<6>(CeresSplineProblem&, const SideBySideProblem&);
extern template void add_ceres_residuals<9>(CeresSplineProblem&, const SideBySideProblem&);

}  // namespace ctopt::bench
