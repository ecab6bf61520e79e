/// \file
/// ctopt/lie/lie_group.hpp — the LieGroup concept and the conventions shared by every group.
///
/// Setting (seed paper, Section III.C, Assumption 1): a Lie group G is embedded in a unital
/// associative R-algebra A (quaternions H for S3, 3x3 matrices for SO(3), 4x4 matrices for SE(3),
/// the algebra R ⊕ Rⁿ with (a, x)(b, y) = (ab, ay + bx) for the additive group Rⁿ). Every group
/// element is stored by its coordinates in A's default basis (`Ambient`, kAmbientDim numbers), and
/// the Lie algebra g ⊂ A is parametrized by coordinates φ ∈ R^kDof (`Tangent`) with respect to a
/// fixed basis B_g.
///
/// Conventions (the same for every group; see also docs/CONVENTIONS.md):
///  * Chart. A group-valued design variable ḡ is perturbed on the left, g(φ) = exp(B_g φ) ḡ
///    (Eq. 13, Section III.D, Algorithm 1 line 7). Every Jacobian with respect to a group element
///    in ctopt is taken in this chart, at φ = 0.
///  * Jacobian names follow manif: J_out_in is ∂out/∂in, e.g. J_omega_phi.
///  * exp_jacobian S(v): the Jacobian of Φ_{exp(v)}⁻¹ ∘ exp at v, i.e.
///        exp(v + δ) = exp(S(v) δ + O(δ²)) exp(v).
///    In the left chart this is S(v) = Σ_k ad_v^k / (k+1)!. The paper prints Eq. (21) and, for S3,
///    Eq. (39)/(40) with the alternating signs (-1)^k, which is the Jacobian of the right chart
///    exp(v)⁻¹ exp(v + δ); with the paper's own left update the odd powers change sign. ctopt uses
///    the left-chart form throughout, and the tests check it against finite differences.
///  * log_jacobian L(g): the Jacobian of log ∘ Φ_g at 0, i.e. log(exp(δ) g) = log g + L(g) δ + O(δ²).
///    L(g) = S(log g)⁻¹ (Section III.F.2).
///  * adjoint C(g) = W g^L (g⁻¹)^R V (Eq. 23): the matrix of φ ↦ log(g exp(φ) g⁻¹) at 0, so
///    g exp(φ) = exp(C(g) φ) g.
///  * a^L and a^R are the matrices of left and right multiplication by a in A (Eq. 28):
///    coeffs(a b) = a^L coeffs(b) = b^R coeffs(a).
///  * V (kAmbientDim × kDof) maps tangent coordinates into A (the Jacobian of exp at 0, Eq. 19/30);
///    W (kDof × kAmbientDim) is the Jacobian of log at the identity, W V = 1 (Eq. 30).
///  * exp_jacobian_inverse(v) = S(v)⁻¹ = L(exp v) for v inside the injectivity radius.
///  * Construction from data is checked: from_coeffs(a, tolerance) throws ctopt::InvalidArgument naming
///    the value (non-finite entries, off the group by more than tolerance); project(a) returns the
///    nearest element for users who want it. exp throws ctopt::InvalidArgument on non-finite input;
///    log throws ctopt::DomainError where it is undefined (S3 at q = −1).
///
/// Models (one header each; docs/CONVENTIONS.md lists every group's coordinates):
///
///     ctopt/lie/s3.hpp   S3       unit quaternions [ε; η] in H                    (closed forms)
///     ctopt/lie/so3.hpp  SO3      rotation matrices in R^{3×3}, column-major       (closed forms)
///     ctopt/lie/rn.hpp   Rn<N>    (Rⁿ, +) as {[x; 1]} in R ⊕ Rⁿ; R1, R2, R3        (closed forms)
///     ctopt/lie/se3.hpp  SE3      rigid motions in R^{4×4}, tangent [ρ; θ]         (generic path)
///     ctopt/lie/s1.hpp   S1       unit complex numbers [y; x] in C                 (generic path)
///
/// A group that supplies only exp, log, ad and the algebra product gets the rest from
/// ctopt/lie/generic_jacobians.hpp (the CRTP mixin GenericJacobians and free functions such as
/// series_exp_jacobian<G> and ambient_adjoint<G>).
#pragma once

#include <concepts>
#include <string_view>

#include <Eigen/Core>

namespace ctopt {

/// A Lie group in the ambient-algebra setting of the seed paper (Assumption 1). See the header
/// comment above for the chart and Jacobian conventions every model must follow.
template <class G>
concept LieGroup = requires(const G g, const typename G::Tangent v, const typename G::Ambient a) {
  { G::kAmbientDim } -> std::convertible_to<int>;
  { G::kDof } -> std::convertible_to<int>;
  { G::kName } -> std::convertible_to<std::string_view>;
  { G::identity() } -> std::same_as<G>;
  { G::from_coeffs(a) } -> std::same_as<G>;
  { G::project(a) } -> std::same_as<G>;
  { g.coeffs() } -> std::convertible_to<typename G::Ambient>;
  { g * g } -> std::same_as<G>;
  { g.inverse() } -> std::same_as<G>;
  { g.between(g) } -> std::same_as<G>;
  { G::exp(v) } -> std::same_as<G>;
  { g.log() } -> std::same_as<typename G::Tangent>;
  { G::algebra_identity() } -> std::convertible_to<typename G::Ambient>;
  { G::algebra_product(a, a) } -> std::convertible_to<typename G::Ambient>;
  { G::left_matrix(a) } -> std::convertible_to<typename G::AmbientMatrix>;
  { G::right_matrix(a) } -> std::convertible_to<typename G::AmbientMatrix>;
  { G::V() } -> std::convertible_to<typename G::VMatrix>;
  { G::W() } -> std::convertible_to<typename G::WMatrix>;
  { G::hat(v) } -> std::convertible_to<typename G::Ambient>;
  { G::ad(v) } -> std::convertible_to<typename G::TangentMatrix>;
  { G::exp_jacobian(v) } -> std::convertible_to<typename G::TangentMatrix>;
  { G::exp_jacobian_inverse(v) } -> std::convertible_to<typename G::TangentMatrix>;
  { g.log_jacobian() } -> std::convertible_to<typename G::TangentMatrix>;
  { g.adjoint() } -> std::convertible_to<typename G::TangentMatrix>;
};

/// exp(φ) and its left-chart Jacobian S(φ) together: the group's fused G::exp_with_jacobian if it
/// has one (S3: one sin and one cos for both), otherwise G::exp and G::exp_jacobian.
template <LieGroup G>
G exp_with_jacobian(const typename G::Tangent& phi, typename G::TangentMatrix& jacobian) {
  if constexpr (requires { G::exp_with_jacobian(phi, jacobian); }) {
    return G::exp_with_jacobian(phi, jacobian);
  } else {
    jacobian = G::exp_jacobian(phi);
    return G::exp(phi);
  }
}

/// Type aliases every group model declares, given its ambient and tangent dimensions.
template <int AmbientDim, int Dof>
struct LieGroupTypes {
  static constexpr int kAmbientDim = AmbientDim;  ///< dim A: coordinates of an element in A
  static constexpr int kDof = Dof;                ///< dim G: tangent (Lie algebra) coordinates
  /// Coordinates of an element in the ambient algebra A (kAmbientDim).
  using Ambient = Eigen::Matrix<double, AmbientDim, 1>;
  using Tangent = Eigen::Matrix<double, Dof, 1>;  ///< tangent (Lie algebra) coordinates φ (kDof)
  /// A linear map of A, e.g. left_matrix(a), right_matrix(a) (kAmbientDim²).
  using AmbientMatrix = Eigen::Matrix<double, AmbientDim, AmbientDim>;
  /// A linear map of the tangent space, e.g. ad(φ), S(φ) (kDof²).
  using TangentMatrix = Eigen::Matrix<double, Dof, Dof>;
  /// V: tangent coordinates to the algebra, hat(φ) = V φ (kAmbientDim × kDof).
  using VMatrix = Eigen::Matrix<double, AmbientDim, Dof>;
  /// W: algebra to tangent coordinates, the left inverse of V (kDof × kAmbientDim).
  using WMatrix = Eigen::Matrix<double, Dof, AmbientDim>;
};

}  // namespace ctopt
