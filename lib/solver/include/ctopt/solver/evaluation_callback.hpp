/// \file
/// ctopt/solver/evaluation_callback.hpp — work that depends only on the parameter values, done once
/// before each evaluation of all residual blocks.
///
/// Residual blocks often share intermediate quantities that depend only on the state, not on the
/// residual: the increments log(g_{k−1}⁻¹ g_k) of a spline's control vertices are used by every
/// reading in the O segments around them (ctopt/spline/segment_cache.hpp). An EvaluationCallback
/// registered with Problem::add_evaluation_callback computes such quantities once per state:
/// every pass that evaluates all residual blocks (solve() at the initial point and at each
/// candidate, Problem::evaluate_cost, covariance()) first calls prepare_for_evaluation(jacobians)
/// of every registered callback, in the order of registration, on the calling thread, with the
/// parameter blocks holding the point about to be evaluated. The residual blocks are then
/// evaluated (possibly on several threads) and may read what the callback prepared; they must not
/// modify it. Like Ceres' EvaluationCallback, without its new_evaluation_point flag: ctopt's own
/// caches check the values they were made from, so they never need to be told.
///
/// A residual block evaluated outside such a pass (a direct ResidualFunction::evaluate call, a
/// finite-difference check) does not trigger the callback: what it reads must stay correct anyway
/// (SegmentCache falls back to computing from the values when they differ from its copy).
///
/// An exception thrown by prepare_for_evaluation propagates out of solve() / evaluate_cost().
#pragma once

namespace ctopt {

/// Work done once per state before the residual blocks are evaluated (see header).
class EvaluationCallback {
 public:
  virtual ~EvaluationCallback() = default;
  /// Called before every pass over all residual blocks, with the parameter blocks at the point to
  /// be evaluated; `jacobians` is true if the pass also evaluates Jacobians.
  virtual void prepare_for_evaluation(bool jacobians) = 0;
};

}  // namespace ctopt
