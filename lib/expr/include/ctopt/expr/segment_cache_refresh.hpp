/// \file
/// ctopt/expr/segment_cache_refresh.hpp — the solver hook that refreshes a spline's SegmentCache
/// once per state.
///
/// expr::GroupSplineVariables::cache_segments(problem) creates a ctopt::SegmentCache for the
/// spline's control vertices and registers a SegmentCacheRefresh with the problem
/// (Problem::add_evaluation_callback, ctopt/solver/evaluation_callback.hpp). Before every pass over
/// all residual blocks the solver calls prepare_for_evaluation, which recomputes the increments
/// φ_k = log(g_{k−1}⁻¹ g_k) and M_k from the vertex memory; the spline leaves then look them up
/// instead of recomputing them per residual (see ctopt/spline/segment_cache.hpp for why a stale
/// cache is never used).
#pragma once

#include <memory>
#include <utility>
#include <vector>

#include "ctopt/solver/evaluation_callback.hpp"
#include "ctopt/spline/segment_cache.hpp"

namespace ctopt::expr {

/// Refreshes `cache` from the vertex memory `vertices` before each evaluation pass (see header).
template <LieGroup G>
class SegmentCacheRefresh final : public EvaluationCallback {
 public:
  /// The hook for `cache` over the K vertices at vertices[k] (kAmbientDim doubles each, not owned).
  SegmentCacheRefresh(std::shared_ptr<SegmentCache<G>> cache, std::vector<const double*> vertices)
      : cache_(std::move(cache)), vertices_(std::move(vertices)) {}
  /// Recomputes the increments (and their Jacobian factors if `jacobians`).
  void prepare_for_evaluation(bool jacobians) override { cache_->refresh(vertices_, jacobians); }

 private:
  std::shared_ptr<SegmentCache<G>> cache_;
  std::vector<const double*> vertices_;
};

}  // namespace ctopt::expr
