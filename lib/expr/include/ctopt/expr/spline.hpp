/// \file
/// ctopt/expr/spline.hpp — splines whose control vertices are design variables, as expression leaves.
///
///     GroupSplineVariables<S3, 4> q(knots, vertex_pointers, "q");
///     q.value(t)                          g(t) ∈ G                                  (Eq. 12)
///     q.derivative<K>(t), K = 1, 2, 3     ġ, g̈, g⃛ in ambient coordinates            (Eq. 15–17)
///     q.body_rate(t)                      w with ġ g⁻¹ = hat(w) (tangent coordinates)
///     q.body_rate_derivative<K>(t)        ẇ (K = 1), ẅ (K = 2)
///     rotation splines (S3 with q = q_BI, or SO3 with R = C_BI = C(q_BI)):  q.angular_velocity_body(t) ω_b
///     (Eq. 36), q.angular_velocity_inertial(t) ω_a (Eq. 35), q.angular_acceleration_body(t) α_b (Eq. 37),
///     q.angular_jerk_body(t) dα_b/dt, q.angular_velocity_and_acceleration_body(t) [ω_b; α_b] from one
///     kernel (with share() and head/tail, ctopt/expr/segment.hpp). With w the body rate, ω_b = −2 w for S3 and ω_b = −w for SO3
///     (Ṙ Rᵀ = −ω_b^×); ω_a = C(g)ᵀ ω_b.
///     VectorSplineVariables<3, 4> b(knots, vertex_pointers, "b");   an Rⁿ B-spline (Eq. 10), e.g. a gyro bias:
///     b.value(t), b.derivative<K>(t) for K = 0 … 3.
///
/// Each control vertex is one design variable (its own memory block: kAmbientDim doubles for a
/// group vertex, N for a vector vertex); a leaf at time t knows its O active vertices s(i) … i when
/// it is built, and its backward pass delivers the O Jacobian blocks (left chart for group vertices).
/// The basis at t is computed once when the leaf is built (t is fixed for a residual); evaluation
/// reads the vertices from the solver's parameters and runs ctopt::SegmentKernel (ctopt/spline/segment_kernel.hpp:
/// O(O) forward, one O(O) reverse sweep per backward pass whatever the quantity) and allocates nothing.
///
/// Errors: knots of another order, a wrong number of vertices or a null vertex pointer throw
/// ctopt::InvalidArgument; t outside [t_min, t_max] throws from KnotSequence (ctopt::InvalidArgument
/// naming t and the range).
#pragma once

#include <array>
#include <concepts>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/expr/node.hpp"
#include "ctopt/expr/segment_cache_refresh.hpp"
#include "ctopt/expr/variable.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/lie/so3.hpp"
#include "ctopt/solver/problem.hpp"
#include "ctopt/spline/basis.hpp"
#include "ctopt/spline/knot_sequence.hpp"
#include "ctopt/spline/segment_cache.hpp"
#include "ctopt/spline/segment_kernel.hpp"

namespace ctopt::expr {

/// The quantity a group-spline leaf produces.
enum class SplineQuantity {
  kValue,                 ///< g(t)
  kDerivative1,           ///< ġ (ambient)
  kDerivative2,           ///< g̈ (ambient)
  kDerivative3,           ///< g⃛ (ambient)
  kBodyRate,              ///< w, ġ g⁻¹ = hat(w)
  kBodyRateDerivative1,   ///< ẇ
  kBodyRateDerivative2,   ///< ẅ
  kOmegaBody,             ///< rotation splines: ω_b = c w (c = −2 for S3, −1 for SO3)
  kOmegaInertial,         ///< rotation splines: ω_a = C(g)ᵀ ω_b
  kAlphaBody,             ///< rotation splines: α_b = c ẇ
  kJerkBody,              ///< rotation splines: dα_b/dt = c ẅ
  kOmegaAlphaBody         ///< rotation splines: [ω_b; α_b] (6-vector) from one kernel
};

namespace detail {
inline std::vector<double*> contiguous_vertices(double* data, int count, int stride) {
  std::vector<double*> v;
  for (int k = 0; k < count; ++k) v.push_back(data == nullptr ? nullptr : data + static_cast<std::ptrdiff_t>(k) * stride);
  return v;
}
inline void check_vertices(const KnotSequence& knots, int order, const std::vector<double*>& vertices,
                           const char* where) {
  if (knots.order() != order) {
    throw InvalidArgument(std::string(where) + ": knot sequence of order " + std::to_string(knots.order()) +
                          ", expected order " + std::to_string(order));
  }
  if (static_cast<int>(vertices.size()) != knots.num_control_vertices()) {
    throw InvalidArgument(std::string(where) + ": " + std::to_string(vertices.size()) +
                          " control vertices, expected " + std::to_string(knots.num_control_vertices()) +
                          " for " + std::to_string(knots.num_knots()) + " knots of order " + std::to_string(order));
  }
  for (std::size_t k = 0; k < vertices.size(); ++k) {
    if (vertices[k] == nullptr) {
      throw InvalidArgument(std::string(where) + ": control vertex " + std::to_string(k) + " is a null pointer");
    }
  }
}

/// Whether G is a rotation group with angular-rate leaves (S3, SO3).
template <class G>
inline constexpr bool is_rotation_group_v = std::same_as<G, S3> || std::same_as<G, SO3>;
/// ω_b = c w for the body rate w of a rotation spline: S3 c = −2 (Eq. 36, half-angle quaternions),
/// SO3 c = −1 (R = C_BI: Ṙ Rᵀ = −ω_b^×).
template <class G>
inline constexpr double angular_rate_scale_v = std::same_as<G, S3> ? -2.0 : -1.0;

/// Kernel level a quantity needs: 0 value, 1 w, 2 ẇ, 3 ẅ.
constexpr SegmentLevel level_of(SplineQuantity q) {
  switch (q) {
    case SplineQuantity::kValue: return SegmentLevel::kValue;
    case SplineQuantity::kDerivative1:
    case SplineQuantity::kBodyRate:
    case SplineQuantity::kOmegaBody:
    case SplineQuantity::kOmegaInertial: return SegmentLevel::kRate;
    case SplineQuantity::kDerivative2:
    case SplineQuantity::kBodyRateDerivative1:
    case SplineQuantity::kAlphaBody:
    case SplineQuantity::kOmegaAlphaBody: return SegmentLevel::kRateDerivative;
    default: return SegmentLevel::kRateSecondDerivative;
  }
}
/// Time-derivative order K of the ambient derivative quantities (−1 for the others).
constexpr int ambient_derivative_order(SplineQuantity q) {
  return q == SplineQuantity::kDerivative1   ? 1
         : q == SplineQuantity::kDerivative2 ? 2
         : q == SplineQuantity::kDerivative3 ? 3
                                             : -1;
}
}  // namespace detail

/// A quantity of a G-valued spline at a fixed time t; the O active vertices are design variables.
template <LieGroup G, int O, SplineQuantity Q>
class GroupSplineAt : public ExpressionTag {
  static constexpr bool kRotationOnly = Q == SplineQuantity::kOmegaBody || Q == SplineQuantity::kOmegaInertial ||
                                        Q == SplineQuantity::kAlphaBody || Q == SplineQuantity::kJerkBody ||
                                        Q == SplineQuantity::kOmegaAlphaBody;
  static_assert(!kRotationOnly || detail::is_rotation_group_v<G>,
                "ctopt::expr: angular velocity/acceleration leaves need an S3 or SO3 spline");
  static constexpr double kRateScale = detail::angular_rate_scale_v<G>;
  static constexpr int D = G::kDof;
  static constexpr SegmentLevel kLevel = detail::level_of(Q);
  static constexpr int kAmbientOrder = detail::ambient_derivative_order(Q);

 public:
  /// The type of the value this node produces: G, ambient coordinates or a tangent/3-vector.
  using Value = std::conditional_t<
      Q == SplineQuantity::kValue, G,
      std::conditional_t<(kAmbientOrder > 0), typename G::Ambient,
                         std::conditional_t<Q == SplineQuantity::kOmegaAlphaBody, Mat<2 * G::kDof, 1>, typename G::Tangent>>>;
  /// Dimension of the value's tangent space (columns of the adjoint).
  static constexpr int kTangentDim = ValueTraits<Value>::kTangentDim;
  /// True if the subtree uses a design variable (otherwise backward() is skipped).
  static constexpr bool kDependsOnVariables = true;
  /// What backward() needs from forward(): the children's caches and the values it uses.
  struct Cache {
    SegmentKernel<G, O> kernel;  ///< the spline at t and its reverse sweep
  };

  /// The leaf for active vertices `slots` (first_vertex … first_vertex + O − 1) and basis `beta` at t;
  /// with a `segment_cache` (of the whole spline) the vertex-pair increments are looked up there.
  GroupSplineAt(std::array<VariableSlot, O> slots, Mat<O, 4> beta, double t, int first_vertex, std::string name,
                std::shared_ptr<const SegmentCache<G>> segment_cache = nullptr)
      : slots_(slots),
        beta_(beta),
        t_(t),
        first_vertex_(first_vertex),
        name_(std::move(name)),
        segment_cache_(std::move(segment_cache)) {}

  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    std::array<const double*, O> values;
    for (int j = 0; j < O; ++j) values[static_cast<std::size_t>(j)] = ctx.read(slots_[j]);
    // The increments from the spline's SegmentCache if it was made from exactly these values
    // (bit-identical results), otherwise computed here.
    const SegmentIncrement<G>* increments =
        segment_cache_ ? segment_cache_->template lookup<O>(first_vertex_, values, ctx.want_jacobians) : nullptr;
    if (increments != nullptr) {
      c.kernel.compute(G::from_coeffs(Eigen::Map<const typename G::Ambient>(values[0])), increments, beta_, kLevel,
                       ctx.want_jacobians);
    } else {
      std::array<G, O> g;
      for (int j = 0; j < O; ++j) {
        g[static_cast<std::size_t>(j)] = G::from_coeffs(Eigen::Map<const typename G::Ambient>(values[static_cast<std::size_t>(j)]));
      }
      c.kernel.compute(g, beta_, kLevel, ctx.want_jacobians);
    }
    const SegmentKernel<G, O>& k = c.kernel;
    if constexpr (Q == SplineQuantity::kValue) {
      return k.value();
    } else if constexpr (kAmbientOrder > 0) {
      return k.derivative(kAmbientOrder);
    } else if constexpr (Q == SplineQuantity::kBodyRate) {
      return k.rate();
    } else if constexpr (Q == SplineQuantity::kBodyRateDerivative1) {
      return k.rate_derivative();
    } else if constexpr (Q == SplineQuantity::kBodyRateDerivative2) {
      return k.rate_second_derivative();
    } else if constexpr (Q == SplineQuantity::kOmegaBody) {
      return kRateScale * k.rate();
    } else if constexpr (Q == SplineQuantity::kOmegaInertial) {
      return kRateScale * (k.value().rotation_matrix().transpose() * k.rate());
    } else if constexpr (Q == SplineQuantity::kAlphaBody) {
      return kRateScale * k.rate_derivative();
    } else if constexpr (Q == SplineQuantity::kOmegaAlphaBody) {
      Value v;
      v << kRateScale * k.rate(), kRateScale * k.rate_derivative();
      return v;
    } else {
      return kRateScale * k.rate_second_derivative();
    }
  }

  /// Backward pass: adds adj times the leaf's Jacobians into the blocks of its active vertices.
  template <int R>
  void backward(const Cache& c, const Adjoint<R, kTangentDim>& adj, const JacobianSink& sink) const {
    const SegmentKernel<G, O>& k = c.kernel;
    SegmentSeeds<R, D> seeds;
    if constexpr (Q == SplineQuantity::kValue) {
      seeds.value = adj;
    } else if constexpr (kAmbientOrder > 0) {
      k.template seed_derivative<R>(kAmbientOrder, adj, seeds);
    } else if constexpr (Q == SplineQuantity::kBodyRate) {
      seeds.rate = adj;
    } else if constexpr (Q == SplineQuantity::kBodyRateDerivative1) {
      seeds.rate_derivative = adj;
    } else if constexpr (Q == SplineQuantity::kBodyRateDerivative2) {
      seeds.rate_second_derivative = adj;
    } else if constexpr (Q == SplineQuantity::kOmegaBody) {
      seeds.rate = kRateScale * adj;
    } else if constexpr (Q == SplineQuantity::kOmegaInertial) {
      // ω_a = c C(g)ᵀ w:  dω_a = c Cᵀ (dw + ad(w) ε_g)  (C(exp(ε) g)ᵀ w ≈ Cᵀ (w + ad(w) ε) for S3 and SO3).
      seeds.rate.noalias() = kRateScale * adj * k.value().rotation_matrix().transpose();
      seeds.value.noalias() = seeds.rate * G::ad(k.rate());
    } else if constexpr (Q == SplineQuantity::kAlphaBody) {
      seeds.rate_derivative = kRateScale * adj;
    } else if constexpr (Q == SplineQuantity::kOmegaAlphaBody) {
      seeds.rate = kRateScale * adj.template leftCols<D>();
      seeds.rate_derivative = kRateScale * adj.template rightCols<D>();
    } else {
      seeds.rate_second_derivative = kRateScale * adj;
    }
    std::array<Adjoint<R, D>, O> out;
    k.template backward<R>(seeds, out);
    for (int j = 0; j < O; ++j) sink.template add<R, D>(slots_[j], out[j]);
  }

  /// Calls f(VariableSlot&) for every design-variable use in the subtree (binding).
  template <class F>
  void visit_variables(F&& f) {
    for (VariableSlot& s : slots_) f(s);
  }
  /// Calls f(const VariableSlot&) for every design-variable use in the subtree.
  template <class F>
  void visit_variables(F&& f) const {
    for (const VariableSlot& s : slots_) f(s);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    constexpr const char* kPrefix[] = {"",         "d1 ",         "d2 ",          "d3 ",
                                       "w ",       "d1 w ",       "d2 w ",        "omega_body ",
                                       "omega_inertial ", "alpha_body ", "jerk_body ", "omega_alpha_body "};
    os << kPrefix[static_cast<int>(Q)] << name_ << "(t=" << format_double(t_) << ")";
  }
  /// Index of the first active control vertex.
  int first_vertex() const { return first_vertex_; }
  /// True if the leaf looks its increments up in a SegmentCache.
  bool uses_segment_cache() const { return segment_cache_ != nullptr; }

 private:
  std::array<VariableSlot, O> slots_;
  Mat<O, 4> beta_;
  double t_;
  int first_vertex_;
  std::string name_;
  std::shared_ptr<const SegmentCache<G>> segment_cache_;
};

/// A G-valued spline of order O whose K control vertices are design variables (see header).
template <LieGroup G, int O>
class GroupSplineVariables {
 public:
  /// K = knots.num_control_vertices() vertices, each G::kAmbientDim doubles at vertices[k].
  GroupSplineVariables(KnotSequence knots, std::vector<double*> vertices, std::string name = "q")
      : knots_(std::move(knots)), vertices_(std::move(vertices)), name_(std::move(name)) {
    detail::check_vertices(knots_, O, vertices_, "GroupSplineVariables");
  }
  /// K vertices stored contiguously (K × G::kAmbientDim doubles at data).
  GroupSplineVariables(KnotSequence knots, double* data, std::string name = "q")
      : GroupSplineVariables(knots, detail::contiguous_vertices(data, knots.num_control_vertices(), G::kAmbientDim),
                             std::move(name)) {}

  /// The knot sequence.
  const KnotSequence& knots() const { return knots_; }
  /// The ambient memory of each control vertex (not owned).
  const std::vector<double*>& vertices() const { return vertices_; }

  /// Per-segment caching (ctopt/spline/segment_cache.hpp): creates the spline's SegmentCache (once;
  /// copies of this object share it) and registers its refresh with `problem`
  /// (ctopt/expr/segment_cache_refresh.hpp), so that before each evaluation pass of that problem's
  /// solver the increments log(g_{k−1}⁻¹ g_k) and their Jacobian factors are computed once for all
  /// residuals. Leaves built AFTER this call use the cache; results are bit-identical to uncached
  /// evaluation, which every leaf falls back to when the vertex values differ from the cache's.
  /// Call it once per problem the leaves are added to.
  void cache_segments(Problem& problem) {
    if (segment_cache_ == nullptr) segment_cache_ = std::make_shared<SegmentCache<G>>(static_cast<int>(vertices_.size()));
    problem.add_evaluation_callback(std::make_shared<SegmentCacheRefresh<G>>(
        segment_cache_, std::vector<const double*>(vertices_.begin(), vertices_.end())));
  }
  /// The spline's SegmentCache (nullptr before cache_segments()).
  std::shared_ptr<const SegmentCache<G>> segment_cache() const { return segment_cache_; }

  /// g(t) (Eq. 12).
  auto value(double t) const { return make<SplineQuantity::kValue>(t); }
  /// d^K g/dt^K in ambient coordinates, K = 1 … 3 (Eq. 15–17; the value itself is value(t)).
  template <int K>
  auto derivative(double t) const {
    static_assert(K >= 1 && K <= 3, "ctopt::expr: group-spline derivative<K> supports K = 1 … 3 (K = 0: value(t))");
    return make<K == 1   ? SplineQuantity::kDerivative1
                : K == 2 ? SplineQuantity::kDerivative2
                         : SplineQuantity::kDerivative3>(t);
  }
  /// w with ġ g⁻¹ = hat(w) (tangent coordinates).
  auto body_rate(double t) const { return make<SplineQuantity::kBodyRate>(t); }
  /// d^K w/dt^K, K = 0 … 2 (K = 0 is body_rate).
  template <int K>
  auto body_rate_derivative(double t) const {
    static_assert(K >= 0 && K <= 2, "ctopt::expr: body_rate_derivative<K> supports K = 0 … 2");
    return make<K == 0 ? SplineQuantity::kBodyRate
                : K == 1 ? SplineQuantity::kBodyRateDerivative1
                         : SplineQuantity::kBodyRateDerivative2>(t);
  }
  /// Rotation splines: ω_b (S3: −2 W(q̇ q⁻¹), Eq. 36; SO3: −vee(Ṙ Rᵀ)).
  auto angular_velocity_body(double t) const requires detail::is_rotation_group_v<G> {
    return make<SplineQuantity::kOmegaBody>(t);
  }
  /// Rotation splines: ω_a = C(g)ᵀ ω_b (S3: −2 W(q⁻¹ q̇), Eq. 35).
  auto angular_velocity_inertial(double t) const requires detail::is_rotation_group_v<G> {
    return make<SplineQuantity::kOmegaInertial>(t);
  }
  /// Rotation splines: α_b = dω_b/dt (S3: −2 W(q̈ q⁻¹), Eq. 37).
  auto angular_acceleration_body(double t) const requires detail::is_rotation_group_v<G> {
    return make<SplineQuantity::kAlphaBody>(t);
  }
  /// Rotation splines: [ω_b; α_b] stacked (6-vector) from ONE kernel evaluation and one reverse sweep;
  /// with share() and head<3>/tail<3> (ctopt/expr/segment.hpp) a residual using both rates (the
  /// Euler dynamics, Eq. 54) pays for one spline evaluation instead of two.
  auto angular_velocity_and_acceleration_body(double t) const requires detail::is_rotation_group_v<G> {
    return make<SplineQuantity::kOmegaAlphaBody>(t);
  }
  /// Rotation splines: the body angular jerk dα_b/dt (Eq. 37 differentiated once more).
  auto angular_jerk_body(double t) const requires detail::is_rotation_group_v<G> {
    return make<SplineQuantity::kJerkBody>(t);
  }

 private:
  template <SplineQuantity Q>
  GroupSplineAt<G, O, Q> make(double t) const {
    const CumulativeBasisValues<O> basis = cumulative_basis<O>(knots_, t);
    std::array<VariableSlot, O> slots;
    for (int j = 0; j < O; ++j) {
      slots[j] = VariableSlot{vertices_[static_cast<std::size_t>(basis.first_vertex + j)], G::kAmbientDim, G::kDof,
                              &group_left_plus<G>, G::kName.data(), -1};
    }
    return GroupSplineAt<G, O, Q>(slots, basis.beta, t, basis.first_vertex, name_, segment_cache_);
  }
  KnotSequence knots_;
  std::vector<double*> vertices_;
  std::string name_;
  std::shared_ptr<SegmentCache<G>> segment_cache_;
};

/// The K-th time derivative of an Rⁿ B-spline at a fixed t: Σ_j b_j^(K)(t) c_{s+j} (Eq. 10).
template <int N, int O, int K>
class VectorSplineAt : public ExpressionTag {
 public:
  using Value = Mat<N, 1>;               ///< the type of the value this node produces
  static constexpr int kTangentDim = N;  ///< dimension of the value's tangent space (columns of the adjoint)
  /// True if the subtree uses a design variable (otherwise backward() is skipped).
  static constexpr bool kDependsOnVariables = true;
  struct Cache {};

  /// The leaf for active vertices `slots` with basis weights b_j^(K)(t) `weights`, printed as `name`.
  VectorSplineAt(std::array<VariableSlot, O> slots, Mat<O, 1> weights, double t, std::string name)
      : slots_(slots), weights_(weights), t_(t), name_(std::move(name)) {}

  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache&) const {
    Value v = Value::Zero();
    for (int j = 0; j < O; ++j) v += weights_(j) * Eigen::Map<const Value>(ctx.read(slots_[j]));
    return v;
  }
  /// Backward pass: adds adj times the leaf's Jacobians into the blocks of its active vertices.
  template <int R>
  void backward(const Cache&, const Adjoint<R, N>& adj, const JacobianSink& sink) const {
    for (int j = 0; j < O; ++j) sink.template add<R, N>(slots_[j], weights_(j) * adj);
  }
  /// Calls f(VariableSlot&) for every design-variable use in the subtree (binding).
  template <class F>
  void visit_variables(F&& f) {
    for (VariableSlot& s : slots_) f(s);
  }
  /// Calls f(const VariableSlot&) for every design-variable use in the subtree.
  template <class F>
  void visit_variables(F&& f) const {
    for (const VariableSlot& s : slots_) f(s);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    if (K > 0) os << "d" << K << " ";
    os << name_ << "(t=" << format_double(t_) << ")";
  }

 private:
  std::array<VariableSlot, O> slots_;
  Mat<O, 1> weights_;
  double t_;
  std::string name_;
};

/// An Rⁿ B-spline of order O whose K control vertices (N doubles each) are design variables.
template <int N, int O>
class VectorSplineVariables {
 public:
  /// The spline on `knots` with control vertices at `vertices` (N doubles each, not owned); throws
  /// ctopt::InvalidArgument if their number is not K or one is null.
  VectorSplineVariables(KnotSequence knots, std::vector<double*> vertices, std::string name = "b")
      : knots_(std::move(knots)), vertices_(std::move(vertices)), name_(std::move(name)) {
    detail::check_vertices(knots_, O, vertices_, "VectorSplineVariables");
  }
  /// K vertices stored contiguously (K × N doubles at data).
  VectorSplineVariables(KnotSequence knots, double* data, std::string name = "b")
      : VectorSplineVariables(knots, detail::contiguous_vertices(data, knots.num_control_vertices(), N),
                              std::move(name)) {}

  /// The knot sequence.
  const KnotSequence& knots() const { return knots_; }
  /// The memory of each control vertex (not owned).
  const std::vector<double*>& vertices() const { return vertices_; }

  /// b(t).
  auto value(double t) const { return derivative<0>(t); }
  /// d^K b/dt^K, K = 0 … 3.
  template <int K>
  VectorSplineAt<N, O, K> derivative(double t) const {
    static_assert(K >= 0 && K <= 3, "ctopt::expr: vector-spline derivative<K> supports K = 0 … 3");
    const BasisValues<O> basis = basis_values<O>(knots_, t);
    std::array<VariableSlot, O> slots;
    for (int j = 0; j < O; ++j) {
      slots[j] = VariableSlot{vertices_[static_cast<std::size_t>(basis.first_vertex + j)], N, N, &euclidean_plus<N>,
                              "Rn", -1};
    }
    return VectorSplineAt<N, O, K>(slots, basis.b.col(K), t, name_);
  }

 private:
  KnotSequence knots_;
  std::vector<double*> vertices_;
  std::string name_;
};

}  // namespace ctopt::expr
