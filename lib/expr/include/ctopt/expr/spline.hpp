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
/// What a leaf stores is small, since a problem holds one per reading: a pointer to its spline's
/// vertex table (shared by all leaves of the spline: vertex memory and name), its first active
/// vertex, the O slots binding gave them, the basis columns its quantity needs (derivatives 0 …
/// level) and t — 120 to 260 bytes at order 6.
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
/// What all leaves of one spline share, held once per spline instead of once per leaf: the memory
/// of every control vertex and the spline's printed name. A leaf keeps a pointer to it, its first
/// active vertex and, per active vertex, only the slot binding assigned (ctopt/expr/linearize.hpp).
struct SplineVertexTable {
  std::vector<double*> vertices;  ///< ambient memory of control vertex k (not owned)
  std::string name;               ///< the spline's name in printed expressions
};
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
/// The checked table of a spline's vertices (check_vertices) and its name.
inline std::shared_ptr<const SplineVertexTable> make_vertex_table(const KnotSequence& knots, int order,
                                                                  std::vector<double*> vertices, std::string name,
                                                                  const char* where) {
  check_vertices(knots, order, vertices, where);
  return std::make_shared<const SplineVertexTable>(SplineVertexTable{std::move(vertices), std::move(name)});
}
/// Throws unless `table` holds the vertices first_vertex … first_vertex + order − 1.
inline void check_active_vertices(const SplineVertexTable* table, int first_vertex, int order, const char* where) {
  if (table == nullptr) throw InvalidArgument(std::string(where) + ": the vertex table is a null pointer");
  const std::size_t size = table->vertices.size();
  if (first_vertex < 0 || static_cast<std::size_t>(first_vertex) + static_cast<std::size_t>(order) > size) {
    throw InvalidArgument(std::string(where) + ": active vertices " + std::to_string(first_vertex) + " … " +
                          std::to_string(first_vertex + order - 1) + ", expected them within the spline's " +
                          std::to_string(size) + " control vertices");
  }
}

/// The O active vertices of a spline leaf: its spline's vertex table (shared), the first active
/// vertex and the slot binding gave each (−1: unbound). `make(memory, slot)` turns a vertex into
/// the leaf's VariableSlot (its sizes and chart).
template <int O>
class ActiveVertices {
 public:
  /// Vertices first … first + O − 1 of `table`; throws ctopt::InvalidArgument (naming `where`) if
  /// the table is null or too short.
  ActiveVertices(std::shared_ptr<const SplineVertexTable> table, int first, const char* where)
      : table_(std::move(table)), first_(first) {
    check_active_vertices(table_.get(), first_, O, where);
    slots_.fill(-1);
  }
  /// Index of the first active vertex.
  int first() const { return first_; }
  /// The spline's name.
  const std::string& name() const { return table_->name; }
  /// The memory of active vertex j.
  double* memory(int j) const { return table_->vertices[static_cast<std::size_t>(first_ + j)]; }
  /// The slot of active vertex j.
  int slot(int j) const { return slots_[static_cast<std::size_t>(j)]; }
  /// The coordinates of active vertex j in this pass (as EvalContext::read).
  const double* read(const EvalContext& ctx, int j) const {
    const int s = slot(j);
    return (ctx.parameters != nullptr && s >= 0) ? ctx.parameters[s] : memory(j);
  }
  /// Binding: f(VariableSlot&) for each active vertex, keeping the slot f assigns.
  template <class Make, class F>
  void bind(const Make& make, F&& f) {
    for (int j = 0; j < O; ++j) {
      VariableSlot v = make(memory(j), slot(j));
      f(v);
      slots_[static_cast<std::size_t>(j)] = v.slot;
    }
  }
  /// f(const VariableSlot&) for each active vertex.
  template <class Make, class F>
  void visit(const Make& make, F&& f) const {
    for (int j = 0; j < O; ++j) {
      const VariableSlot v = make(memory(j), slot(j));
      f(v);
    }
  }

 private:
  std::shared_ptr<const SplineVertexTable> table_;
  std::array<int, O> slots_;
  int first_;
};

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
  // The basis columns (derivatives 0 … level) the kernel reads at this leaf's level.
  static constexpr int kBasisColumns = static_cast<int>(kLevel) + 1;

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

  /// The leaf for the active vertices first_vertex … first_vertex + O − 1 of the spline whose
  /// vertices and name are in `table` (unbound), with basis `beta` at t; with a `segment_cache` (of
  /// the whole spline) the vertex-pair increments are looked up there. Throws ctopt::InvalidArgument
  /// if the table is null or has fewer than first_vertex + O vertices.
  GroupSplineAt(std::shared_ptr<const detail::SplineVertexTable> table, Mat<O, 4> beta, double t, int first_vertex,
                std::shared_ptr<const SegmentCache<G>> segment_cache = nullptr)
      : vertices_(std::move(table), first_vertex, "GroupSplineAt"),
        beta_(beta.template leftCols<kBasisColumns>()),
        t_(t),
        segment_cache_(std::move(segment_cache)) {}

  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache& c) const {
    std::array<const double*, O> values;
    for (int j = 0; j < O; ++j) values[static_cast<std::size_t>(j)] = vertices_.read(ctx, j);
    // The increments from the spline's SegmentCache if it was made from exactly these values
    // (bit-identical results), otherwise computed here.
    const SegmentIncrement<G>* increments =
        segment_cache_ ? segment_cache_->template lookup<O>(vertices_.first(), values, ctx.want_jacobians) : nullptr;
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
    for (int j = 0; j < O; ++j) sink.template add<R, D>(vertices_.slot(j), out[j]);
  }

  /// Calls f(VariableSlot&) for every design-variable use in the subtree (binding): one per active
  /// vertex; the slot f assigns is kept.
  template <class F>
  void visit_variables(F&& f) {
    vertices_.bind(&make_variable, f);
  }
  /// Calls f(const VariableSlot&) for every design-variable use in the subtree.
  template <class F>
  void visit_variables(F&& f) const {
    vertices_.visit(&make_variable, f);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    constexpr const char* kPrefix[] = {"",         "d1 ",         "d2 ",          "d3 ",
                                       "w ",       "d1 w ",       "d2 w ",        "omega_body ",
                                       "omega_inertial ", "alpha_body ", "jerk_body ", "omega_alpha_body "};
    os << kPrefix[static_cast<int>(Q)] << vertices_.name() << "(t=" << format_double(t_) << ")";
  }
  /// Index of the first active control vertex.
  int first_vertex() const { return vertices_.first(); }
  /// True if the leaf looks its increments up in a SegmentCache.
  bool uses_segment_cache() const { return segment_cache_ != nullptr; }
  /// The design variable of active vertex j = 0 … O − 1 (its memory, chart and bound slot).
  VariableSlot variable(int j) const { return make_variable(vertices_.memory(j), vertices_.slot(j)); }

 private:
  /// A group vertex as a design variable: G's ambient coordinates, left chart.
  static VariableSlot make_variable(double* memory, int slot) {
    return VariableSlot{memory, G::kAmbientDim, G::kDof, &group_left_plus<G>, G::kName.data(), slot};
  }

  detail::ActiveVertices<O> vertices_;
  Mat<O, kBasisColumns> beta_;  // the cumulative basis at t, derivatives 0 … level
  double t_;
  std::shared_ptr<const SegmentCache<G>> segment_cache_;
};

/// A G-valued spline of order O whose K control vertices are design variables (see header).
template <LieGroup G, int O>
class GroupSplineVariables {
 public:
  /// K = knots.num_control_vertices() vertices, each G::kAmbientDim doubles at vertices[k].
  GroupSplineVariables(KnotSequence knots, std::vector<double*> vertices, std::string name = "q")
      : knots_(std::move(knots)),
        table_(detail::make_vertex_table(knots_, O, std::move(vertices), std::move(name), "GroupSplineVariables")) {}
  /// K vertices stored contiguously (K × G::kAmbientDim doubles at data).
  GroupSplineVariables(KnotSequence knots, double* data, std::string name = "q")
      : GroupSplineVariables(knots, detail::contiguous_vertices(data, knots.num_control_vertices(), G::kAmbientDim),
                             std::move(name)) {}

  /// The knot sequence.
  const KnotSequence& knots() const { return knots_; }
  /// The ambient memory of each control vertex (not owned).
  const std::vector<double*>& vertices() const { return table_->vertices; }

  /// Per-segment caching (ctopt/spline/segment_cache.hpp): creates the spline's SegmentCache (once;
  /// copies of this object share it) and registers its refresh with `problem`
  /// (ctopt/expr/segment_cache_refresh.hpp), so that before each evaluation pass of that problem's
  /// solver the increments log(g_{k−1}⁻¹ g_k) and their Jacobian factors are computed once for all
  /// residuals. Leaves built AFTER this call use the cache; results are bit-identical to uncached
  /// evaluation, which every leaf falls back to when the vertex values differ from the cache's.
  /// Call it once per problem the leaves are added to.
  void cache_segments(Problem& problem) {
    const std::vector<double*>& v = table_->vertices;
    if (segment_cache_ == nullptr) segment_cache_ = std::make_shared<SegmentCache<G>>(static_cast<int>(v.size()));
    problem.add_evaluation_callback(
        std::make_shared<SegmentCacheRefresh<G>>(segment_cache_, std::vector<const double*>(v.begin(), v.end())));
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
    return GroupSplineAt<G, O, Q>(table_, basis.beta, t, basis.first_vertex, segment_cache_);
  }
  KnotSequence knots_;
  std::shared_ptr<const detail::SplineVertexTable> table_;  // shared with every leaf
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

  /// The leaf for the active vertices first_vertex … first_vertex + O − 1 of the spline whose
  /// vertices and name are in `table` (unbound), with basis weights b_j^(K)(t) `weights`. Throws
  /// ctopt::InvalidArgument if the table is null or has fewer than first_vertex + O vertices.
  VectorSplineAt(std::shared_ptr<const detail::SplineVertexTable> table, Mat<O, 1> weights, double t, int first_vertex)
      : vertices_(std::move(table), first_vertex, "VectorSplineAt"), weights_(weights), t_(t) {}

  /// Forward pass: the node's value at the current point; fills the cache for backward().
  Value forward(const EvalContext& ctx, Cache&) const {
    Value v = Value::Zero();
    for (int j = 0; j < O; ++j) v += weights_(j) * Eigen::Map<const Value>(vertices_.read(ctx, j));
    return v;
  }
  /// Backward pass: adds adj times the leaf's Jacobians into the blocks of its active vertices.
  template <int R>
  void backward(const Cache&, const Adjoint<R, N>& adj, const JacobianSink& sink) const {
    for (int j = 0; j < O; ++j) sink.template add<R, N>(vertices_.slot(j), weights_(j) * adj);
  }
  /// Calls f(VariableSlot&) for every design-variable use in the subtree (binding): one per active
  /// vertex; the slot f assigns is kept.
  template <class F>
  void visit_variables(F&& f) {
    vertices_.bind(&make_variable, f);
  }
  /// Calls f(const VariableSlot&) for every design-variable use in the subtree.
  template <class F>
  void visit_variables(F&& f) const {
    vertices_.visit(&make_variable, f);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    if (K > 0) os << "d" << K << " ";
    os << vertices_.name() << "(t=" << format_double(t_) << ")";
  }
  /// Index of the first active control vertex.
  int first_vertex() const { return vertices_.first(); }
  /// The design variable of active vertex j = 0 … O − 1 (its memory, chart and bound slot).
  VariableSlot variable(int j) const { return make_variable(vertices_.memory(j), vertices_.slot(j)); }

 private:
  /// A vector vertex as a design variable: N coordinates, x + δ.
  static VariableSlot make_variable(double* memory, int slot) {
    return VariableSlot{memory, N, N, &euclidean_plus<N>, "Rn", slot};
  }

  detail::ActiveVertices<O> vertices_;
  Mat<O, 1> weights_;
  double t_;
};

/// An Rⁿ B-spline of order O whose K control vertices (N doubles each) are design variables.
template <int N, int O>
class VectorSplineVariables {
 public:
  /// The spline on `knots` with control vertices at `vertices` (N doubles each, not owned); throws
  /// ctopt::InvalidArgument if their number is not K or one is null.
  VectorSplineVariables(KnotSequence knots, std::vector<double*> vertices, std::string name = "b")
      : knots_(std::move(knots)),
        table_(detail::make_vertex_table(knots_, O, std::move(vertices), std::move(name), "VectorSplineVariables")) {}
  /// K vertices stored contiguously (K × N doubles at data).
  VectorSplineVariables(KnotSequence knots, double* data, std::string name = "b")
      : VectorSplineVariables(knots, detail::contiguous_vertices(data, knots.num_control_vertices(), N),
                              std::move(name)) {}

  /// The knot sequence.
  const KnotSequence& knots() const { return knots_; }
  /// The memory of each control vertex (not owned).
  const std::vector<double*>& vertices() const { return table_->vertices; }

  /// b(t).
  auto value(double t) const { return derivative<0>(t); }
  /// d^K b/dt^K, K = 0 … 3.
  template <int K>
  VectorSplineAt<N, O, K> derivative(double t) const {
    static_assert(K >= 0 && K <= 3, "ctopt::expr: vector-spline derivative<K> supports K = 0 … 3");
    const BasisValues<O> basis = basis_values<O>(knots_, t);
    return VectorSplineAt<N, O, K>(table_, basis.b.col(K), t, basis.first_vertex);
  }

 private:
  KnotSequence knots_;
  std::shared_ptr<const detail::SplineVertexTable> table_;  // shared with every leaf
};

}  // namespace ctopt::expr
