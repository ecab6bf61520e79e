// ctopt/expr/spline_kernel.hpp — a Lie-group spline at one time t, evaluated from the O active
// control vertices given as values (the solver's current or trial parameters), with Jacobians.
//
// ctopt::LieSpline evaluates from its own stored control vertices; a residual block must evaluate
// at the parameter values the solver passes in, without heap allocation, so the spline leaves of
// ctopt::expr use this kernel, which takes the O vertices g_0 … g_{O−1} = g_{s(i)} … g_i and the
// cumulative basis β (cumulative_basis<O>(knots, t), computed once when the residual is built).
//
// Math (Eq. 12 and its time derivatives; left chart exp(δ) g everywhere):
//   d_j = g_{j−1}⁻¹ g_j,  φ_j = log d_j,  r_j = exp(β_j φ_j),  P_0 = g_0,  P_j = P_{j−1} r_j,  g = P_{O−1};
//   body rate w with ġ g⁻¹ = w (as algebra element):   w = Σ_j β̇_j a_j,   a_j = Ad(P_{j−1}) φ_j;
//   its derivative:  ẇ = Σ_j (β̈_j a_j + β̇_j ad(w_{j−1}) a_j),  w_{j−1} = Σ_{i<j} β̇_i a_i;
//   S3 (q = q_BI): ω_b = −2 w (Eq. 36), α_b = −2 ẇ (Eq. 37), ω_a = C(q)ᵀ ω_b (Eq. 35);
//   ambient derivatives ġ = w g, g̈ = (ẇ + w w) g (products in the algebra).
// Jacobians are first formed with respect to the generalized inputs (δ_0, dφ_1, …, dφ_{O−1}):
//   value:  ε_g = δ_0 + Σ_j T_j dφ_j,  T_j = Ad(P_{j−1}) S(β_j φ_j) β_j  (left-chart S, Eq. 21/39);
//   da_j = Ad(P_{j−1}) dφ_j − ad(a_j) ε_{P_{j−1}};  dw = Σ β̇_j da_j;  dẇ = Σ K_j da_j with
//   K_j = β̈_j 1 + β̇_j ad(w_{j−1}) − β̇_j Σ_{i>j} β̇_i ad(a_i),
// and then mapped to the vertices with dφ_j = M_j (δ_j − δ_{j−1}), M_j = L(d_j) Ad(g_{j−1}⁻¹)
// (Eq. 22/24b). The cost is O(O) small matrix products per quantity. Time derivatives of order 3
// are not provided for group splines (Rⁿ splines: see vector_spline.hpp).
#pragma once

#include <array>

#include <Eigen/Core>

#include "ctopt/expr/node.hpp"
#include "ctopt/lie/lie_group.hpp"

namespace ctopt::expr {

/// What a spline kernel evaluation computes: 0 value, 1 + body rate w, 2 + its derivative ẇ.
enum class SplineLevel { kValue = 0, kRate = 1, kRateDerivative = 2 };

/// One evaluation of a G-valued spline of order O at a fixed time (see header).
template <LieGroup G, int O>
struct GroupSplineKernel {
  static constexpr int D = G::kDof;
  using TM = typename G::TangentMatrix;
  using Tan = typename G::Tangent;

  G value = G::identity();
  Tan w = Tan::Zero();      ///< body rate (ġ g⁻¹ in tangent coordinates)
  Tan w_dot = Tan::Zero();  ///< its time derivative
  /// Jacobians w.r.t. the generalized inputs: [0] = δ_0, [j] = dφ_j (j ≥ 1).
  std::array<TM, O> J_value, J_w, J_w_dot;
  /// M[j] = ∂φ_j/∂δ_j = L(d_j) Ad(g_{j−1}⁻¹), j ≥ 1 (M[0] unused).
  std::array<TM, O> M;

  /// Evaluates from the O active vertices and the cumulative basis (beta(j, k) = d^k β_j / dt^k).
  /// Throws ctopt::DomainError if some d_j has no logarithm.
  void compute(const std::array<G, O>& g, const Mat<O, 4>& beta, SplineLevel level, bool jacobians) {
    const int lv = static_cast<int>(level);
    std::array<Tan, O> phi;
    std::array<Tan, O> a;
    std::array<TM, O> AdP;  // Ad(P_{j−1})
    std::array<TM, O> T;    // value Jacobian blocks
    G P = g[0];
    for (int j = 1; j < O; ++j) {
      const G d = g[j - 1].inverse() * g[j];
      phi[j] = d.log();
      const Tan v = beta(j, 0) * phi[j];
      if (jacobians) {
        TM L;
        if constexpr (requires { G::exp_jacobian_inverse(phi[j]); }) {
          L = G::exp_jacobian_inverse(phi[j]);
        } else {
          L = G::exp_jacobian(phi[j]).inverse();
        }
        M[j] = L * g[j - 1].inverse().adjoint();
      }
      AdP[j] = P.adjoint();
      if (jacobians) T[j] = AdP[j] * G::exp_jacobian(v) * beta(j, 0);
      if (lv >= 1) a[j] = AdP[j] * phi[j];
      P = P * G::exp(v);
    }
    value = P;
    if (jacobians) {
      J_value[0].setIdentity();
      for (int j = 1; j < O; ++j) J_value[j] = T[j];
    }
    if (lv == 0) return;

    // Rates.
    w.setZero();
    w_dot.setZero();
    std::array<TM, O> ad_a;
    std::array<Tan, O> w_prefix;  // w_{j−1}
    for (int j = 1; j < O; ++j) {
      w_prefix[j] = w;
      if (lv >= 2) w_dot += beta(j, 2) * a[j] + beta(j, 1) * (G::ad(w) * a[j]);
      w += beta(j, 1) * a[j];
      if (jacobians) ad_a[j] = G::ad(a[j]);
    }
    if (!jacobians) return;

    // dq = Σ_i N_i da_i  →  J[φ_m] = N_m Ad(P_{m−1}) − (Σ_{i>m} N_i ad(a_i)) T_m,  J[δ_0] = −Σ_i N_i ad(a_i).
    const auto accumulate = [&](const std::array<TM, O>& N, std::array<TM, O>& J) {
      TM Z = TM::Zero();  // Σ_{i>m} N_i ad(a_i)
      for (int m = O - 1; m >= 1; --m) {
        J[m] = N[m] * AdP[m] - Z * T[m];
        Z += N[m] * ad_a[m];
      }
      J[0] = -Z;
    };
    std::array<TM, O> N;
    for (int j = 1; j < O; ++j) N[j] = beta(j, 1) * TM::Identity();
    accumulate(N, J_w);
    if (lv >= 2) {
      TM U = TM::Zero();  // Σ_{i>j} β̇_i ad(a_i)
      for (int j = O - 1; j >= 1; --j) {
        N[j] = beta(j, 2) * TM::Identity() + beta(j, 1) * (G::ad(w_prefix[j]) - U);
        U += beta(j, 1) * ad_a[j];
      }
      accumulate(N, J_w_dot);
    }
  }

  /// Maps adjoints on the generalized inputs (gen[0] for δ_0, gen[j] for dφ_j) to the O vertices:
  /// out_0 = gen_0 − gen_1 M_1, out_k = gen_k M_k − gen_{k+1} M_{k+1}, out_{O−1} = gen_{O−1} M_{O−1}.
  template <int R>
  void to_vertices(const std::array<Adjoint<R, D>, O>& gen, std::array<Adjoint<R, D>, O>& out) const {
    out[0] = gen[0];
    for (int k = 1; k < O; ++k) {
      const Adjoint<R, D> c = gen[k] * M[k];
      out[k] = c;
      out[k - 1] -= c;
    }
  }
};

}  // namespace ctopt::expr
