/// \file
/// ctopt/expr/linearize.hpp — binding design variables and evaluating an expression with its Jacobians.
///
///     bind_variables(e)   assigns every design-variable use in e a slot: the index of its memory in the
///                         list of distinct variables (first-use order) and returns that list; the same
///                         memory used twice gets one slot, so its Jacobian contributions are summed.
///                         Throws ctopt::InvalidArgument for a null pointer, the same memory used with two
///                         different shapes, or two variables whose memory overlaps.
///     evaluate(e)         the value (reads the variables' own memory).
///     linearize(e)        the value and one Jacobian block per distinct variable (dynamic matrices,
///                         rows = tangent dimension of the value in its chart, cols = the variable's
///                         tangent size) — for tests and debugging; the solver path is residual.hpp.
///     evaluate_root(...)  the allocation-free core used by the solver adapter.
#pragma once

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ctopt/core/error.hpp"
#include "ctopt/expr/node.hpp"
#include "ctopt/solver/residual_function.hpp"

namespace ctopt::expr {

/// Assigns slots to every variable use in `e` (see header) and returns the distinct variables.
template <Expression E>
std::vector<VariableSlot> bind_variables(E& e) {
  std::vector<VariableSlot> vars;
  e.visit_variables([&vars](VariableSlot& v) {
    if (v.data == nullptr) {
      throw InvalidArgument(std::string("ctopt::expr: a ") + v.kind + " design variable is bound to a null pointer");
    }
    for (std::size_t i = 0; i < vars.size(); ++i) {
      const VariableSlot& u = vars[i];
      if (u.data == v.data) {
        if (u.ambient_size != v.ambient_size || u.tangent_size != v.tangent_size) {
          throw InvalidArgument(std::string("ctopt::expr: the memory of design variable ") + std::to_string(i) +
                                " is used both as " + u.kind + " (ambient size " + std::to_string(u.ambient_size) +
                                ") and as " + v.kind + " (ambient size " + std::to_string(v.ambient_size) +
                                "); expected one shape per variable");
        }
        v.slot = static_cast<int>(i);
        return;
      }
      const auto a0 = reinterpret_cast<std::uintptr_t>(u.data);
      const auto b0 = reinterpret_cast<std::uintptr_t>(v.data);
      const auto a1 = a0 + sizeof(double) * static_cast<std::size_t>(u.ambient_size);
      const auto b1 = b0 + sizeof(double) * static_cast<std::size_t>(v.ambient_size);
      if (a0 < b1 && b0 < a1) {
        throw InvalidArgument(std::string("ctopt::expr: design variables ") + std::to_string(i) + " (" + u.kind +
                              ") and a new " + v.kind +
                              " variable overlap in memory; expected disjoint parameter blocks");
      }
    }
    v.slot = static_cast<int>(vars.size());
    vars.push_back(v);
  });
  return vars;
}

/// Forward pass from the root (caches in `cache`; `ctx` must be fresh for every evaluation).
template <Expression E>
value_t<E> forward_root(const E& e, const EvalContext& ctx, typename E::Cache& cache) {
  return e.forward(ctx, cache);
}

/// Columns of the Jacobian block of a variable (its tangent size), from a bound variable or from
/// its solver block sizes.
inline int tangent_size_of(const VariableSlot& v) { return v.tangent_size; }
/// Columns of the Jacobian block of a variable (its tangent size), from its solver block sizes.
inline int tangent_size_of(const ParameterBlockSize& s) { return s.tangent; }

/// Backward pass from the root with the identity adjoint (D × D, D = the root's tangent dimension)
/// into the requested blocks (jacobians[i], i < variables.size(), each D × tangent size of
/// variables[i]: a list of VariableSlot or of ParameterBlockSize); blocks that receive no
/// contribution are zeroed.
template <Expression E, class VariableList>
void backward_root(const E& e, const typename E::Cache& cache, double* const* jacobians,
                   const VariableList& variables) {
  constexpr int D = E::kTangentDim;
  const std::size_t n = variables.size();
  for (std::size_t i = 64; i < n; ++i) {
    if (jacobians[i] != nullptr) std::fill_n(jacobians[i], D * tangent_size_of(variables[i]), 0.0);
  }
  JacobianSink sink{jacobians};
  if constexpr (E::kDependsOnVariables) {
    const Adjoint<D, D> identity = Adjoint<D, D>::Identity();
    e.template backward<D>(cache, identity, sink);
  }
  for (std::size_t i = 0; i < n && i < 64; ++i) {
    if (jacobians[i] != nullptr && (sink.written & (std::uint64_t{1} << i)) == 0) {
      std::fill_n(jacobians[i], D * tangent_size_of(variables[i]), 0.0);
    }
  }
}

/// The value of `e`, reading the variables' own memory.
template <Expression E>
value_t<E> evaluate(const E& e) {
  typename E::Cache cache;
  return forward_root(e, EvalContext(), cache);
}

/// Value and Jacobian blocks of an expression (see header).
template <Expression E>
struct Linearization {
  value_t<E> value;                        ///< the value of the expression
  std::vector<VariableSlot> variables;    ///< distinct variables, in first-use order
  std::vector<Eigen::MatrixXd> jacobians;  ///< jacobians[i]: D × variables[i].tangent_size
};

/// Evaluates `e` and all its Jacobian blocks (works on a bound copy; `e` is unchanged).
template <Expression E>
Linearization<std::remove_cvref_t<E>> linearize(const E& e) {
  using T = std::remove_cvref_t<E>;
  constexpr int D = T::kTangentDim;
  T copy = e;
  std::vector<VariableSlot> vars = bind_variables(copy);
  std::vector<std::vector<double>> storage(vars.size());
  std::vector<double*> blocks(vars.size());
  for (std::size_t i = 0; i < vars.size(); ++i) {
    storage[i].assign(static_cast<std::size_t>(D * vars[i].tangent_size), 0.0);
    blocks[i] = storage[i].data();
  }
  typename T::Cache cache;
  value_t<T> value = forward_root(copy, EvalContext(), cache);
  backward_root(copy, cache, blocks.data(), vars);
  std::vector<Eigen::MatrixXd> jac(vars.size());
  for (std::size_t i = 0; i < vars.size(); ++i) {
    jac[i] = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        storage[i].data(), D, vars[i].tangent_size);
  }
  return Linearization<T>{std::move(value), std::move(vars), std::move(jac)};
}

}  // namespace ctopt::expr
