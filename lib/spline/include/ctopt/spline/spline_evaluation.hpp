/// \file
/// ctopt/spline/spline_evaluation.hpp — result types of a Lie-group spline evaluation at one time.
///
///     ControlVertexJacobian<Rows, Dof, Order>
///         Jacobian of some quantity (Rows numbers) with respect to the O active control vertices in
///         the left chart g_k = exp(φ_k) ḡ_k (Section III.D, Eq. 13): blocks[j] = ∂out/∂φ_{first_vertex + j}
///         (Rows × Dof), every other control vertex has a zero block. Fixed size: no heap allocation.
///     SplineRequest
///         what LieSpline::evaluate computes: time derivatives 1 … derivatives and Jacobians of the
///         value (jacobians ≥ 0) and of the time derivatives 1 … jacobians.
///     LieSplineEvaluation<G, Order>
///         everything at one t, so callers that need several quantities compute the basis, the
///         factors r_{i,j} = exp(β_{i,j} φ_{s(i)+j}) (Eq. 12) and their products once.
#pragma once

#include <array>

#include <Eigen/Core>

#include "ctopt/lie/lie_group.hpp"

namespace ctopt {

/// Jacobian with respect to the O active control vertices (left chart, Section III.D):
/// blocks[j] = ∂out/∂φ_{first_vertex + j}.
template <int Rows, int Dof, int Order>
struct ControlVertexJacobian {
  using Block = Eigen::Matrix<double, Rows, Dof>;  ///< one block ∂out/∂φ (Rows × Dof)
  int first_vertex = 0;             ///< 0-based index of the control vertex of blocks[0]
  std::array<Block, Order> blocks;  ///< blocks[j]: Jacobian w.r.t. control vertex first_vertex + j

  /// Sets every block to zero.
  void set_zero() {
    for (Block& b : blocks) b.setZero();
  }
};

/// Selects what LieSpline::evaluate computes besides the value.
struct SplineRequest {
  /// Time derivatives 1 … derivatives of the value in the ambient algebra (0 … 3, Eq. 15–17).
  int derivatives = 0;
  /// −1: no Jacobians; 0: Jacobians of the value (tangent chart and ambient, Eq. 18);
  /// 1, 2 or 3: also of the time derivatives 1 … jacobians (ambient, Eq. 25–26 and the third
  /// derivative of Eq. 17). Values ≥ 1 imply derivatives ≥ jacobians.
  int jacobians = -1;
};

/// The value, time derivatives and requested Jacobians of a LieSpline<G, Order> at one time t.
template <LieGroup G, int Order>
struct LieSplineEvaluation {
  using Ambient = typename G::Ambient;  ///< coordinates of an element in the ambient algebra A (kAmbientDim)
  /// Jacobian of the value in the left chart.
  using TangentJacobian = ControlVertexJacobian<G::kDof, G::kDof, Order>;
  /// Jacobian of the value and the time derivatives in ambient coordinates.
  using AmbientJacobian = ControlVertexJacobian<G::kAmbientDim, G::kDof, Order>;

  double t = 0.0;              ///< evaluation time
  int first_vertex = 0;        ///< s(i): 0-based index of the first of the O active vertices
  int num_derivatives = 0;     ///< derivatives[1 … num_derivatives] are valid
  int num_jacobians = -1;      ///< J_value_phi / J_derivative[0 … num_jacobians] are valid
  G value = G::identity();     ///< g(t) (Eq. 12)
  /// derivatives[k] = d^k/dt^k g(t) in ambient coordinates (derivatives[0] = value coefficients).
  std::array<Ambient, 4> derivatives;
  /// Jacobian in the tangent chart of the value: g(t; φ) = exp(J φ) g(t) + O(φ²).
  TangentJacobian J_value_phi;
  /// J_derivative[k] = ∂/∂φ (d^k/dt^k g(t)) in ambient coordinates, k = 0 (value, Eq. 18), 1, 2, 3.
  std::array<AmbientJacobian, 4> J_derivative;
};

}  // namespace ctopt
