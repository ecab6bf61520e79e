/// \file
/// ctopt/spline/lie_spline.hpp — cumulative B-splines on a Lie group (seed paper Eq. 12).
///
///     g(t) = g_{s(i)} Π_{j=1}^{O−1} r_{i,j}(t),  r_{i,j}(t) = exp(β_{i,j}(t) φ_{s(i)+j}),
///     φ_k = log(g_{k−1}⁻¹ g_k),
///
/// with the cumulative basis β of basis.hpp and the knot/index conventions of knot_sequence.hpp
/// (0-based: control vertex k is the paper's g_{k+1}). For the additive group Rⁿ this is the classic
/// vector-space B-spline (Eq. 10/11); for every group it is left- and right-equivariant (Section III.E).
///
/// Names (every quantity at a time t in [t_min, t_max]):
///
///     value(t)                    g(t) ∈ G
///     derivative(t, k)            d^k g/dt^k in the ambient algebra A, k = 0 … 3 (Eq. 15–17)
///     J_value_phi(t)              tangent-chart Jacobian: g(t; φ) = exp(J φ) g(t) + O(φ²), blocks Dof × Dof
///     J_value_ambient_phi(t)      ∂ coeffs(g(t)) / ∂φ, blocks kAmbientDim × Dof (Eq. 18–24)
///     J_derivative_phi(t, k)      ∂ (d^k g/dt^k) / ∂φ, k = 0 … 3, ambient blocks (Eq. 25–26; k = 3
///                                 differentiates Eq. 17 the same way)
///     S3 only (Section III.J; q = q_BI, inertial → body):
///     angular_velocity_body(t)    ω_b = −2 W(q̇ q⁻¹) (Eq. 36)     J_omega_body_phi(t)     (Eq. 41)
///     angular_velocity_inertial(t) ω_a = −2 W(q⁻¹ q̇) (Eq. 35)    J_omega_inertial_phi(t) (Eq. 41)
///     angular_acceleration_body(t) α_b = −2 W(q̈ q⁻¹) (Eq. 37/38) J_alpha_body_phi(t)     (Eq. 42)
///     evaluate(t, request)        all of the above that `request` asks for, sharing the work
///                                 (see spline_evaluation.hpp; the S3 functions of
///                                 angular_velocity.hpp take such an evaluation).
///
/// All Jacobians are with respect to the O active control vertices in the left chart
/// g_k = exp(φ_k) ḡ_k (Section III.D) and returned as ControlVertexJacobian (first_vertex + O fixed-
/// size blocks, no heap allocation). Jacobians use S = G::exp_jacobian (left-chart Eq. 21),
/// L = log_jacobian and C = adjoint (Eq. 22–24); with prefix products the cost is O(O) small matrix
/// products for the value and O(O²) for the time derivatives.
///
/// Errors: times outside [t_min, t_max] or NaN → ctopt::InvalidArgument (from KnotSequence);
/// construction with the wrong number of control vertices, a knot sequence of another order,
/// non-finite vertex coefficients, or a consecutive pair whose g_{k−1}⁻¹ g_k has no logarithm
/// (S3: g_{k−1}⁻¹ g_k = −1) → ctopt::InvalidArgument naming the index.
///
/// Instantiation: the member functions are defined in lie_spline_impl.hpp. ctopt instantiates
/// LieSpline<G, O> for O = 2 … 16 and G = S3, SO3, SE3, R3 (= Rn<3>) in its own translation units
/// (extern template declarations at the bottom of this header); for another group or order include
/// lie_spline_impl.hpp.
#pragma once

#include <concepts>
#include <vector>

#include <Eigen/Core>

#include "ctopt/lie/lie_group.hpp"
#include "ctopt/lie/rn.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/lie/se3.hpp"
#include "ctopt/lie/so3.hpp"
#include "ctopt/spline/knot_sequence.hpp"
#include "ctopt/spline/spline_evaluation.hpp"

namespace ctopt {

/// A Lie-group-valued cumulative B-spline of order Order (seed paper Eq. 12).
template <LieGroup G, int Order>
class LieSpline {
  static_assert(Order >= 2, "LieSpline order must be >= 2");

 public:
  using Group = G;                      ///< the Lie group G of the values
  static constexpr int kOrder = Order;  ///< the order O (degree O − 1)
  using Ambient = typename G::Ambient;  ///< coordinates of an element in the ambient algebra A (kAmbientDim)
  using Tangent = typename G::Tangent;  ///< tangent (Lie algebra) coordinates φ (kDof)
  /// A linear map of the tangent space, e.g. ad(φ), S(φ) (kDof²).
  using TangentMatrix = typename G::TangentMatrix;
  using Evaluation = LieSplineEvaluation<G, Order>;  ///< what evaluate() returns
  /// Jacobian of a tangent-space quantity (the value in the left chart).
  using TangentJacobian = ControlVertexJacobian<G::kDof, G::kDof, Order>;
  /// Jacobian of an ambient-coordinate quantity (value, time derivatives).
  using AmbientJacobian = ControlVertexJacobian<G::kAmbientDim, G::kDof, Order>;
  /// Jacobian of a 3-vector (angular velocity, acceleration).
  using Vector3Jacobian = ControlVertexJacobian<3, G::kDof, Order>;

  /// Builds the spline from K = knots.num_control_vertices() control vertices (0-based: vertex k is
  /// the paper's g_{k+1}). Throws ctopt::InvalidArgument if knots.order() != Order, the number of
  /// vertices is not K, a vertex has non-finite coefficients, or log(g_{k−1}⁻¹ g_k) is undefined
  /// for some k (message names k − 1 and k).
  LieSpline(KnotSequence knots, std::vector<G> control_vertices);

  /// The knot sequence.
  const KnotSequence& knots() const { return knots_; }
  /// All K control vertices.
  const std::vector<G>& control_vertices() const { return vertices_; }
  /// K, the number of control vertices.
  int num_control_vertices() const { return static_cast<int>(vertices_.size()); }
  /// Control vertex k (0-based); throws ctopt::InvalidArgument if k is not in 0 … K − 1.
  const G& control_vertex(int k) const;
  /// Replaces control vertex k; throws ctopt::InvalidArgument (leaving the spline unchanged) for a
  /// bad index, non-finite coefficients, or if a neighbouring pair then has no logarithm.
  void set_control_vertex(int k, const G& g);
  /// φ_k = log(g_{k−1}⁻¹ g_k) (Eq. 12b) for k = 1 … K − 1 (cached).
  const Tangent& log_difference(int k) const;
  /// Start of the valid time range (paper t_O).
  double t_min() const { return knots_.t_min(); }
  /// End of the valid time range (paper t_{I−O+1}; accepted, see knot_sequence.hpp).
  double t_max() const { return knots_.t_max(); }

  /// Evaluates what `request` asks for at t (see spline_evaluation.hpp). Throws
  /// ctopt::InvalidArgument for t outside [t_min, t_max] or an invalid request.
  Evaluation evaluate(double t, SplineRequest request) const;
  /// Same, writing into `out` (avoids copying large results).
  void evaluate(double t, SplineRequest request, Evaluation& out) const;

  /// g(t) (Eq. 12).
  G value(double t) const;
  /// d^k g/dt^k at t in ambient coordinates for k = 0 … 3 (Eq. 15–17; k = 0 gives the value's
  /// coefficients); throws ctopt::InvalidArgument for other k.
  Ambient derivative(double t, int k) const;
  /// Tangent-chart Jacobian of the value: g(t; φ) = exp(Σ_j blocks[j] φ_{first_vertex+j}) g(t) + O(φ²).
  TangentJacobian J_value_phi(double t) const;
  /// Jacobian of the value's ambient coordinates (Eq. 18–24).
  AmbientJacobian J_value_ambient_phi(double t) const;
  /// Jacobian of the k-th time derivative (ambient) for k = 0 … 3 (Eq. 25–26, and Eq. 17
  /// differentiated for k = 3); throws ctopt::InvalidArgument for other k.
  AmbientJacobian J_derivative_phi(double t, int k) const;

  /// S3: body angular velocity ω_b = −2 W(q̇ q⁻¹) (Eq. 36).
  Eigen::Vector3d angular_velocity_body(double t) const requires std::same_as<G, S3>;
  /// S3: inertial angular velocity ω_a = −2 W(q⁻¹ q̇) (Eq. 35).
  Eigen::Vector3d angular_velocity_inertial(double t) const requires std::same_as<G, S3>;
  /// S3: body angular acceleration α_b = dω_b/dt = −2 W(q̈ q⁻¹) (Eq. 37/38).
  Eigen::Vector3d angular_acceleration_body(double t) const requires std::same_as<G, S3>;
  /// S3: ∂ω_b/∂φ (Eq. 41 in the body frame).
  Vector3Jacobian J_omega_body_phi(double t) const requires std::same_as<G, S3>;
  /// S3: ∂ω_a/∂φ (Eq. 41).
  Vector3Jacobian J_omega_inertial_phi(double t) const requires std::same_as<G, S3>;
  /// S3: ∂α_b/∂φ (Eq. 42 in the body frame).
  Vector3Jacobian J_alpha_body_phi(double t) const requires std::same_as<G, S3>;

 private:
  // Recomputes phi_[k] and dphi_[k] for k; throws without changing anything if undefined.
  void compute_difference(int k, const G& previous, const G& current, Tangent& phi,
                          TangentMatrix& dphi) const;

  KnotSequence knots_;
  std::vector<G> vertices_;
  std::vector<Tangent> phi_;         // phi_[k] = log(g_{k−1}⁻¹ g_k), phi_[0] unused (0)
  std::vector<TangentMatrix> dphi_;  // dphi_[k] = ∂φ_k/∂φ_{vertex k} = L(d_k) C(g_{k−1}⁻¹) (Eq. 24b)
};

/// Expands MACRO(G, O) for every supported order O = 2 … 16 (the explicit instantiations in
/// src/lie_spline_*.cc and the extern declarations below).
#define CTOPT_SPLINE_FOR_EACH_ORDER(MACRO, G) \
  MACRO(G, 2) MACRO(G, 3) MACRO(G, 4) MACRO(G, 5) MACRO(G, 6) MACRO(G, 7) MACRO(G, 8) \
  MACRO(G, 9) MACRO(G, 10) MACRO(G, 11) MACRO(G, 12) MACRO(G, 13) MACRO(G, 14) MACRO(G, 15) \
  MACRO(G, 16)
/// Declares LieSpline<G, O> explicitly instantiated in src/lie_spline_*.cc (undefined again below).
#define CTOPT_SPLINE_EXTERN_TEMPLATE(G, O) extern template class LieSpline<G, O>;
CTOPT_SPLINE_FOR_EACH_ORDER(CTOPT_SPLINE_EXTERN_TEMPLATE, S3)
CTOPT_SPLINE_FOR_EACH_ORDER(CTOPT_SPLINE_EXTERN_TEMPLATE, SO3)
CTOPT_SPLINE_FOR_EACH_ORDER(CTOPT_SPLINE_EXTERN_TEMPLATE, SE3)
CTOPT_SPLINE_FOR_EACH_ORDER(CTOPT_SPLINE_EXTERN_TEMPLATE, R3)
#undef CTOPT_SPLINE_EXTERN_TEMPLATE

}  // namespace ctopt
