/// \file
/// ctopt/expr/spline_parameters.hpp — a spline whose control vertices are design variables, owning
/// their memory.
///
/// GroupSplineVariables and VectorSplineVariables (ctopt/expr/spline.hpp) make expression leaves
/// over vertex memory that the caller owns and must keep in place for as long as a problem uses it.
/// SplineParameters and VectorSplineParameters own that memory instead, and know how to start from
/// a fit and how to hand the solved curve back:
///
///     auto q = expr::SplineParameters<S3, 4>::fit(knots, times, samples, "q_BI");  // Section III.G
///     expr::VectorSplineParameters<3, 4> b(bias_knots, Eigen::Vector3d::Zero(), "b");  // or ::fit(...)
///     expr::add_residual(problem, reading.rate - q.angular_velocity_body(reading.t) - b.value(reading.t), S);
///     ctopt::solve(problem, options);
///     const LieSpline<S3, 4> attitude = q.to_spline();   // the solved curve, queryable at any time
///
/// Each is the leaf factory of its memory (it derives from GroupSplineVariables<G, O> or
/// VectorSplineVariables<N, O>), so every leaf of spline.hpp is called on it directly:
/// q.value(t), q.angular_velocity_body(t), b.derivative<1>(t), and q.cache_segments(problem).
///
/// The memory is one std::vector of K × kAmbientDim doubles that is never resized. Moving the
/// object moves that vector's buffer, so leaves already built and the problems they were added to
/// keep pointing at valid vertices; copying is deleted (a copy would be other design variables).
/// set() overwrites the vertices in place (e.g. to restart a solve); to_spline() reads them back as
/// a LieSpline, projected onto the group (the solver's updates leave round-off off the group's
/// manifold), and VectorSplineParameters::evaluate(t, k) evaluates the Rⁿ spline as numbers.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ctopt/core/error.hpp"
#include "ctopt/expr/spline.hpp"
#include "ctopt/lie/rn.hpp"
#include "ctopt/spline/basis.hpp"
#include "ctopt/spline/fit.hpp"
#include "ctopt/spline/knot_sequence.hpp"
#include "ctopt/spline/lie_spline.hpp"

namespace ctopt::expr {

namespace detail {

/// The owned vertex memory: a base class so that it exists before the leaf factory that points
/// into it is constructed.
struct OwnedVertexMemory {
  /// `size` zero doubles.
  explicit OwnedVertexMemory(std::size_t size) : vertex_memory(size, 0.0) {}
  std::vector<double> vertex_memory;  ///< K × kAmbientDim doubles, vertex k at k × kAmbientDim
};

/// Throws ctopt::InvalidArgument unless `given` vertices are the K = `expected` of the knots.
inline void check_vertex_count(const char* who, std::size_t given, int expected) {
  if (given != static_cast<std::size_t>(expected)) {
    throw InvalidArgument(std::string(who) + ": " + std::to_string(given) + " control vertices, expected " +
                          std::to_string(expected) + " (knots.num_control_vertices())");
  }
}

}  // namespace detail

/// A G-valued spline of order O with owned control vertices that are design variables (see the
/// header comment).
template <LieGroup G, int O>
class SplineParameters : private detail::OwnedVertexMemory, public GroupSplineVariables<G, O> {
 public:
  /// The spline on `knots` (order O) starting at `vertices` (K = knots.num_control_vertices() of
  /// them). Throws ctopt::InvalidArgument for knots of another order or another number of vertices.
  SplineParameters(KnotSequence knots, std::span<const G> vertices, std::string name = "q")
      : detail::OwnedVertexMemory(static_cast<std::size_t>(knots.num_control_vertices() * G::kAmbientDim)),
        GroupSplineVariables<G, O>(knots, vertex_memory.data(), std::move(name)) {
    set(vertices);
  }
  /// The same from a vector of vertices.
  SplineParameters(KnotSequence knots, const std::vector<G>& vertices, std::string name = "q")
      : SplineParameters(std::move(knots), std::span<const G>(vertices), std::move(name)) {}
  /// The spline on `knots` starting at the initialization fit of Section III.G to the samples
  /// (ctopt/spline/fit.hpp: for S3 the samples' signs are associated first). Throws like
  /// fit_control_vertices.
  static SplineParameters fit(const KnotSequence& knots, std::span<const double> times, std::span<const G> samples,
                              std::string name = "q", const FitOptions& options = {}) {
    return SplineParameters(knots, fit_control_vertices<G>(knots, times, samples, options), std::move(name));
  }

  SplineParameters(SplineParameters&&) noexcept = default;             ///< keeps the vertex buffer
  SplineParameters& operator=(SplineParameters&&) noexcept = default;  ///< keeps the vertex buffer
  SplineParameters(const SplineParameters&) = delete;
  SplineParameters& operator=(const SplineParameters&) = delete;

  /// K, the number of control vertices.
  int num_vertices() const { return this->knots().num_control_vertices(); }
  /// Control vertex k as it is now (projected onto G). Throws ctopt::InvalidArgument for k outside [0, K).
  G vertex(int k) const {
    if (k < 0 || k >= num_vertices()) {
      throw InvalidArgument("SplineParameters::vertex: index " + std::to_string(k) + ", expected 0 … " +
                            std::to_string(num_vertices() - 1));
    }
    return G::project(Eigen::Map<const typename G::Ambient>(vertex_memory.data() + k * G::kAmbientDim));
  }
  /// All K control vertices as they are now (projected onto G).
  std::vector<G> vertices_now() const {
    std::vector<G> out;
    out.reserve(static_cast<std::size_t>(num_vertices()));
    for (int k = 0; k < num_vertices(); ++k) out.push_back(vertex(k));
    return out;
  }
  /// Overwrites the K control vertices in place (the leaves and problems see the new values).
  /// Throws ctopt::InvalidArgument for another number of vertices.
  void set(std::span<const G> vertices) {
    detail::check_vertex_count("SplineParameters::set", vertices.size(), num_vertices());
    for (std::size_t k = 0; k < vertices.size(); ++k) {
      Eigen::Map<typename G::Ambient>(vertex_memory.data() + k * G::kAmbientDim) = vertices[k].coeffs();
    }
  }
  /// The curve through the current vertices (after a solve: the estimate), as a LieSpline.
  LieSpline<G, O> to_spline() const { return LieSpline<G, O>(this->knots(), vertices_now()); }
};

/// An Rⁿ B-spline of order O with owned control vertices that are design variables (see the
/// header comment), e.g. a gyro bias b(t).
template <int N, int O>
class VectorSplineParameters : private detail::OwnedVertexMemory, public VectorSplineVariables<N, O> {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;  ///< a vertex, and the value of the spline

  /// The spline on `knots` (order O) with every vertex at `constant` (a constant function).
  VectorSplineParameters(KnotSequence knots, const Vector& constant, std::string name = "b")
      : detail::OwnedVertexMemory(static_cast<std::size_t>(knots.num_control_vertices() * N)),
        VectorSplineVariables<N, O>(knots, vertex_memory.data(), std::move(name)) {
    for (int k = 0; k < num_vertices(); ++k) Eigen::Map<Vector>(vertex_memory.data() + k * N) = constant;
  }
  /// The spline on `knots` starting at `vertices` (K of them). Throws ctopt::InvalidArgument for
  /// another number of vertices.
  VectorSplineParameters(KnotSequence knots, std::span<const Vector> vertices, std::string name = "b")
      : VectorSplineParameters(std::move(knots), Vector::Zero(), std::move(name)) {
    set(vertices);
  }

  /// The spline on `knots` starting at the ordinary B-spline fit of Section III.G to the samples
  /// (one column per time; fit_additive_spline with `options`). Throws like fit_additive_spline.
  static VectorSplineParameters fit(const KnotSequence& knots, std::span<const double> times,
                                    const Eigen::Matrix<double, N, Eigen::Dynamic>& samples, std::string name = "b",
                                    const FitOptions& options = {}) {
    const Eigen::MatrixXd c = fit_additive_spline(knots, times, samples, options);
    VectorSplineParameters out(knots, Vector::Zero(), std::move(name));
    for (Eigen::Index k = 0; k < c.cols(); ++k) Eigen::Map<Vector>(out.vertex_memory.data() + k * N) = c.col(k);
    return out;
  }

  /// The same fit with the samples as one vector per time. Throws like fit_additive_spline, and
  /// ctopt::InvalidArgument for another number of samples than times.
  static VectorSplineParameters fit(const KnotSequence& knots, std::span<const double> times,
                                    std::span<const Vector> samples, std::string name = "b",
                                    const FitOptions& options = {}) {
    if (samples.size() != times.size()) {
      throw InvalidArgument("VectorSplineParameters::fit: " + std::to_string(times.size()) + " times but " +
                            std::to_string(samples.size()) + " samples, expected one sample per time");
    }
    Eigen::Matrix<double, N, Eigen::Dynamic> columns(N, static_cast<Eigen::Index>(samples.size()));
    for (std::size_t k = 0; k < samples.size(); ++k) columns.col(static_cast<Eigen::Index>(k)) = samples[k];
    return fit(knots, times, columns, std::move(name), options);
  }

  VectorSplineParameters(VectorSplineParameters&&) noexcept = default;             ///< keeps the vertex buffer
  VectorSplineParameters& operator=(VectorSplineParameters&&) noexcept = default;  ///< keeps the vertex buffer
  VectorSplineParameters(const VectorSplineParameters&) = delete;
  VectorSplineParameters& operator=(const VectorSplineParameters&) = delete;

  /// K, the number of control vertices.
  int num_vertices() const { return this->knots().num_control_vertices(); }
  /// Control vertex k as it is now. Throws ctopt::InvalidArgument for k outside [0, K).
  Vector vertex(int k) const {
    if (k < 0 || k >= num_vertices()) {
      throw InvalidArgument("VectorSplineParameters::vertex: index " + std::to_string(k) + ", expected 0 … " +
                            std::to_string(num_vertices() - 1));
    }
    return Eigen::Map<const Vector>(vertex_memory.data() + k * N);
  }
  /// Overwrites the K control vertices in place. Throws ctopt::InvalidArgument for another number.
  void set(std::span<const Vector> vertices) {
    detail::check_vertex_count("VectorSplineParameters::set", vertices.size(), num_vertices());
    for (std::size_t k = 0; k < vertices.size(); ++k) Eigen::Map<Vector>(vertex_memory.data() + k * N) = vertices[k];
  }
  /// d^K b/dt^K at t from the current vertices, as a number (K = 0 … 3; Eq. 10 and its derivatives).
  /// Throws ctopt::InvalidArgument for t outside the valid range or K outside 0 … 3.
  Vector evaluate(double t, int derivative_order = 0) const {
    if (derivative_order < 0 || derivative_order > 3) {
      throw InvalidArgument("VectorSplineParameters::evaluate: derivative order " + std::to_string(derivative_order) +
                            ", expected 0 … 3");
    }
    const BasisValues<O> basis = basis_values<O>(this->knots(), t);
    Vector out = Vector::Zero();
    for (int j = 0; j < O; ++j) out += basis.b(j, derivative_order) * vertex(basis.first_vertex + j);
    return out;
  }
};

}  // namespace ctopt::expr
