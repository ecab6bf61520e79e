/// \file
/// ctopt/expr/residual.hpp — an expression as a solver residual block.
///
///     auto e = y - normalize(C_SB * rotate(q_at_t, b_I));          // Eq. (44)
///     add_residual(problem, e, sqrt_information, loss);            // adds the touched blocks once
///
/// ExpressionResidual<E> implements ctopt::ResidualFunction for a scalar- or vector-valued expression
/// E: parameters[i] / jacobians[i] belong to the i-th DISTINCT design variable of E (first-use order,
/// see bind_variables), so a variable used several times gets one Jacobian block holding the sum of
/// all contributions. Jacobians are in each block's local chart (left chart exp(δ) ḡ for groups),
/// as the solver expects. Evaluation is allocation-free and thread-safe (the cache lives on the
/// stack). A ctopt::InvalidArgument or ctopt::DomainError during evaluation (e.g. log(−1),
/// normalize(0), a non-unit quaternion) makes evaluate() return false, which the solver treats like a
/// non-finite residual.
///
/// make_residual_block(e, S, ρ) packages the function, the memory of the touched blocks, their
/// charts (ChartManifold: the same chart as the leaf) and S, ρ; make_residual_block(y, h, S, ρ) is
/// the same for the error y − h. add_residual(problem, block) adds each distinct memory block to the
/// Problem once, as a parameter block with its leaf's chart (the Problem knows which memory is which
/// block: Problem::find_parameter_block), and then the residual block; add_residual(problem, e, S, ρ)
/// makes the block too. ParameterBlockRegistry is the former, registry-based way of doing the same.
#pragma once

#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/expr/constant.hpp"
#include "ctopt/expr/arithmetic.hpp"
#include "ctopt/expr/linearize.hpp"
#include "ctopt/expr/node.hpp"
#include "ctopt/solver/loss_function.hpp"
#include "ctopt/solver/manifold.hpp"
#include "ctopt/solver/problem.hpp"
#include "ctopt/solver/residual_function.hpp"

namespace ctopt::expr {

/// The chart of a design-variable leaf as a solver Manifold (same plus function as the leaf).
class ChartManifold final : public Manifold {
 public:
  /// The chart of the variable `v` (its sizes and plus function).
  explicit ChartManifold(const VariableSlot& v) : ambient_(v.ambient_size), tangent_(v.tangent_size), plus_(v.plus) {}
  int ambient_size() const override { return ambient_; }
  int tangent_size() const override { return tangent_; }
  void plus(const double* x, const double* delta, double* x_plus) const override {
    if (x_plus == x) {
      double tmp[64];
      if (ambient_ > 64) throw InvalidArgument("ctopt::expr::ChartManifold: aliasing plus needs ambient size <= 64");
      plus_(x, delta, tmp);
      for (int i = 0; i < ambient_; ++i) x_plus[i] = tmp[i];
    } else {
      plus_(x, delta, x_plus);
    }
  }

 private:
  int ambient_, tangent_;
  PlusFunction plus_;
};

/// A ResidualFunction evaluating a scalar- or vector-valued expression (see header).
template <Expression E>
class ExpressionResidual final : public ResidualFunction {
  static_assert(is_scalar_v<E> || is_vector_v<E>,
                "ctopt::expr: a residual expression must be scalar- or vector-valued (use log(...) for group errors)");
  static constexpr int kDim = E::kTangentDim;

 public:
  /// Copies/moves the expression and binds its design variables.
  explicit ExpressionResidual(E e)
      : expr_(std::move(e)), num_variables_(static_cast<int>(bind_variables(expr_).size())) {}

  int residual_dim() const override { return kDim; }

  bool evaluate(const double* const* parameters, double* residual, double* const* jacobians) const override {
    try {
      EvalContext ctx(parameters, jacobians != nullptr);
      typename E::Cache cache;  // default-initialized: no zeroing of the (possibly large) cache
      const value_t<E> v = forward_root(expr_, ctx, cache);
      if constexpr (is_scalar_v<E>) {
        residual[0] = v;
      } else {
        Eigen::Map<Mat<kDim, 1>> out(residual);
        out = v;
      }
      if (jacobians != nullptr) backward_root(expr_, cache, jacobians, BoundSizes{this});
      return true;
    } catch (const InvalidArgument&) {
      return false;
    } catch (const DomainError&) {
      return false;
    }
  }

  /// The sizes of the distinct design variables, read from the bound expression.
  std::vector<ParameterBlockSize> parameter_block_sizes() const override {
    std::vector<ParameterBlockSize> sizes;
    sizes.reserve(static_cast<std::size_t>(num_variables_));
    for (const VariableSlot& v : variables()) sizes.push_back({v.ambient_size, v.tangent_size});
    return sizes;
  }

  /// The distinct design variables in parameter order, read from the bound expression (not stored:
  /// a residual block keeps only their number, the Problem knows their memory).
  std::vector<VariableSlot> variables() const {
    std::vector<VariableSlot> variables(static_cast<std::size_t>(num_variables_));
    expr_.visit_variables([&variables](const VariableSlot& v) {
      if (v.slot >= 0 && static_cast<std::size_t>(v.slot) < variables.size()) variables[static_cast<std::size_t>(v.slot)] = v;
    });
    return variables;
  }
  /// The (bound) expression.
  const E& expression() const { return expr_; }

 private:
  /// The variables' sizes as backward_root reads them: their number, and a variable's sizes read
  /// from the expression only when asked (for a Jacobian block no leaf wrote, which is zeroed).
  struct BoundSizes {
    const ExpressionResidual* residual;
    std::size_t size() const { return static_cast<std::size_t>(residual->num_variables_); }
    ParameterBlockSize operator[](std::size_t i) const {
      ParameterBlockSize s;
      residual->expr_.visit_variables([&s, i](const VariableSlot& v) {
        if (v.slot >= 0 && static_cast<std::size_t>(v.slot) == i) s = {v.ambient_size, v.tangent_size};
      });
      return s;
    }
  };

  E expr_;
  int num_variables_ = 0;  // distinct design variables (the residual's parameter blocks)
};

/// Everything needed to add an expression residual to a Problem.
struct ResidualBlock {
  std::shared_ptr<const ResidualFunction> function;  ///< the residual r, evaluating the expression
  std::vector<VariableSlot> variables;  ///< touched design variables, in the function's parameter order
  Eigen::MatrixXd sqrt_information;     ///< S (empty = identity)
  std::shared_ptr<const LossFunction> loss;          ///< robust loss ρ (nullptr = trivial)
  /// Prints `function`'s expression (set by make_residual_block; null: no text).
  std::string (*describe)(const ResidualFunction& function) = nullptr;
  /// The expression as text, printed now (one residual of millions is printed only for a message).
  std::string description() const { return describe && function ? describe(*function) : std::string(); }
};

namespace detail {
/// The text of the expression of an ExpressionResidual<E> (ResidualBlock::describe).
template <Expression E>
std::string describe_expression_residual(const ResidualFunction& function) {
  std::ostringstream os;
  static_cast<const ExpressionResidual<E>&>(function).expression().print(os);
  return os.str();
}
}  // namespace detail

/// A residual block from an error expression e (r = e), S (empty = identity) and an optional loss.
/// Throws ctopt::InvalidArgument if S is not residual_dim × residual_dim or not finite.
template <Expression E>
ResidualBlock make_residual_block(E&& error, Eigen::MatrixXd sqrt_information = {},
                                  std::shared_ptr<const LossFunction> loss = nullptr) {
  using T = std::remove_cvref_t<E>;
  auto f = std::make_shared<ExpressionResidual<T>>(T(std::forward<E>(error)));
  const int m = f->residual_dim();
  if (sqrt_information.size() != 0) {
    if (sqrt_information.rows() != m || sqrt_information.cols() != m) {
      throw InvalidArgument("ctopt::expr::make_residual_block: sqrt_information is " +
                            std::to_string(sqrt_information.rows()) + " x " + std::to_string(sqrt_information.cols()) +
                            ", expected " + std::to_string(m) + " x " + std::to_string(m));
    }
    if (!all_finite(sqrt_information)) {
      throw InvalidArgument("ctopt::expr::make_residual_block: sqrt_information " + format_values(sqrt_information) +
                            " has a non-finite entry");
    }
  }
  std::vector<VariableSlot> vars = f->variables();
  return ResidualBlock{std::move(f), std::move(vars), std::move(sqrt_information), std::move(loss),
                       &detail::describe_expression_residual<T>};
}

/// A residual block for the error measurement − prediction (Eq. 44 style).
template <Operand Y, Expression H>
ResidualBlock make_residual_block(Y&& measurement, H&& prediction, Eigen::MatrixXd sqrt_information,
                                  std::shared_ptr<const LossFunction> loss = nullptr) {
  return make_residual_block(std::forward<Y>(measurement) - std::forward<H>(prediction), std::move(sqrt_information),
                             std::move(loss));
}

/// The parameter block of a design variable in `problem`: the block added at its memory, or a new
/// block with the variable's chart (ChartManifold) if none was added there yet.
inline ParameterBlockId parameter_block_for(Problem& problem, const VariableSlot& v) {
  if (const std::optional<ParameterBlockId> id = problem.find_parameter_block(v.data)) return *id;
  return problem.add_parameter_block(v.data, v.ambient_size, std::make_shared<ChartManifold>(v));
}

/// Adds the residual block to `problem`, and every design variable it touches that the problem does
/// not have yet as a parameter block with its leaf's chart (spline vertices, group and vector
/// variables each get the right update rule). `name` (optional: a string or ResidualBlockName::lazy)
/// names the block in the solver's failure messages (Problem::add_residual_block).
inline ResidualBlockId add_residual(Problem& problem, const ResidualBlock& block, ResidualBlockName name = {}) {
  std::vector<ParameterBlockId> ids;
  ids.reserve(block.variables.size());
  for (const VariableSlot& v : block.variables) ids.push_back(parameter_block_for(problem, v));
  return problem.add_residual_block(block.function, std::move(ids), block.sqrt_information, block.loss,
                                    std::move(name));
}

/// make_residual_block(error, S, loss) added to `problem` in one call (see the overload above):
///
///     expr::add_residual(problem, reading.rate - q.angular_velocity_body(reading.t) - b, S_gyro);
template <Expression E>
ResidualBlockId add_residual(Problem& problem, E&& error, Eigen::MatrixXd sqrt_information = {},
                             std::shared_ptr<const LossFunction> loss = nullptr, ResidualBlockName name = {}) {
  return add_residual(problem, make_residual_block(std::forward<E>(error), std::move(sqrt_information), std::move(loss)),
                      std::move(name));
}

/// Adds expression residual blocks to a Problem through a map of its own from memory to block —
/// the former way, kept for existing code; add_residual (above) does the same with the problem's
/// own lookup and needs no registry. register_block declares a block added to the problem by hand
/// (it is then used for that memory even where the problem's lookup would find another).
class ParameterBlockRegistry {
 public:
  /// Declares that `data` is already the parameter block `id` of the problem.
  void register_block(double* data, ParameterBlockId id) { ids_[data] = id; }
  /// The id of `data`: the registered one, else the problem's block at that memory, else a new
  /// block with the variable's chart (parameter_block_for).
  ParameterBlockId block_for(Problem& problem, const VariableSlot& v) {
    const auto it = ids_.find(v.data);
    if (it != ids_.end()) return it->second;
    const ParameterBlockId id = parameter_block_for(problem, v);
    ids_.emplace(v.data, id);
    return id;
  }
  /// Adds the residual block (and any new parameter blocks) to `problem`; `name` (optional: a
  /// string or ResidualBlockName::lazy) is the block's name in the solver's failure messages
  /// (Problem::add_residual_block).
  ResidualBlockId add(Problem& problem, const ResidualBlock& block, ResidualBlockName name = {}) {
    std::vector<ParameterBlockId> ids;
    ids.reserve(block.variables.size());
    for (const VariableSlot& v : block.variables) ids.push_back(block_for(problem, v));
    return problem.add_residual_block(block.function, std::move(ids), block.sqrt_information, block.loss,
                                      std::move(name));
  }
  /// Number of known blocks.
  std::size_t size() const { return ids_.size(); }
  /// The id of `data` if it is a known block (e.g. a spline vertex, for a covariance query).
  std::optional<ParameterBlockId> find(const double* data) const {
    const auto it = ids_.find(const_cast<double*>(data));
    if (it == ids_.end()) return std::nullopt;
    return it->second;
  }

 private:
  std::unordered_map<double*, ParameterBlockId> ids_;
};

}  // namespace ctopt::expr
