// ctopt/expr/shared.hpp — share(e): a subexpression evaluated once and differentiated once.
//
// `auto w = share(omega_body(q, t)); auto e = I * alpha + cross(w, I * w) - u;` evaluates ω once per
// residual evaluation although it appears twice. All copies of a share() handle refer to one state
// (held by a std::shared_ptr created when the handle is made, never per evaluation) that caches
// the value during a forward pass and accumulates the adjoints of all uses during the backward pass;
// when the last use has delivered its adjoint, the sum is passed on to the subexpression once.
//
// Rules:
//  * the residual dimension (adjoint rows) is at most kMaxSharedAdjointRows (static_assert);
//  * a shared node belongs to one residual expression at a time: evaluating two expressions that
//    contain the same share() state concurrently is a data race (build one share() per residual);
//    binding it into a second expression whose variables get different slots throws
//    ctopt::InvalidArgument.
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
  using Value = value_t<E>;
  static constexpr int kTangentDim = tangent_dim_v<E>;
  static constexpr bool kDependsOnVariables = E::kDependsOnVariables;
  struct Cache {};

  /// Wraps `e`; `name` (optional) is printed instead of the subexpression.
  explicit Shared(E e, std::string name = {}) : state_(std::make_shared<State>(std::move(e), std::move(name))) {}

  /// Resets the cached value and adjoint (once per forward pass, however many uses).
  void prepare() const {
    State& s = *state_;
    if (!s.dirty) return;
    s.dirty = false;
    s.value.reset();
    s.uses = 0;
    s.received = 0;
    s.expr.prepare();
  }
  /// The first use evaluates the subexpression; later uses return the cached value.
  Value forward(const EvalContext& ctx, Cache&) const {
    State& s = *state_;
    if (!s.value) {
      s.dirty = true;
      s.value.emplace(s.expr.forward(ctx, s.cache));
    }
    ++s.uses;
    return *s.value;
  }
  /// Accumulates the adjoint; the last use passes the sum on to the subexpression.
  template <int R>
  void backward(const Cache&, const Adjoint<R, kTangentDim>& adj, const JacobianSink& sink) const {
    static_assert(R <= kMaxSharedAdjointRows,
                  "ctopt::expr::share: the residual dimension exceeds kMaxSharedAdjointRows");
    State& s = *state_;
    if (s.received == 0) {
      s.adjoint.resize(R, kTangentDim);
      s.adjoint = adj;
    } else {
      s.adjoint += adj;
    }
    if (++s.received == s.uses) {
      const Adjoint<R, kTangentDim> total = s.adjoint;
      propagate<R>(s.expr, s.cache, total, sink);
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
  template <class F>
  void visit_variables(F&& f) const {
    static_cast<const E&>(state_->expr).visit_variables(f);
  }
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
    E expr;
    std::string name;
    typename E::Cache cache{};
    std::optional<Value> value;
    bool dirty = true;
    int uses = 0;
    int received = 0;
    Eigen::Matrix<double, Eigen::Dynamic, kTangentDim, 0, kMaxSharedAdjointRows, kTangentDim> adjoint;
  };
  std::shared_ptr<State> state_;
};

/// Marks `e` as a shared subexpression (evaluated once, adjoints accumulated), optionally named.
template <Expression E>
auto share(E&& e, std::string name = {}) {
  return Shared<std::remove_cvref_t<E>>(std::forward<E>(e), std::move(name));
}

}  // namespace ctopt::expr
