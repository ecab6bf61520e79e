/// \file
/// ctopt/spline/lie_spline_impl.hpp — member definitions of LieSpline (include only to instantiate).
///
/// ctopt's own translation units (src/lie_spline_*.cc) explicitly instantiate LieSpline for its
/// groups and orders 2 … 16. Include this header only to instantiate LieSpline for another group.
///
/// Algorithm (one time t, s = first_vertex, factors r_j = exp(β_j φ_{s+j}), j = 1 … O−1):
///  * Value: the group product g_s r_1 ⋯ r_{O−1} (Eq. 12).
///  * Time derivatives (Eq. 15–17): with Φ_j = V φ_{s+j} ∈ A (commutes with r_j),
///      ṙ_j = β̇ Φ r,  r̈_j = (β̇² Φ² + β̈ Φ) r,  r⃛_j = (β̇³ Φ³ + 3 β̇ β̈ Φ² + β⃛ Φ) r,
///    and the prefix products P_j = g_s r_1 ⋯ r_j are differentiated with the Leibniz rule
///    P_j^(k) = Σ_m C(k, m) P_{j−1}^(m) r_j^(k−m) (this is Eq. 15 evaluated left to right).
///  * Tangent Jacobian of the value: perturbing r_j to exp(ε) r_j moves the value to
///    exp(C(P_{j−1}) ε) g(t); ε = S(β_j φ) β_j δφ_{s+j} (Eq. 24a in the tangent chart) and
///    δφ_k = L(d_k) C(g_{k−1}⁻¹)(δ_k − δ_{k−1}) (Eq. 22/24b). The ambient Jacobian is g^R V J (Eq. 19).
///  * Ambient Jacobians of the derivatives (Eq. 25/26): the same Leibniz recursion applied to the
///    Jacobians, with ∂r_j = r_j^R V S β ∂φ, ∂ṙ_j = β̇ (r_j^R V ∂φ + Φ^L ∂r_j),
///    ∂r̈_j = r_j^R (β̇² (Φ^L + Φ^R) + β̈) V ∂φ + (β̇² Φ² + β̈ Φ)^L ∂r_j,
///    ∂r⃛_j = r_j^R (β̇³ ((Φ²)^L + Φ^L Φ^R + (Φ²)^R) + 3 β̇ β̈ (Φ^L + Φ^R) + β⃛) V ∂φ
///           + (β̇³ Φ³ + 3 β̇ β̈ Φ² + β⃛ Φ)^L ∂r_j.
#pragma once

#include <array>
#include <cmath>
#include <string>
#include <utility>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/spline/angular_velocity.hpp"
#include "ctopt/spline/basis.hpp"
#include "ctopt/spline/lie_spline.hpp"

namespace ctopt {

namespace detail {
inline constexpr double kBinomial[4][4] = {{1, 0, 0, 0}, {1, 1, 0, 0}, {1, 2, 1, 0}, {1, 3, 3, 1}};

/// The time derivatives rd[n] = r^(n), n = 0 … nd, of a factor r = exp(β φ) of the product, with
/// Φ = V φ (returned in Phi, 0 if nd = 0) and b1, b2, b3 = β̇, β̈, β⃛ (Eq. 15–17):
/// ṙ = β̇ Φ r, r̈ = (β̇² Φ² + β̈ Φ) r, r⃛ = (β̇³ Φ³ + 3 β̇ β̈ Φ² + β⃛ Φ) r.
template <LieGroup G>
void factor_time_derivatives(const typename G::Tangent& phi, const G& r, double b1, double b2, double b3, int nd,
                             std::array<typename G::Ambient, 4>& rd, typename G::Ambient& Phi) {
  using Ambient = typename G::Ambient;
  rd[0] = r.coeffs();
  Ambient Phi_r = Ambient::Zero(), PhiPhi_r = Ambient::Zero();
  if (nd >= 1) {
    Phi = G::hat(phi);
    Phi_r = G::algebra_product(Phi, rd[0]);
    rd[1] = b1 * Phi_r;
  }
  if (nd >= 2) {
    PhiPhi_r = G::algebra_product(Phi, Phi_r);
    rd[2] = b1 * b1 * PhiPhi_r + b2 * Phi_r;
  }
  if (nd >= 3) {
    const Ambient PhiPhiPhi_r = G::algebra_product(Phi, PhiPhi_r);
    rd[3] = b1 * b1 * b1 * PhiPhiPhi_r + 3.0 * b1 * b2 * PhiPhi_r + b3 * Phi_r;
  }
}

/// dr[n] = ∂r^(n)/∂φ, n = 0 … nj (1 ≤ nj ≤ 3), of the factor r (r0 = its coefficients, Phi = V φ,
/// S_beta = β S(β φ)), before the chain through φ = log d (Eq. 25/26; the header comment).
template <LieGroup G>
std::array<Eigen::Matrix<double, G::kAmbientDim, G::kDof>, 4> factor_derivative_jacobians(
    const typename G::Ambient& r0, const typename G::Ambient& Phi, const typename G::TangentMatrix& S_beta, double b1,
    double b2, double b3, int nj) {
  using Ambient = typename G::Ambient;
  using AmbientMatrix = typename G::AmbientMatrix;
  using AmbientBlock = Eigen::Matrix<double, G::kAmbientDim, G::kDof>;
  const typename G::VMatrix V = G::V();
  const AmbientMatrix rR = G::right_matrix(r0);
  const AmbientMatrix PhiL = G::left_matrix(Phi);
  std::array<AmbientBlock, 4> dr;
  const AmbientBlock rRV = rR * V;
  dr[0] = rRV * S_beta;
  dr[1] = b1 * (rRV + PhiL * dr[0]);
  if (nj >= 2) {
    const AmbientMatrix PhiR = G::right_matrix(Phi);
    const Ambient PhiPhi = G::algebra_product(Phi, Phi);
    const Ambient M = b1 * b1 * PhiPhi + b2 * Phi;
    dr[2] = rR * ((b1 * b1) * (PhiL + PhiR) * V + b2 * V) + G::left_matrix(M) * dr[0];
    if (nj >= 3) {
      const Ambient M3 = b1 * b1 * b1 * G::algebra_product(Phi, PhiPhi) + 3.0 * b1 * b2 * PhiPhi + b3 * Phi;
      const AmbientMatrix cubic = G::left_matrix(PhiPhi) + PhiL * PhiR + G::right_matrix(PhiPhi);
      dr[3] = rR * (((b1 * b1 * b1) * cubic + (3.0 * b1 * b2) * (PhiL + PhiR)) * V + b3 * V) +
              G::left_matrix(M3) * dr[0];
    }
  }
  return dr;
}

/// One step j of the Leibniz recursion for the Jacobians of the prefix derivatives (Eq. 25/26):
/// JP[k].blocks[l] = ∂P_j^(k)/∂φ_{s+l}, k = 0 … nj, l = 0 … j, from those of P_{j−1} (P: its
/// derivatives), the factor's derivatives rd and dr_phi[n] = ∂r^(n)/∂φ_{s+j} (minus for s+j−1).
template <LieGroup G, class Jacobian>
void leibniz_jacobian_step(int j, int nj, const std::array<typename G::Ambient, 4>& rd,
                           const std::array<typename G::Ambient, 4>& P,
                           const std::array<Eigen::Matrix<double, G::kAmbientDim, G::kDof>, 4>& dr_phi,
                           std::array<Jacobian, 4>& JP) {
  using AmbientMatrix = typename G::AmbientMatrix;
  using AmbientBlock = Eigen::Matrix<double, G::kAmbientDim, G::kDof>;
  std::array<AmbientMatrix, 4> rdR, PL;
  for (int n = 0; n <= nj; ++n) {
    rdR[n] = G::right_matrix(rd[n]);
    PL[n] = G::left_matrix(P[n]);
  }
  // Descending k so JP[m] for m < k still holds the previous prefix (m ≤ k is read).
  for (int k = nj; k >= 0; --k) {
    for (int l = 0; l <= j; ++l) {
      AmbientBlock acc = AmbientBlock::Zero();
      for (int m = 0; m <= k; ++m) {
        const double c = kBinomial[k][m];
        if (l < j) acc.noalias() += c * (rdR[k - m] * JP[m].blocks[l]);
        if (l == j) acc.noalias() += c * (PL[m] * dr_phi[k - m]);
        if (l == j - 1) acc.noalias() -= c * (PL[m] * dr_phi[k - m]);
      }
      JP[k].blocks[l] = acc;
    }
  }
}

/// P[k] ← Σ_m C(k, m) P[m] r^(k−m), k = nd … 1: the derivatives of the prefix product times the
/// factor (descending k reads the old P[m], m ≤ k; P[0] is set by the caller).
template <LieGroup G>
void advance_prefix_derivatives(int nd, const std::array<typename G::Ambient, 4>& rd,
                                std::array<typename G::Ambient, 4>& P) {
  using Ambient = typename G::Ambient;
  for (int k = nd; k >= 1; --k) {
    Ambient acc = Ambient::Zero();
    for (int m = 0; m <= k; ++m) acc += kBinomial[k][m] * G::algebra_product(P[m], rd[k - m]);
    P[k] = acc;
  }
}

}  // namespace detail

template <LieGroup G, int Order>
LieSpline<G, Order>::LieSpline(KnotSequence knots, std::vector<G> control_vertices)
    : knots_(std::move(knots)), vertices_(std::move(control_vertices)) {
  detail::check_knot_order(knots_, Order, "LieSpline");
  const int expected = knots_.num_control_vertices();
  if (static_cast<int>(vertices_.size()) != expected) {
    throw InvalidArgument("LieSpline: " + std::to_string(vertices_.size()) +
                          " control vertices given, expected K = I - O = " +
                          std::to_string(expected) + " for " +
                          std::to_string(knots_.num_knots()) + " knots of order " +
                          std::to_string(Order));
  }
  phi_.assign(vertices_.size(), Tangent::Zero());
  dphi_.assign(vertices_.size(), TangentMatrix::Identity());
  for (int k = 0; k < expected; ++k) {
    if (!all_finite(vertices_[static_cast<std::size_t>(k)].coeffs())) {
      throw InvalidArgument("LieSpline: control vertex " + std::to_string(k) + " " +
                            format_values(vertices_[static_cast<std::size_t>(k)].coeffs()) +
                            " has a non-finite coefficient");
    }
    if (k > 0) {
      compute_difference(k, vertices_[static_cast<std::size_t>(k - 1)],
                         vertices_[static_cast<std::size_t>(k)], phi_[static_cast<std::size_t>(k)],
                         dphi_[static_cast<std::size_t>(k)]);
    }
  }
}

template <LieGroup G, int Order>
void LieSpline<G, Order>::compute_difference(int k, const G& previous, const G& current,
                                             Tangent& phi, TangentMatrix& dphi) const {
  const G d = previous.between(current);
  try {
    phi = d.log();
    dphi = d.log_jacobian() * previous.inverse().adjoint();
  } catch (const DomainError& e) {
    throw InvalidArgument("LieSpline: log(g_{k-1}^-1 g_k) is undefined for control vertices " +
                          std::to_string(k - 1) + " and " + std::to_string(k) + " (" +
                          std::string(G::kName) + " coefficients " + format_values(d.coeffs()) +
                          "); expected consecutive vertices close enough for the logarithm: " +
                          e.what());
  }
  if (!all_finite(phi) || !all_finite(dphi)) {
    throw InvalidArgument("LieSpline: log(g_{k-1}^-1 g_k) is not finite for control vertices " +
                          std::to_string(k - 1) + " and " + std::to_string(k) + " (" +
                          std::string(G::kName) + " coefficients " + format_values(d.coeffs()) +
                          ")");
  }
}

template <LieGroup G, int Order>
const G& LieSpline<G, Order>::control_vertex(int k) const {
  if (k < 0 || k >= num_control_vertices()) {
    throw InvalidArgument("LieSpline::control_vertex: index " + std::to_string(k) +
                          " is out of range, expected 0.." +
                          std::to_string(num_control_vertices() - 1));
  }
  return vertices_[static_cast<std::size_t>(k)];
}

template <LieGroup G, int Order>
void LieSpline<G, Order>::set_control_vertex(int k, const G& g) {
  const int K = num_control_vertices();
  if (k < 0 || k >= K) {
    throw InvalidArgument("LieSpline::set_control_vertex: index " + std::to_string(k) +
                          " is out of range, expected 0.." + std::to_string(K - 1));
  }
  if (!all_finite(g.coeffs())) {
    throw InvalidArgument("LieSpline::set_control_vertex: control vertex " + std::to_string(k) +
                          " " + format_values(g.coeffs()) + " has a non-finite coefficient");
  }
  Tangent phi_here = phi_[static_cast<std::size_t>(k)], phi_next = Tangent::Zero();
  TangentMatrix dphi_here = dphi_[static_cast<std::size_t>(k)], dphi_next;
  if (k > 0) compute_difference(k, vertices_[static_cast<std::size_t>(k - 1)], g, phi_here, dphi_here);
  if (k + 1 < K) {
    compute_difference(k + 1, g, vertices_[static_cast<std::size_t>(k + 1)], phi_next, dphi_next);
  }
  vertices_[static_cast<std::size_t>(k)] = g;
  phi_[static_cast<std::size_t>(k)] = phi_here;
  dphi_[static_cast<std::size_t>(k)] = dphi_here;
  if (k + 1 < K) {
    phi_[static_cast<std::size_t>(k + 1)] = phi_next;
    dphi_[static_cast<std::size_t>(k + 1)] = dphi_next;
  }
}

template <LieGroup G, int Order>
const typename LieSpline<G, Order>::Tangent& LieSpline<G, Order>::log_difference(int k) const {
  if (k < 1 || k >= num_control_vertices()) {
    throw InvalidArgument("LieSpline::log_difference: index " + std::to_string(k) +
                          " is out of range, expected 1.." +
                          std::to_string(num_control_vertices() - 1));
  }
  return phi_[static_cast<std::size_t>(k)];
}

template <LieGroup G, int Order>
typename LieSpline<G, Order>::Evaluation LieSpline<G, Order>::evaluate(double t,
                                                                       SplineRequest request) const {
  Evaluation out;
  evaluate(t, request, out);
  return out;
}

template <LieGroup G, int Order>
void LieSpline<G, Order>::evaluate(double t, SplineRequest request, Evaluation& out) const {
  using AmbientBlock = Eigen::Matrix<double, G::kAmbientDim, G::kDof>;
  if (request.derivatives < 0 || request.derivatives > 3 || request.jacobians < -1 ||
      request.jacobians > 3) {
    throw InvalidArgument("LieSpline::evaluate: request derivatives = " +
                          std::to_string(request.derivatives) + ", jacobians = " +
                          std::to_string(request.jacobians) +
                          ", expected derivatives in 0..3 and jacobians in -1..3");
  }
  const int nd = std::max(request.derivatives, request.jacobians);  // derivatives to compute
  const int nj = request.jacobians;                                  // -1 … 3
  const CumulativeBasisValues<Order> basis = cumulative_basis<Order>(knots_, t);
  const int s = basis.first_vertex;
  const auto& beta = basis.beta;

  out.t = t;
  out.first_vertex = s;
  out.num_derivatives = nd;
  out.num_jacobians = nj;

  const G& g_s = vertices_[static_cast<std::size_t>(s)];
  G value = g_s;
  std::array<Ambient, 4> P;  // P[k] = k-th derivative of the prefix product
  P[0] = g_s.coeffs();
  for (int k = 1; k <= nd; ++k) P[k].setZero();

  // Jacobian state.
  if (nj >= 0) {
    out.J_value_phi.first_vertex = s;
    out.J_value_phi.set_zero();
    out.J_value_phi.blocks[0].setIdentity();
  }
  // JP[k].blocks[l]: ∂P^(k)/∂φ_{s+l} for the derivative recursion (only when nj ≥ 1).
  std::array<AmbientJacobian, 4>& JP = out.J_derivative;
  if (nj >= 1) {
    for (int k = 0; k <= nj; ++k) {
      JP[k].first_vertex = s;
      JP[k].set_zero();
    }
    JP[0].blocks[0] = G::right_matrix(g_s.coeffs()) * G::V();
  }

  for (int j = 1; j < Order; ++j) {
    const Tangent& phi = phi_[static_cast<std::size_t>(s + j)];
    const Tangent v = beta(j, 0) * phi;
    const G r = G::exp(v);
    const double b1 = beta(j, 1), b2 = beta(j, 2), b3 = beta(j, 3);
    std::array<Ambient, 4> rd;  // time derivatives of the factor r_j
    Ambient Phi = Ambient::Zero();
    detail::factor_time_derivatives<G>(phi, r, b1, b2, b3, nd, rd, Phi);

    // Tangent Jacobian of the value: uses the prefix value before multiplying by r_j.
    TangentMatrix S_beta = TangentMatrix::Zero();
    if (nj >= 0) {
      S_beta = beta(j, 0) * G::exp_jacobian(v);
      const TangentMatrix T = value.adjoint() * S_beta * dphi_[static_cast<std::size_t>(s + j)];
      out.J_value_phi.blocks[j] += T;
      out.J_value_phi.blocks[j - 1] -= T;
    }

    // Ambient Jacobians of the time derivatives (Leibniz recursion over the prefix products).
    if (nj >= 1) {
      // ∂r_j^(n)/∂φ_{s+j}, chained through φ = log d by dphi.
      const std::array<AmbientBlock, 4> dr = detail::factor_derivative_jacobians<G>(rd[0], Phi, S_beta, b1, b2, b3, nj);
      const TangentMatrix& dphi = dphi_[static_cast<std::size_t>(s + j)];
      std::array<AmbientBlock, 4> dr_phi;  // ∂r_j^(n)/∂φ_{vertex s+j}; minus for vertex s+j−1
      for (int n = 0; n <= nj; ++n) dr_phi[n] = dr[n] * dphi;
      detail::leibniz_jacobian_step<G>(j, nj, rd, P, dr_phi, JP);
    }

    detail::advance_prefix_derivatives<G>(nd, rd, P);
    value = value * r;
    P[0] = value.coeffs();
  }

  out.value = value;
  out.derivatives[0] = value.coeffs();
  for (int k = 1; k <= nd; ++k) out.derivatives[k] = P[k];
  if (nj >= 0) {
    // Ambient value Jacobian from the tangent one: ∂g = (V J φ) g = g^R V J φ (Eq. 19).
    out.J_derivative[0].first_vertex = s;
    const AmbientBlock gRV = G::right_matrix(value.coeffs()) * G::V();
    for (int l = 0; l < Order; ++l) {
      out.J_derivative[0].blocks[l].noalias() = gRV * out.J_value_phi.blocks[l];
    }
  }
}

template <LieGroup G, int Order>
G LieSpline<G, Order>::value(double t) const {
  const CumulativeBasisValues<Order> basis = cumulative_basis<Order>(knots_, t);
  const int s = basis.first_vertex;
  G g = vertices_[static_cast<std::size_t>(s)];
  for (int j = 1; j < Order; ++j) {
    g = g * G::exp(basis.beta(j, 0) * phi_[static_cast<std::size_t>(s + j)]);
  }
  return g;
}

template <LieGroup G, int Order>
typename LieSpline<G, Order>::Ambient LieSpline<G, Order>::derivative(double t, int k) const {
  if (k < 0 || k > 3) {
    throw InvalidArgument("LieSpline::derivative: derivative order " + std::to_string(k) +
                          " is not supported, expected 0..3");
  }
  Evaluation e;
  evaluate(t, SplineRequest{k, -1}, e);
  return e.derivatives[k];
}

template <LieGroup G, int Order>
typename LieSpline<G, Order>::TangentJacobian LieSpline<G, Order>::J_value_phi(double t) const {
  Evaluation e;
  evaluate(t, SplineRequest{0, 0}, e);
  return e.J_value_phi;
}

template <LieGroup G, int Order>
typename LieSpline<G, Order>::AmbientJacobian LieSpline<G, Order>::J_value_ambient_phi(
    double t) const {
  Evaluation e;
  evaluate(t, SplineRequest{0, 0}, e);
  return e.J_derivative[0];
}

template <LieGroup G, int Order>
typename LieSpline<G, Order>::AmbientJacobian LieSpline<G, Order>::J_derivative_phi(double t,
                                                                                    int k) const {
  if (k < 0 || k > 3) {
    throw InvalidArgument("LieSpline::J_derivative_phi: derivative order " + std::to_string(k) +
                          " is not supported, expected 0..3");
  }
  Evaluation e;
  evaluate(t, SplineRequest{k, k}, e);
  return e.J_derivative[k];
}

// The S3-only members below guard their bodies with `if constexpr` although their `requires`
// clauses already exclude every other group: C++20 says an explicit instantiation definition
// (`template class LieSpline<SO3, 4>;` in lie_spline_*.cc) skips members whose constraints are not
// satisfied, and g++ does so, but clang 14 instantiates them anyway and would fail on the S3-only
// calls. With the guard the library also builds with clang (the libFuzzer build, tests/fuzz).
template <LieGroup G, int Order>
Eigen::Vector3d LieSpline<G, Order>::angular_velocity_body(double t) const
  requires std::same_as<G, S3>
{
  if constexpr (std::same_as<G, S3>) {
    return ctopt::angular_velocity_body(evaluate(t, SplineRequest{1, -1}));
  } else {
    __builtin_unreachable();  // excluded by the requires clause (see the note above)
  }
}

template <LieGroup G, int Order>
Eigen::Vector3d LieSpline<G, Order>::angular_velocity_inertial(double t) const
  requires std::same_as<G, S3>
{
  if constexpr (std::same_as<G, S3>) {
    return ctopt::angular_velocity_inertial(evaluate(t, SplineRequest{1, -1}));
  } else {
    __builtin_unreachable();  // excluded by the requires clause (see the note above)
  }
}

template <LieGroup G, int Order>
Eigen::Vector3d LieSpline<G, Order>::angular_acceleration_body(double t) const
  requires std::same_as<G, S3>
{
  if constexpr (std::same_as<G, S3>) {
    return ctopt::angular_acceleration_body(evaluate(t, SplineRequest{2, -1}));
  } else {
    __builtin_unreachable();  // excluded by the requires clause (see the note above)
  }
}

template <LieGroup G, int Order>
typename LieSpline<G, Order>::Vector3Jacobian LieSpline<G, Order>::J_omega_body_phi(double t) const
  requires std::same_as<G, S3>
{
  if constexpr (std::same_as<G, S3>) {
    return ctopt::J_omega_body_phi(evaluate(t, SplineRequest{1, 1}));
  } else {
    __builtin_unreachable();  // excluded by the requires clause (see the note above)
  }
}

template <LieGroup G, int Order>
typename LieSpline<G, Order>::Vector3Jacobian LieSpline<G, Order>::J_omega_inertial_phi(
    double t) const
  requires std::same_as<G, S3>
{
  if constexpr (std::same_as<G, S3>) {
    return ctopt::J_omega_inertial_phi(evaluate(t, SplineRequest{1, 1}));
  } else {
    __builtin_unreachable();  // excluded by the requires clause (see the note above)
  }
}

template <LieGroup G, int Order>
typename LieSpline<G, Order>::Vector3Jacobian LieSpline<G, Order>::J_alpha_body_phi(double t) const
  requires std::same_as<G, S3>
{
  if constexpr (std::same_as<G, S3>) {
    return ctopt::J_alpha_body_phi(evaluate(t, SplineRequest{2, 2}));
  } else {
    __builtin_unreachable();  // excluded by the requires clause (see the note above)
  }
}

}  // namespace ctopt
