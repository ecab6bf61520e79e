/// \file
/// ctopt/expr/parameter.hpp — single design variables that own their memory.
///
///     expr::GroupParameter<S3> q_SB(S3::identity(), "q_SB");       // a mounting rotation
///     expr::VectorParameter<3> b(Eigen::Vector3d::Zero(), "b");      // a constant gyro bias
///     expr::add_residual(problem, reading.rate - q.angular_velocity_body(reading.t) - b, S);
///     ctopt::solve(problem, options);
///     q_SB.get();  b.get();                                         // the solved values
///
/// group_variable / vector_variable (ctopt/expr/variable.hpp) make a leaf over memory the caller
/// owns. A GroupParameter or VectorParameter is that leaf together with its memory: it IS the
/// expression leaf (it derives from GroupVariable<G> / VectorVariable<N>), and the memory is held
/// by a shared pointer, so the copies that expressions store of their operands all point at the
/// same design variable, and the memory lives as long as the last copy (the object, or a residual
/// block built from it). get() reads the current value (a group element projected onto G), set()
/// overwrites it. Spline-valued design variables: ctopt/expr/spline_parameters.hpp.
#pragma once

#include <memory>
#include <string>
#include <utility>

#include <Eigen/Core>

#include "ctopt/expr/variable.hpp"

namespace ctopt::expr {

namespace detail {

/// The owned coordinates of a single design variable, shared by the copies of its leaf; a base
/// class so that it exists before the leaf that points into it is constructed.
template <int D>
struct SharedParameterMemory {
  /// D doubles set to `initial`.
  explicit SharedParameterMemory(const Eigen::Matrix<double, D, 1>& initial)
      : parameter_memory(std::make_shared<Eigen::Matrix<double, D, 1>>(initial)) {}
  std::shared_ptr<Eigen::Matrix<double, D, 1>> parameter_memory;  ///< the coordinates
};

}  // namespace detail

/// A group-valued design variable of G that owns its ambient coordinates (see the header comment);
/// updated in the left chart exp(δ) ḡ like every group leaf.
template <LieGroup G>
class GroupParameter : private detail::SharedParameterMemory<G::kAmbientDim>, public GroupVariable<G> {
  using Memory = detail::SharedParameterMemory<G::kAmbientDim>;

 public:
  /// The variable starting at `initial`, printed as `name`.
  explicit GroupParameter(const G& initial, std::string name = "g")
      : Memory(initial.coeffs()), GroupVariable<G>(this->parameter_memory->data(), std::move(name)) {}

  /// The current value, projected onto G (the solver's updates leave round-off off the group).
  G get() const { return G::project(*this->parameter_memory); }
  /// Overwrites the value (every copy of the leaf sees it).
  void set(const G& value) { *this->parameter_memory = value.coeffs(); }
  /// The ambient coordinates (the memory the Problem's parameter block points at).
  double* data() const { return this->parameter_memory->data(); }
};

/// An N-vector design variable that owns its coordinates (see the header comment); updated as x + δ.
template <int N>
class VectorParameter : private detail::SharedParameterMemory<N>, public VectorVariable<N> {
  using Memory = detail::SharedParameterMemory<N>;

 public:
  using Vector = Eigen::Matrix<double, N, 1>;  ///< the value

  /// The variable starting at `initial`, printed as `name`.
  explicit VectorParameter(const Vector& initial, std::string name = "x")
      : Memory(initial), VectorVariable<N>(this->parameter_memory->data(), std::move(name)) {}

  /// The current value.
  Vector get() const { return *this->parameter_memory; }
  /// Overwrites the value (every copy of the leaf sees it).
  void set(const Vector& value) { *this->parameter_memory = value; }
  /// The coordinates (the memory the Problem's parameter block points at).
  double* data() const { return this->parameter_memory->data(); }
};

}  // namespace ctopt::expr
