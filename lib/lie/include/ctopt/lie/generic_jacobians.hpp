/// \file
/// ctopt/lie/generic_jacobians.hpp — Jacobians of any group from its exp, log, Lie bracket and
/// algebra product (seed paper Section III.C/III.F.2).
///
/// A group that knows closed forms (S3, SO3, Rn) writes them by hand; a group that does not (SE3, S1)
/// can get everything else from four primitives:
///   * G::algebra_product(a, b)  the product of A in coordinates,
///   * G::ad(v)                  the matrix of w ↦ [v, w] = vw − wv,
///   * G::exp(v), g.log()        the exponential and its inverse,
///   * G::V(), G::W()            the tangent ↔ algebra maps of Eq. (30).
/// Free functions (usable for any group, also to cross-check hand-written closed forms in tests):
///
///     algebra_left_matrix<G>(a), algebra_right_matrix<G>(a)   a^L, a^R of Eq. (28), column by column
///     series_exp_jacobian<G>(v)     S(v) = Σ_k ad_v^k/(k+1)!  (Eq. 21 in the LEFT chart, see lie_group.hpp)
///     series_log_jacobian<G>(g)     L(g) = S(log g)⁻¹          (Section III.F.2)
///     ambient_adjoint<G>(g)         C(g) = W g^L (g⁻¹)^R V     (Eq. 23)
///     conjugation_adjoint<G>(g)     the same C(g), column i = W coeffs(g (V e_i) g⁻¹), cheaper
///
/// and the CRTP mixin GenericJacobians<Derived, AmbientDim, Dof>, which a group derives from (instead of
/// LieGroupTypes) to receive left_matrix, right_matrix, exp_jacobian, log_jacobian, adjoint, compose and
/// between. A member that Derived declares itself hides the mixin's, so a group may still override any
/// of them with a closed form.
///
/// The series of Eq. (21) is summed until a term is below 1e-17 of the partial sum (max-norm); it
/// converges for every v, and it is accurate in double precision while |ad_v| is moderate (a few times
/// 2π, the whole useful range since S is singular at rotation angle 2π). It throws ctopt::DomainError if
/// it has not converged after kMaxSeriesTerms terms or overflows.
#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/LU>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/lie/lie_group.hpp"

namespace ctopt {

/// Maximal number of terms of the Eq. (21) series in series_exp_jacobian.
inline constexpr int kMaxSeriesTerms = 120;

/// a^L (Eq. 28): the matrix of b ↦ a b in A, built from G::algebra_product (column i = a e_i).
template <class G>
typename G::AmbientMatrix algebra_left_matrix(const typename G::Ambient& a) {
  typename G::AmbientMatrix m;
  for (int i = 0; i < G::kAmbientDim; ++i) {
    m.col(i) = G::algebra_product(a, G::Ambient::Unit(i));
  }
  return m;
}

/// a^R (Eq. 28): the matrix of b ↦ b a in A, built from G::algebra_product (column i = e_i a).
template <class G>
typename G::AmbientMatrix algebra_right_matrix(const typename G::Ambient& a) {
  typename G::AmbientMatrix m;
  for (int i = 0; i < G::kAmbientDim; ++i) {
    m.col(i) = G::algebra_product(G::Ambient::Unit(i), a);
  }
  return m;
}

/// S(v) = Σ_{k≥0} ad_v^k/(k+1)! (Eq. 21 with the left-chart signs): exp(v + δ) ≈ exp(S(v) δ) exp(v).
/// Throws ctopt::DomainError naming v if the series does not converge in kMaxSeriesTerms terms.
template <class G>
typename G::TangentMatrix series_exp_jacobian(const typename G::Tangent& v) {
  using M = typename G::TangentMatrix;
  const M ad = G::ad(v);
  M term = M::Identity();  // ad^k/(k+1)!
  M sum = M::Identity();
  for (int k = 1; k < kMaxSeriesTerms; ++k) {
    term = (term * ad) / static_cast<double>(k + 1);
    sum += term;
    const double t = term.cwiseAbs().maxCoeff();
    if (!(t <= 1e300)) break;  // overflow or NaN: report below
    if (t <= 1e-17 * sum.cwiseAbs().maxCoeff()) return sum;
  }
  throw DomainError(std::string(G::kName) + " series_exp_jacobian: the series of Eq. (21) at v = " +
                    format_values(v) + " (|ad_v| = " + format_double(ad.norm()) +
                    ") did not converge in " + std::to_string(kMaxSeriesTerms) +
                    " terms; expected a tangent vector inside the injectivity radius");
}

/// L(g) = S(log g)⁻¹ (Section III.F.2): log(exp(δ) g) ≈ log g + L(g) δ. Throws what g.log() throws
/// where log is undefined. Near a singularity of S (e.g. S3 next to q = −1) L grows without bound and
/// its relative accuracy degrades like cond(S) × round-off; prefer a closed form there.
template <class G>
typename G::TangentMatrix series_log_jacobian(const G& g) {
  // LU with pivoting, not the cofactor formula Eigen uses for .inverse() of ≤ 4×4 matrices, which
  // loses most digits when S is nearly singular.
  return series_exp_jacobian<G>(g.log()).partialPivLu().inverse();
}

/// C(g) = W g^L (g⁻¹)^R V (Eq. 23), literally as a product of matrices: g exp(φ) g⁻¹ = exp(C(g) φ).
template <class G>
typename G::TangentMatrix ambient_adjoint(const G& g) {
  return G::W() * G::left_matrix(g.coeffs()) * G::right_matrix(g.inverse().coeffs()) * G::V();
}

/// C(g) of Eq. (23) computed column by column, W coeffs(g (V e_i) g⁻¹); equal to ambient_adjoint.
template <class G>
typename G::TangentMatrix conjugation_adjoint(const G& g) {
  typename G::TangentMatrix c;
  const typename G::Ambient a = g.coeffs();
  const typename G::Ambient a_inv = g.inverse().coeffs();
  const typename G::VMatrix v = G::V();
  const typename G::WMatrix w = G::W();
  for (int i = 0; i < G::kDof; ++i) {
    const typename G::Ambient vi = v.col(i);
    c.col(i) = w * G::algebra_product(G::algebra_product(a, vi), a_inv);
  }
  return c;
}

/// CRTP mixin for a group that supplies only exp, log, ad, algebra_product, V and W: derive as
/// `class G : public GenericJacobians<G, A, D>` to receive the remaining LieGroup members.
template <class Derived, int AmbientDim, int Dof>
class GenericJacobians : public LieGroupTypes<AmbientDim, Dof> {
  using Types = LieGroupTypes<AmbientDim, Dof>;

 public:
  using typename Types::Ambient;  ///< coordinates of an element in the ambient algebra A (kAmbientDim)
  /// A linear map of A, e.g. left_matrix(a), right_matrix(a) (kAmbientDim²).
  using typename Types::AmbientMatrix;
  using typename Types::Tangent;        ///< tangent (Lie algebra) coordinates φ (kDof)
  using typename Types::TangentMatrix;  ///< a linear map of the tangent space, e.g. ad(φ), S(φ) (kDof²)

  /// a^L (Eq. 28) from the algebra product.
  static AmbientMatrix left_matrix(const Ambient& a) { return algebra_left_matrix<Derived>(a); }
  /// a^R (Eq. 28) from the algebra product.
  static AmbientMatrix right_matrix(const Ambient& a) { return algebra_right_matrix<Derived>(a); }
  /// S(v) from the series of Eq. (21) (left chart).
  static TangentMatrix exp_jacobian(const Tangent& v) { return series_exp_jacobian<Derived>(v); }
  /// S(v)⁻¹ = L(exp v) for v inside the injectivity radius.
  static TangentMatrix exp_jacobian_inverse(const Tangent& v) {
    return series_exp_jacobian<Derived>(v).partialPivLu().inverse();
  }
  /// L(g) = S(log g)⁻¹ (Section III.F.2).
  TangentMatrix log_jacobian() const { return series_log_jacobian<Derived>(self()); }
  /// C(g) = W g^L (g⁻¹)^R V (Eq. 23), the adjoint: g exp(φ) g⁻¹ = exp(C(g) φ).
  TangentMatrix adjoint() const { return conjugation_adjoint<Derived>(self()); }
  /// Same as operator*.
  Derived compose(const Derived& other) const { return self() * other; }
  /// this⁻¹ · other (Eq. 12b's left fraction).
  Derived between(const Derived& other) const { return self().inverse() * other; }

 protected:
  /// The derived group (CRTP).
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

}  // namespace ctopt
