/// \file
/// ctopt/lie/rn.hpp — the additive group Rⁿ embedded in the algebra A = R ⊕ Rⁿ.
///
/// Seed paper Assumption 1 requires a multiplicative group inside an associative algebra; (Rⁿ, +)
/// becomes one in A = R ⊕ Rⁿ with the product (a, x)(b, y) = (ab, ay + bx) and unit (1, 0): the
/// elements (1, x) multiply as (1, x)(1, y) = (1, x + y). Coordinates of (a, x) ∈ A are [x; a]
/// (the n vector entries first, the scalar LAST, like S3's [ε; η]); the group is {[x; 1]}.
///  * exp(v) = [v; 1], log([x; 1]) = x (defined everywhere, exp∘log = log∘exp = id);
///  * the group is abelian: ad = 0, S = L = 1, adjoint C = 1;
///  * V = [1; 0ᵀ], W = [1, 0] (Eq. 30); a^L = a^R = [a 1, x; 0ᵀ, a] for a = [x; a] (Eq. 28).
/// With this embedding a B-spline in Rⁿ built by the generic Lie-group construction (Eq. 12) is
/// exactly the classical cumulative B-spline, which makes Rn<N> a check of the spline code.
#pragma once

#include <array>
#include <cmath>
#include <ostream>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/lie/lie_group.hpp"

namespace ctopt {
namespace detail {

/// The null-terminated name "R<N>" of Rn<N> ("R1", "R3", "R12", ...), built at compile time.
template <int N>
struct RnName {
  static constexpr std::array<char, 12> make() {
    std::array<char, 12> s{};
    char digits[10] = {};
    int k = 0;
    for (int n = N; n > 0; n /= 10) digits[k++] = static_cast<char>('0' + n % 10);
    s[0] = 'R';
    for (int i = 0; i < k; ++i) s[1 + i] = digits[k - 1 - i];
    return s;
  }
  static constexpr std::array<char, 12> value = make();
};

}  // namespace detail

/// An element x of the additive group Rⁿ, stored as [x; 1] ∈ R ⊕ Rⁿ.
template <int N>
class Rn : public LieGroupTypes<N + 1, N> {
  static_assert(N >= 1, "Rn<N> needs N >= 1");
  using Types = LieGroupTypes<N + 1, N>;

 public:
  using typename Types::Ambient;
  using typename Types::AmbientMatrix;
  using typename Types::Tangent;
  using typename Types::TangentMatrix;
  using typename Types::VMatrix;
  using typename Types::WMatrix;
  using Vector = Eigen::Matrix<double, N, 1>;  ///< a plain n-vector (the element x of Rⁿ)

  /// "R1", "R2", "R3", ... (null-terminated).
  static constexpr std::string_view kName{detail::RnName<N>::value.data()};
  /// Default largest accepted |a − 1| of the scalar coordinate in from_coeffs.
  static constexpr double kScalarTolerance = 1e-12;

  /// The zero vector (the group identity [0; 1]).
  Rn() : c_(algebra_identity()) {}
  /// The element x.
  explicit Rn(const Vector& x) {
    c_.template head<N>() = x;
    c_(N) = 1.0;
  }

  /// The identity [0; 1].
  static Rn identity() { return Rn(); }
  /// Checked construction from [x; a]: throws ctopt::InvalidArgument naming the coefficients if one
  /// is not finite or |a − 1| > tolerance.
  static Rn from_coeffs(const Ambient& c, double tolerance = kScalarTolerance) {
    if (!all_finite(c)) {
      throw InvalidArgument(std::string(kName) + "::from_coeffs: coefficients " + format_values(c) +
                            " have a non-finite entry");
    }
    if (!(std::abs(c(N) - 1.0) <= tolerance)) {
      throw InvalidArgument(std::string(kName) + "::from_coeffs: coefficients " + format_values(c) +
                            " have scalar (last) coordinate " + format_double(c(N)) +
                            ", expected 1 within " + format_double(tolerance) +
                            " (use Rn::project)");
    }
    return Rn(Vector(c.template head<N>()));
  }
  /// The nearest group element in A's coordinates: [x; a] ↦ [x; 1]. Throws ctopt::InvalidArgument
  /// for non-finite input.
  static Rn project(const Ambient& c) {
    if (!all_finite(c)) {
      throw InvalidArgument(std::string(kName) + "::project: coefficients " + format_values(c) +
                            " have a non-finite entry");
    }
    return Rn(Vector(c.template head<N>()));
  }

  /// Coefficients [x; 1].
  const Ambient& coeffs() const { return c_; }
  /// The vector x.
  Vector translation() const { return c_.template head<N>(); }

  /// Group operation: x + y.
  Rn operator*(const Rn& other) const { return Rn(Vector(translation() + other.translation())); }
  /// Same as operator*.
  Rn compose(const Rn& other) const { return *this * other; }
  /// −x.
  Rn inverse() const { return Rn(Vector(-translation())); }
  /// this⁻¹ · other = other − this.
  Rn between(const Rn& other) const { return Rn(Vector(other.translation() - translation())); }

  /// exp(v) = [v; 1]. Throws ctopt::InvalidArgument naming v if it is not finite.
  static Rn exp(const Tangent& v) {
    if (!all_finite(v)) {
      throw InvalidArgument(std::string(kName) + "::exp: tangent vector " + format_values(v) +
                            " has a non-finite coordinate");
    }
    return Rn(Vector(v));
  }
  /// log([x; 1]) = x.
  Tangent log() const { return translation(); }

  /// The algebra unit (1, 0) = [0; 1].
  static Ambient algebra_identity() {
    Ambient a = Ambient::Zero();
    a(N) = 1.0;
    return a;
  }
  /// (a, x)(b, y) = (ab, ay + bx) in coordinates [x; a].
  static Ambient algebra_product(const Ambient& p, const Ambient& q) {
    Ambient r;
    r.template head<N>() = p(N) * q.template head<N>() + q(N) * p.template head<N>();
    r(N) = p(N) * q(N);
    return r;
  }
  /// a^L = [a 1, x; 0ᵀ, a] (Eq. 28).
  static AmbientMatrix left_matrix(const Ambient& p) {
    AmbientMatrix m = AmbientMatrix::Zero();
    m.template topLeftCorner<N, N>().diagonal().setConstant(p(N));
    m.template topRightCorner<N, 1>() = p.template head<N>();
    m(N, N) = p(N);
    return m;
  }
  /// a^R = a^L (A is commutative).
  static AmbientMatrix right_matrix(const Ambient& p) { return left_matrix(p); }
  /// V = [1; 0ᵀ] (Eq. 30).
  static VMatrix V() {
    VMatrix v = VMatrix::Zero();
    v.template topRows<N>().setIdentity();
    return v;
  }
  /// W = [1, 0] (Eq. 30).
  static WMatrix W() { return V().transpose(); }
  /// V v = [v; 0].
  static Ambient hat(const Tangent& v) {
    Ambient a;
    a.template head<N>() = v;
    a(N) = 0.0;
    return a;
  }
  /// ad = 0 (abelian).
  static TangentMatrix ad(const Tangent&) { return TangentMatrix::Zero(); }
  /// S = 1.
  static TangentMatrix exp_jacobian(const Tangent&) { return TangentMatrix::Identity(); }
  /// S⁻¹ = 1.
  static TangentMatrix exp_jacobian_inverse(const Tangent&) { return TangentMatrix::Identity(); }
  /// L = 1.
  TangentMatrix log_jacobian() const { return TangentMatrix::Identity(); }
  /// C = 1.
  TangentMatrix adjoint() const { return TangentMatrix::Identity(); }
  /// Translation of a point: p + x.
  Vector act(const Vector& p) const { return p + translation(); }

 private:
  Ambient c_;
};

/// The additive groups used most.
using R1 = Rn<1>;
using R2 = Rn<2>;  ///< the plane
using R3 = Rn<3>;  ///< 3-space (positions, gyro biases)

/// Prints "R<N>[x1, ..., xn, 1]" (the coefficients), e.g. "R3[1, 2, 3, 1]".
template <int N>
std::ostream& operator<<(std::ostream& os, const Rn<N>& x) {
  return os << Rn<N>::kName << format_values(x.coeffs());
}

}  // namespace ctopt
