/// \file
/// ctopt/spline/segment_kernel.hpp — a Lie-group spline at one time t, evaluated from the O control
/// vertices active at t, with reverse-mode Jacobians in O(O) small matrix products.
///
/// LieSpline evaluates from its own stored vertices. A residual in an optimisation must evaluate at
/// the vertex values the solver passes in, without heap allocation, and pass adjoints (rows of the
/// residual's Jacobian) back to those vertices. SegmentKernel does that for one time t: it takes the
/// O active vertices g_0 … g_{O−1} (= g_{s(i)} … g_i, 0-based as in knot_sequence.hpp) and the
/// cumulative basis β = cumulative_basis<O>(knots, t).beta, and is used by the spline leaves of
/// ctopt::expr and by anyone writing a hand-fused residual.
///
/// Forward (Eq. 12 and its time derivatives, left chart exp(δ) g everywhere):
///
///     d_j = g_{j−1}⁻¹ g_j,  φ_j = log d_j,  r_j = exp(β_j φ_j),  P_0 = g_0,  P_j = P_{j−1} r_j,  g = P_{O−1};
///     the body rate w (ġ g⁻¹ = hat(w)) and its derivatives are sums over a_j = Ad(P_{j−1}) φ_j, whose
///     own time derivative is ȧ_j = ad(w_{j−1}) a_j with the prefix rate w_{j−1} = Σ_{i<j} β̇_i a_i:
///       w  = Σ_j β̇_j a_j,
///       ẇ  = Σ_j β̈_j a_j + β̇_j ad(w_{j−1}) a_j,
///       ẅ  = Σ_j β⃛_j a_j + 2 β̈_j ad(w_{j−1}) a_j + β̇_j ad(ẇ_{j−1}) a_j + β̇_j ad(w_{j−1})² a_j
///     (ẇ_{j−1} is the prefix sum of ẇ). For S3 (q = q_BI) ω_b = −2 w (Eq. 36), α_b = −2 ẇ (Eq. 37).
///     With ξ = hat(w), ξ̇ = hat(ẇ), ξ̈ = hat(ẅ) (products in the ambient algebra A):
///       ġ = ξ g,  g̈ = (ξ̇ + ξ²) g,  g⃛ = (ξ̈ + 2 ξ̇ ξ + ξ ξ̇ + ξ³) g        (Eq. 15–17).
///
/// Backward: the linearization of the forward recursion in the generalized inputs (δ_0, dφ_1 … dφ_{O−1}),
/// with ε_j the tangent perturbation of P_j, is
///
///     da_j = Ad(P_{j−1}) dφ_j − ad(a_j) ε_{j−1},   ε_j = ε_{j−1} + T_j dφ_j,  T_j = Ad(P_{j−1}) S(β_j φ_j) β_j
///     (left-chart S, Eq. 21/39, see lie_group.hpp), dw_j = dw_{j−1} + β̇_j da_j, and the same for ẇ, ẅ
///     with the products above differentiated. backward() runs this recursion in reverse from seeds
///     (adjoints of the value, w, ẇ, ẅ: R × Dof matrices each) and maps the generalized adjoints to the
///     vertices with dφ_j = M_j (δ_j − δ_{j−1}), M_j = L(d_j) Ad(g_{j−1}⁻¹) (Eq. 22/24b). One sweep serves
///     any combination of seeds, so a residual asking for g⃛ pays one sweep, not four. seed_derivative()
///     turns an adjoint on the ambient coefficients of d^k g/dt^k into the four seeds.
///
/// Cost: forward O(O) group products (plus O(O) exp/log Jacobians when Jacobians are requested),
/// backward O(O) products of R × Dof by Dof × Dof matrices. No heap allocation.
///
/// Per-segment caching: φ_j and M_j depend only on the vertices, not on t. The second compute()
/// overload takes them from a ctopt::SegmentCache (segment_cache.hpp), computed once per solver
/// evaluation pass for the whole spline, and reads only g_0; the results are bit-identical. What
/// is left per time is exp(β_j φ_j) with its Jacobian, Ad(P_{j−1}) and the products.
///
/// Errors: compute() throws ctopt::DomainError if some g_{j−1}⁻¹ g_j has no logarithm (S3: −1) and
/// ctopt::InvalidArgument for a level outside 0 … 3; every accessor throws ctopt::InvalidArgument
/// before a successful compute() (a compute() that threw leaves the kernel in that state);
/// derivative(k) and the rate accessors throw it if the last compute() did not reach that level,
/// and backward() if compute() ran without Jacobians or a seed lies above the computed level.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

#include "ctopt/core/error.hpp"
#include "ctopt/lie/lie_group.hpp"
#include "ctopt/spline/segment_cache.hpp"

namespace ctopt {

/// How far SegmentKernel::compute goes: the value, then w, ẇ, ẅ (each level includes the ones below).
enum class SegmentLevel { kValue = 0, kRate = 1, kRateDerivative = 2, kRateSecondDerivative = 3 };

/// Adjoints (R × Dof rows) on the value (left chart), w, ẇ and ẅ of a SegmentKernel.
template <int R, int Dof>
struct SegmentSeeds {
  using Row = Eigen::Matrix<double, R, Dof>;  ///< one adjoint block (R × Dof)
  Row value = Row::Zero();                   ///< adjoint on the value's tangent perturbation ε_g
  Row rate = Row::Zero();                    ///< adjoint on w
  Row rate_derivative = Row::Zero();         ///< adjoint on ẇ
  Row rate_second_derivative = Row::Zero();  ///< adjoint on ẅ
};

/// A G-valued spline of order O at one time, from its O active control vertices (see header).
template <LieGroup G, int O>
class SegmentKernel {
  static_assert(O >= 2, "ctopt::SegmentKernel: spline order must be >= 2");

 public:
  static constexpr int kDof = G::kDof;  ///< dim G
  static constexpr int kOrder = O;      ///< the spline order O
  using Tangent = typename G::Tangent;  ///< tangent (Lie algebra) coordinates φ (kDof)
  /// A linear map of the tangent space, e.g. ad(φ), S(φ) (kDof²).
  using TangentMatrix = typename G::TangentMatrix;
  using Ambient = typename G::Ambient;  ///< coordinates of an element in the ambient algebra A (kAmbientDim)
  using Basis = Eigen::Matrix<double, O, 4>;  ///< the cumulative basis beta(j, k) = d^k β_j/dt^k (O × 4)
  template <int R>
  using Row = Eigen::Matrix<double, R, G::kDof>;  ///< an adjoint row block (R × dim G)

  /// Evaluates from the active vertices g[0 … O−1] and the cumulative basis (beta(j, k) = d^k β_j/dt^k,
  /// row 0 unused) up to `level`, storing what backward() needs if `jacobians`.
  void compute(const std::array<G, O>& g, const Basis& beta, SegmentLevel level, bool jacobians) {
    compute_impl<4, false>(g[0], &g, nullptr, beta, level, jacobians);
  }
  /// The same from the first C columns of the cumulative basis (derivatives 0 … C − 1), for a
  /// caller that keeps only what its level needs (level ≤ C − 1; throws ctopt::InvalidArgument
  /// otherwise).
  template <int C>
    requires(C >= 1 && C < 4)
  void compute(const std::array<G, O>& g, const Eigen::Matrix<double, O, C>& beta, SegmentLevel level,
               bool jacobians) {
    compute_impl<C, false>(g[0], &g, nullptr, beta, level, jacobians);
  }
  /// The same from g_0 and the increments φ_j, M_j of the pairs (j − 1, j), j = 1 … O−1, at
  /// increments[j − 1] (ctopt::SegmentCache::lookup) instead of recomputing them from g_1 … g_{O−1};
  /// the results are bit-identical to compute() on the vertices the increments were made from.
  /// `increments` must not be null (it must hold M_j if `jacobians`).
  void compute(const G& g0, const SegmentIncrement<G>* increments, const Basis& beta, SegmentLevel level,
               bool jacobians) {
    if (increments == nullptr) throw InvalidArgument("SegmentKernel::compute: null increments");
    compute_impl<4, true>(g0, nullptr, increments, beta, level, jacobians);
  }
  /// The same from the first C columns of the cumulative basis (level ≤ C − 1).
  template <int C>
    requires(C >= 1 && C < 4)
  void compute(const G& g0, const SegmentIncrement<G>* increments, const Eigen::Matrix<double, O, C>& beta,
               SegmentLevel level, bool jacobians) {
    if (increments == nullptr) throw InvalidArgument("SegmentKernel::compute: null increments");
    compute_impl<C, true>(g0, nullptr, increments, beta, level, jacobians);
  }

  /// The level of the last successful compute() (throws if there was none).
  SegmentLevel level() const {
    checked(level_, 0, "level");
    return static_cast<SegmentLevel>(level_);
  }
  /// g(t) (Eq. 12).
  const G& value() const { return checked(value_, 0, "value"); }
  /// w with ġ g⁻¹ = hat(w); S3: ω_b = −2 w (Eq. 36).
  const Tangent& rate() const { return checked(w_, 1, "rate"); }
  /// ẇ; S3: α_b = −2 ẇ (Eq. 37).
  const Tangent& rate_derivative() const { return checked(w_dot_, 2, "rate_derivative"); }
  /// ẅ; S3: the body angular jerk is −2 ẅ.
  const Tangent& rate_second_derivative() const { return checked(w_ddot_, 3, "rate_second_derivative"); }

  /// d^k g/dt^k in ambient coordinates for k = 0 … level (Eq. 15–17, see header).
  Ambient derivative(int k) const {
    check_level(k, "derivative");
    const Ambient& gc = value_.coeffs();
    if (k == 0) return gc;
    const Ambient xi = G::hat(w_);
    if (k == 1) return G::algebra_product(xi, gc);
    const Ambient xi2 = G::algebra_product(xi, xi);
    const Ambient xid = G::hat(w_dot_);
    if (k == 2) return G::algebra_product(xid + xi2, gc);
    const Ambient X = G::hat(w_ddot_) + 2.0 * G::algebra_product(xid, xi) + G::algebra_product(xi, xid) +
                      G::algebra_product(xi, xi2);
    return G::algebra_product(X, gc);
  }

  /// Adds to `seeds` the adjoint `adj` (R × kAmbientDim) on the coefficients of d^k g/dt^k, k = 0 … level:
  /// d(X g) = g^R dX + X^L g^R V ε_g with X = 1, ξ, ξ̇ + ξ², ξ̈ + 2ξ̇ξ + ξξ̇ + ξ³ and dξ = V dw, ….
  template <int R>
  void seed_derivative(int k, const Eigen::Matrix<double, R, G::kAmbientDim>& adj, SegmentSeeds<R, G::kDof>& seeds) const {
    check_level(k, "seed_derivative");
    using AM = typename G::AmbientMatrix;
    const Ambient& gc = value_.coeffs();
    const Eigen::Matrix<double, R, G::kAmbientDim> adj_gR = adj * G::right_matrix(gc);
    const auto V = G::V();
    if (k == 0) {
      seeds.value.noalias() += adj_gR * V;
      return;
    }
    const Ambient xi = G::hat(w_);
    const AM xiL = G::left_matrix(xi);
    if (k == 1) {
      seeds.rate.noalias() += adj_gR * V;
      seeds.value.noalias() += (adj_gR * xiL) * V;
      return;
    }
    const Ambient xi2 = G::algebra_product(xi, xi);
    const Ambient xid = G::hat(w_dot_);
    const AM xiR = G::right_matrix(xi);
    if (k == 2) {
      seeds.rate_derivative.noalias() += adj_gR * V;
      seeds.rate.noalias() += (adj_gR * (xiL + xiR)) * V;
      seeds.value.noalias() += (adj_gR * G::left_matrix(Ambient(xid + xi2))) * V;
      return;
    }
    const Ambient X = G::hat(w_ddot_) + 2.0 * G::algebra_product(xid, xi) + G::algebra_product(xi, xid) +
                      G::algebra_product(xi, xi2);
    const AM cubic = G::left_matrix(xi2) + xiL * xiR + G::right_matrix(xi2);
    seeds.rate_second_derivative.noalias() += adj_gR * V;
    seeds.rate_derivative.noalias() += (adj_gR * (2.0 * xiR + xiL)) * V;
    seeds.rate.noalias() += (adj_gR * (2.0 * G::left_matrix(xid) + G::right_matrix(xid) + cubic)) * V;
    seeds.value.noalias() += (adj_gR * G::left_matrix(X)) * V;
  }

  /// Reverse sweep (see header): writes into out[j] the adjoint on vertex j (left chart) of the
  /// quantity whose adjoints on the value, w, ẇ and ẅ are `seeds`.
  template <int R>
  void backward(const SegmentSeeds<R, G::kDof>& seeds, std::array<Row<R>, O>& out) const {
    checked(level_, 0, "backward");
    if (!jacobians_) {
      throw InvalidArgument("SegmentKernel::backward: compute() was run without Jacobians");
    }
    // The sweep only carries the rate adjoints that can be non-zero.
    const int lv = !seeds.rate_second_derivative.isZero(0.0) ? 3
                   : !seeds.rate_derivative.isZero(0.0)      ? 2
                   : !seeds.rate.isZero(0.0)                 ? 1
                                                             : 0;
    if (lv > level_) {
      throw InvalidArgument("SegmentKernel::backward: a seed on a rate derivative of level " + std::to_string(lv) +
                            ", but compute() reached level " + std::to_string(level_));
    }
    Row<R> lg = seeds.value, lw = seeds.rate, lwd = seeds.rate_derivative;
    const Row<R>& lwdd = seeds.rate_second_derivative;
    std::array<Row<R>, O> gen;  // gen[0]: δ_0, gen[j]: dφ_j
    for (int j = O - 1; j >= 1; --j) {
      if (lv == 0) {
        gen[j].noalias() = lg * T_[j];
        continue;
      }
      const double b1 = beta_(j, 1), b2 = beta_(j, 2), b3 = beta_(j, 3);
      // mu: adjoint of da_j; lw, lwd, lg become the adjoints of w_{j−1}, ẇ_{j−1}, ε_{j−1}. Every
      // update below reads the post-step adjoints, so lwd is updated after lw.
      Row<R> mu = b1 * lw;
      if (lv >= 2) {
        const TangentMatrix ad_w = G::ad(w_prefix_[j]);
        mu.noalias() += lwd * (b2 * TangentMatrix::Identity() + b1 * ad_w);
        lw.noalias() -= b1 * (lwd * ad_a_[j]);
        if (lv >= 3) {
          const TangentMatrix A = b3 * TangentMatrix::Identity() + (2.0 * b2) * ad_w +
                                  b1 * (G::ad(w_dot_prefix_[j]) + ad_w * ad_w);
          const TangentMatrix B = (2.0 * b2) * ad_a_[j] + b1 * (G::ad(Tangent(ad_w * a_[j])) + ad_w * ad_a_[j]);
          mu.noalias() += lwdd * A;
          lw.noalias() -= lwdd * B;
          lwd.noalias() -= b1 * (lwdd * ad_a_[j]);
        }
      }
      gen[j].noalias() = mu * AdP_[j];
      gen[j].noalias() += lg * T_[j];
      lg.noalias() -= mu * ad_a_[j];
    }
    gen[0] = lg;
    out[0] = gen[0];
    for (int k = 1; k < O; ++k) {
      const Row<R> c = gen[k] * M_[k];
      out[k] = c;
      out[k - 1] -= c;
    }
  }

 private:
  // compute() from g0 and either the vertices g (kCached false) or the cached increments (kCached
  // true), with the basis columns 0 … C − 1 (the others are set to zero).
  template <int C, bool kCached>
  void compute_impl(const G& g0, const std::array<G, O>* g, const SegmentIncrement<G>* increments,
                    const Eigen::Matrix<double, O, C>& beta, SegmentLevel level, bool jacobians) {
    const int lv = static_cast<int>(level);
    if (lv < 0 || lv > 3) {
      throw InvalidArgument("SegmentKernel::compute: level " + std::to_string(lv) + " is invalid, expected 0..3");
    }
    if (lv >= C) {
      throw InvalidArgument("SegmentKernel::compute: level " + std::to_string(lv) + " needs basis derivatives 0.." +
                            std::to_string(lv) + ", expected a basis of at least " + std::to_string(lv + 1) +
                            " columns (got " + std::to_string(C) + ")");
    }
    level_ = -1;  // until this compute() has succeeded (log may throw below)
    jacobians_ = false;
    beta_.template leftCols<C>() = beta;
    if constexpr (C < 4) beta_.template rightCols<4 - C>().setZero();
    G P = g0;
    for (int j = 1; j < O; ++j) {
      // φ_j and M_j depend only on the vertices: from the cache if given (segment_cache.hpp).
      Tangent phi;
      if constexpr (kCached) {
        phi = increments[j - 1].phi;
        if (jacobians) M_[j] = increments[j - 1].M;
      } else {
        const std::array<G, O>& gv = *g;
        const G d = gv[j - 1].inverse() * gv[j];
        phi = d.log();
        if (jacobians) M_[j] = G::exp_jacobian_inverse(phi) * gv[j - 1].inverse().adjoint();  // L(d_j) = S(φ_j)⁻¹
      }
      const Tangent v = beta_(j, 0) * phi;
      if (lv >= 1 || jacobians) AdP_[j] = P.adjoint();
      if (lv >= 1) a_[j] = AdP_[j] * phi;
      if (jacobians) {
        TangentMatrix S;
        const G r = exp_with_jacobian<G>(v, S);
        T_[j].noalias() = (beta_(j, 0) * AdP_[j]) * S;
        P = P * r;
      } else {
        P = P * G::exp(v);
      }
    }
    value_ = P;
    w_.setZero();
    w_dot_.setZero();
    w_ddot_.setZero();
    for (int j = 1; j < O && lv >= 1; ++j) {
      w_prefix_[j] = w_;
      w_dot_prefix_[j] = w_dot_;
      if (jacobians) ad_a_[j] = G::ad(a_[j]);
      if (lv >= 2) {
        const Tangent ad_w_a = G::ad(w_) * a_[j];
        if (lv >= 3) {
          w_ddot_ += beta_(j, 3) * a_[j] + (2.0 * beta_(j, 2)) * ad_w_a +
                     beta_(j, 1) * (G::ad(w_dot_) * a_[j] + G::ad(w_) * ad_w_a);
        }
        w_dot_ += beta_(j, 2) * a_[j] + beta_(j, 1) * ad_w_a;
      }
      w_ += beta_(j, 1) * a_[j];
    }
    level_ = lv;
    jacobians_ = jacobians;
  }

  template <class T>
  const T& checked(const T& x, int needed, const char* what) const {
    if (level_ < 0) {
      throw InvalidArgument(std::string("SegmentKernel::") + what +
                            ": no successful compute() (never run, or the last one threw)");
    }
    if (level_ < needed) {
      throw InvalidArgument(std::string("SegmentKernel::") + what + ": computed to level " + std::to_string(level_) +
                            ", expected level >= " + std::to_string(needed));
    }
    return x;
  }
  void check_level(int k, const char* what) const {
    checked(level_, 0, what);
    if (k < 0 || k > level_) {
      throw InvalidArgument(std::string("SegmentKernel::") + what + ": derivative order " + std::to_string(k) +
                            " is not available, expected 0.." + std::to_string(level_) + " (the computed level)");
    }
  }

  int level_ = -1;
  bool jacobians_ = false;
  Basis beta_ = Basis::Zero();
  G value_ = G::identity();
  Tangent w_ = Tangent::Zero(), w_dot_ = Tangent::Zero(), w_ddot_ = Tangent::Zero();
  // Per factor j = 1 … O−1 (index 0 unused).
  std::array<TangentMatrix, O> AdP_;  // Ad(P_{j−1})
  std::array<TangentMatrix, O> T_;    // Ad(P_{j−1}) S(β_j φ_j) β_j
  std::array<TangentMatrix, O> M_;    // L(d_j) Ad(g_{j−1}⁻¹)
  std::array<TangentMatrix, O> ad_a_; // ad(a_j)
  std::array<Tangent, O> a_;          // Ad(P_{j−1}) φ_j
  std::array<Tangent, O> w_prefix_;   // w_{j−1}
  std::array<Tangent, O> w_dot_prefix_;  // ẇ_{j−1}
};

}  // namespace ctopt
