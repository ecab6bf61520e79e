/// \file
/// ctopt/expr/shared.hpp — share(e): a subexpression evaluated once and differentiated once.
///
/// `auto w = share(omega, "w"); auto e = I * alpha + cross(w, I * w) - u;` evaluates ω once per
/// residual evaluation although it appears twice, and passes the SUM of the adjoints of both uses
/// to ω's subtree once.
///
/// How. All copies of a share() handle refer to one immutable state (the subexpression and its name,
/// held by a std::shared_ptr created with the handle, never per evaluation); its address is the
/// identity of the shared subexpression. During a forward pass, the first use registers its own cache
/// in the evaluation context (EvalContext::shared) under that identity and evaluates the
/// subexpression into it; later uses find the entry and return the cached value. During the backward
/// pass every use adds its adjoint into the owner's buffer; the last one passes the sum on. All
/// per-evaluation data lives in the caches and the context of the evaluating thread, so evaluating
/// the same expression from several threads at once is safe (the solver does that).
///
/// Limits (checked): the residual dimension is at most kMaxSharedAdjointRows (static_assert); at most
/// EvalContext::kMaxShared distinct share() nodes per expression (ctopt::InvalidArgument); binding one
/// share() handle into two expressions that give its variables different slots throws
/// ctopt::InvalidArgument (build one share() per residual expression in that case).
#pragma once

#include <memory>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>

#include "ctopt/core/error.hpp"
#include "ctopt/expr/node.hpp"

namespace ctopt::expr {

/// The largest residual dimension a share() node supports (size of its adjoint buffer).
inline constexpr int kMaxSharedAdjointRows = 32;

/// A subexpression whose value and adjoint are shared by all its uses.
template <Expression E>
class Shared : public ExpressionTag {
 public:
  using Value = value_t<E>;  ///< the type of the value this node produces
  /// Dimension of the value's tangent space (columns of the adjoint).
  static constexpr int kTangentDim = tangent_dim_v<E>;
  /// True if the subtree uses a design variable (otherwise backward() is skipped).
  static constexpr bool kDependsOnVariables = E::kDependsOnVariables;

  /// Per-use cache; the first use of an evaluation owns the value and the adjoint accumulator.
  struct Cache {
    Cache* owner = nullptr;      ///< the cache of the evaluation's first use (this one if it is the first)
    typename E::Cache inner{};   ///< cache of the subexpression (used in the owner)
    std::optional<Value> value;  ///< the subexpression's value (set in the owner)
    int uses = 0;                ///< uses in this evaluation (counted in the owner)
    int received = 0;            ///< adjoints received so far in the backward pass (owner)
    /// Sum of the adjoints received so far (owner; R × kTangentDim, R ≤ kMaxSharedAdjointRows).
    Eigen::Matrix<double, Eigen::Dynamic, kTangentDim, 0, kMaxSharedAdjointRows, kTangentDim> adjoint;
  };

  /// Wraps `e`; `name` (optional) is printed instead of the subexpression.
  explicit Shared(E e, std::string name = {}) : state_(std::make_shared<State>(std::move(e), std::move(name))) {}

  /// The first use evaluates the subexpression; later uses return the cached value.
  Value forward(const EvalContext& ctx, Cache& c) const {
    const void* id = state_.get();
    for (int i = 0; i < ctx.num_shared; ++i) {
      if (ctx.shared[i].id == id) {
        c.owner = static_cast<Cache*>(ctx.shared[i].cache);
        ++c.owner->uses;
        return *c.owner->value;
      }
    }
    if (ctx.num_shared == EvalContext::kMaxShared) {
      throw InvalidArgument("ctopt::expr::share: more than " + std::to_string(EvalContext::kMaxShared) +
                            " distinct shared subexpressions in one expression (at '" + text() + "')");
    }
    ctx.shared[ctx.num_shared++] = {id, &c};
    c.owner = &c;
    c.uses = 1;
    c.received = 0;
    c.value.emplace(state_->expr.forward(ctx, c.inner));
    return *c.value;
  }
  /// Accumulates the adjoint in the owner; the last use passes the sum on to the subexpression.
  template <int R>
  void backward(const Cache& c, const Adjoint<R, kTangentDim>& adj, const JacobianSink& sink) const {
    static_assert(R <= kMaxSharedAdjointRows,
                  "ctopt::expr::share: the residual dimension exceeds kMaxSharedAdjointRows");
    Cache& o = *c.owner;
    if (o.received == 0) {
      o.adjoint.resize(R, kTangentDim);
      o.adjoint = adj;
    } else {
      o.adjoint += adj;
    }
    if (++o.received == o.uses) {
      const Adjoint<R, kTangentDim> total = o.adjoint;
      propagate<R>(state_->expr, o.inner, total, sink);
    }
  }
  /// Binding: visits the subexpression's variables; a slot that was already bound to a different
  /// index (the handle is used in another expression) is an error.
  template <class F>
  void visit_variables(F&& f) {
    state_->expr.visit_variables([&](VariableSlot& v) {
      const int before = v.slot;
      f(v);
      if (before >= 0 && before != v.slot) {
        throw InvalidArgument("ctopt::expr::share: shared subexpression '" + text() +
                              "' is already bound in another expression with a different variable order "
                              "(slot " + std::to_string(before) + " vs " + std::to_string(v.slot) +
                              "); use a separate share() per residual expression");
      }
    });
  }
  /// Calls f(const VariableSlot&) for every design-variable use in the subtree.
  template <class F>
  void visit_variables(F&& f) const {
    static_cast<const E&>(state_->expr).visit_variables(f);
  }
  /// Writes the node as infix text (ctopt/expr/print.hpp).
  void print(std::ostream& os) const {
    if (!state_->name.empty()) {
      os << state_->name;
    } else {
      os << "[";
      state_->expr.print(os);
      os << "]";
    }
  }
  /// The wrapped subexpression.
  const E& expression() const { return state_->expr; }

 private:
  std::string text() const {
    std::ostringstream os;
    print(os);
    return os.str();
  }
  struct State {
    State(E e, std::string n) : expr(std::move(e)), name(std::move(n)) {}
    E expr;  // mutated only by binding (visit_variables), never during evaluation
    std::string name;
  };
  std::shared_ptr<State> state_;
};

/// Marks `e` as a shared subexpression (evaluated once, adjoints accumulated), optionally named.
template <Expression E>
auto share(E&& e, std::string name = {}) {
  return Shared<std::remove_cvref_t<E>>(std::forward<E>(e), std::move(name));
}

}  // namespace ctopt::expr
