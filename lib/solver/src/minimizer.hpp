// Internal: the minimizer of solve() — Gauss–Newton or Levenberg–Marquardt on the streamed normal
// equations, as a sequence of named steps.
//
//     minimize():        iteration_zero(), then iterate() until a Termination, then finish()
//     iteration_zero():  the set-up (the NormalEquations of the Program), the evaluation of the
//                        initial point with its Jacobians, H and g, the symbolic analysis of H,
//                        the first log line and callbacks, the gradient tolerance
//     iterate():         one iteration: take_step(), then conclude_accepted_step() or
//                        conclude_rejected_step(), then the wall-time budget
//     take_step():       the damped step (LevenbergMarquardtPolicy::compute_step), the parameter
//                        tolerance, the candidate x ⊞ δ and its evaluation
//     evaluate_candidate(): how a candidate is evaluated and accepted (below)
//     finish():          the rank check at the returned point and the Summary
// The stopping rules are the predicates of termination.hpp; λ and its update, the step and the
// acceptance test are the policy's (levenberg_marquardt_policy.hpp).
//
// Candidate evaluation. After an accepted step the next candidate is evaluated with its Jacobians,
// streamed into H and the chunk partials, in one pass (the common case while converging), unless
// its predicted decrease is within the cost's round-off (model ≤ 8 ε |F|: acceptance is then
// decided by round-off, and the tail of rejections near a minimum starts with such a step). After a
// rejected step — LM's rejections come in runs, near a minimum or while λ grows — it is evaluated
// for its cost only, as Ceres does, and with its Jacobians in a second pass only if it is accepted
// (jacobians_in_first_pass()). An accepted candidate's pass is reduced into H and g; a candidate
// whose H or g overflows is rejected like a non-finite one.
//
// Stale H. A pass with Jacobians writes the blocks of H each chunk owns before it is reduced
// (normal_equations.hpp), so after such a pass whose candidate is not accepted H is stale (g and
// diag(H) are not: they change only in reduce()). The accepted point is then evaluated again, with
// its Jacobians, before H is used — by the next factorization or the rank check
// (restore_normal_equations()); the evaluation is deterministic and the state restored bit for bit,
// so that gives H back bit for bit. If that evaluation fails (a residual that is not deterministic),
// the solve stops at the accepted point and says so.
//
// The state after each iteration is the accepted one; every iteration is recorded in
// Summary::iteration_log and the log, and the callbacks run once per recorded iteration
// (notify_callbacks()). No allocation per iteration after the first (tests/solver/allocation_test.cc).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ctopt/solver/problem.hpp"
#include "ctopt/solver/solver_options.hpp"
#include "ctopt/solver/summary.hpp"
#include "levenberg_marquardt_policy.hpp"
#include "normal_equations.hpp"
#include "program.hpp"
#include "stopwatch.hpp"
#include "termination.hpp"
#include "thread_pool.hpp"

namespace ctopt::detail {

class Minimizer {
 public:
  /// One solve of `problem` with `options` (both validated by solve(), whose clock started at
  /// `start`): lays out the Program and makes the linear solver.
  Minimizer(Problem& problem, const SolverOptions& options, Clock::time_point start);
  Minimizer(const Minimizer&) = delete;
  Minimizer& operator=(const Minimizer&) = delete;

  /// Runs the solve; the parameter blocks hold the returned (last accepted) state.
  Summary minimize();

 private:
  /// What one step came to, for iterate().
  struct StepOutcome {
    bool accepted = false;
    double previous_cost = 0.0;          // F at the point the step was taken from, if accepted
    std::optional<Termination> ends_solve;  // the iteration ends the solve (a failure, the parameter tolerance)
    std::string last_failure;            // for kDampingLimit: " (last candidate: …)", " (last: …)" or ""
  };
  /// How a candidate's evaluation ended.
  struct Candidate {
    bool ok = true;        // evaluated, finite, H and g finite
    bool accepted = false;
    double cost = 0.0;
    std::string failure;   // if !ok
  };

  // The steps (see the header comment).
  std::optional<Termination> iteration_zero();
  std::optional<Termination> evaluate_initial_point(IterationSummary& it0);
  std::optional<Termination> analyze_normal_equations(IterationSummary& it0);
  std::optional<Termination> start_iterations(IterationSummary& it0);
  std::optional<Termination> iterate();
  StepOutcome take_step(IterationSummary& it);
  /// The Termination for a step that could not be computed, or none if LM may damp more.
  std::optional<Termination> step_failure(StepStatus status, const std::string& message, int iteration);
  Candidate evaluate_candidate(IterationSummary& it, double model_decrease);
  bool jacobians_in_first_pass(double model_decrease) const;
  void accept_step(IterationSummary& it, const Candidate& candidate, StepOutcome& outcome);
  std::optional<Termination> conclude_accepted_step(IterationSummary& it, Clock::time_point t_iter,
                                                    double previous_cost);
  std::optional<Termination> conclude_rejected_step(IterationSummary& it, Clock::time_point t_iter,
                                                    const std::string& last_failure);
  Summary finish(Termination termination);

  // Helpers.
  /// Evaluates the current point (with Jacobians: streamed into H and the partials, H stale until
  /// reduced) and accounts its time.
  EvaluationResult evaluate(bool with_jacobians, int iteration);
  /// Sums the last pass with Jacobians into H and g (H no longer stale).
  void reduce();
  /// Evaluates the accepted point again if H is stale; false (and `why`) if that fails.
  bool restore_normal_equations(std::string& why);
  /// Splits a pass's wall time into evaluation and assembly by the CPU times of its two parts.
  void account(const EvaluationResult& e, double wall_seconds);
  /// Records `it` (its cost and times) in the Summary and the log.
  void record_iteration(IterationSummary& it, Clock::time_point t_iter);
  /// Runs the callbacks on `it` in order. Returns true at the first that returns kStop, without
  /// running the others, unless `ends_solve` (the iteration ends the solve anyway): then every
  /// callback runs and a kStop changes nothing.
  bool notify_callbacks(const IterationSummary& it, bool ends_solve) const;

  const SolverOptions& options_;
  const Clock::time_point start_;
  Summary summary_;
  Program program_;
  ThreadPool pool_;
  std::unique_ptr<LinearSolver> linear_solver_;
  std::unique_ptr<NormalEquations> normal_;  // null without variable blocks
  LevenbergMarquardtPolicy policy_;
  std::vector<double> delta_;    // the step
  std::vector<double> backup_;   // the ambient values of the accepted point
  double cost_ = 0.0;            // F at the accepted point
  double gradient_norm_ = 0.0;   // |g|∞ at the accepted point
  bool h_is_stale_ = false;      // see the header comment
  bool previous_step_accepted_ = true;  // the candidate-evaluation policy's input
  bool rank_check_possible_ = false;    // H is analysed and the backend has not failed
};

}  // namespace ctopt::detail
