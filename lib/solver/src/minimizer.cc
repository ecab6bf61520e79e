#include "minimizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "iteration_log.hpp"
#include "linear_solver_backends.hpp"
#include "rank_check.hpp"

namespace ctopt::detail {
namespace {

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (const double x : v) m = std::max(m, std::abs(x));
  return m;
}

double euclidean_norm(const std::vector<double>& v) {
  double sq = 0.0;
  for (const double x : v) sq += x * x;
  return std::sqrt(sq);
}

}  // namespace

Minimizer::Minimizer(Problem& problem, const SolverOptions& options, Clock::time_point start)
    : options_(options),
      start_(start),
      program_(problem),
      pool_(options.num_threads),
      linear_solver_(make_solve_linear_solver(options.linear_solver)),
      policy_(options, program_.num_tangent()),
      delta_(static_cast<std::size_t>(program_.num_tangent())) {
  summary_.num_parameter_blocks = problem.num_parameter_blocks();
  summary_.num_residual_blocks = problem.num_residual_blocks();
  summary_.num_residuals = problem.num_residuals();
  summary_.num_threads = options.num_threads;
  summary_.num_variable_blocks = program_.num_variables();
  summary_.num_tangent_variables = program_.num_tangent();
  summary_.linear_solver = linear_solver_->name();
}

Summary Minimizer::minimize() {
  std::optional<Termination> termination = iteration_zero();
  while (!termination) termination = iterate();
  return finish(std::move(*termination));
}

// ---- Iteration zero ---------------------------------------------------------------------------

std::optional<Termination> Minimizer::iteration_zero() {
  IterationSummary it0;
  if (auto stop = evaluate_initial_point(it0)) return stop;
  if (auto stop = analyze_normal_equations(it0)) return stop;
  return start_iterations(it0);
}

std::optional<Termination> Minimizer::evaluate_initial_point(IterationSummary& it0) {
  const auto t0 = Clock::now();
  if (program_.num_variables() > 0) normal_ = std::make_unique<NormalEquations>(program_);
  summary_.assembly_time_seconds += seconds_since(t0);
  const auto t1 = Clock::now();
  const EvaluationResult initial = program_.evaluate(normal_.get(), pool_, 0);
  account(initial, seconds_since(t1));
  if (!initial.ok) return Termination{TerminationReason::kInvalidInitialPoint, "Cannot start: " + initial.failure};
  cost_ = initial.cost;
  summary_.initial_cost = summary_.final_cost = cost_;
  // Reserved up front so that recording iterations does not allocate inside the loop.
  summary_.iteration_log.reserve(static_cast<std::size_t>(std::min(options_.max_iterations, 100000)) + 1);
  it0.cost = cost_;
  if (program_.num_variables() == 0) {
    it0.cumulative_time_seconds = seconds_since(start_);
    summary_.iteration_log.push_back(it0);
    notify_callbacks(it0, /*ends_solve=*/true);
    return Termination{TerminationReason::kNoVariables, "No variable parameter block is touched by a residual block"};
  }
  return std::nullopt;
}

std::optional<Termination> Minimizer::analyze_normal_equations(IterationSummary& it0) {
  reduce();
  summary_.hessian_nonzeros = static_cast<long long>(normal_->matrix().values.size());
  if (const std::string overflow = normal_->describe_overflow(); !overflow.empty()) {
    summary_.iteration_log.push_back(it0);
    notify_callbacks(it0, /*ends_solve=*/true);
    return Termination{TerminationReason::kInvalidInitialPoint, "Cannot start: " + overflow + at_iteration(0)};
  }
  const auto t0 = Clock::now();
  std::string message;
  const FactorizationStatus analyzed = linear_solver_->analyze(normal_->matrix(), &message);
  summary_.symbolic_analysis_time_seconds = seconds_since(t0);
  summary_.linear_solver_time_seconds += summary_.symbolic_analysis_time_seconds;
  if (analyzed != FactorizationStatus::kSuccess) {
    summary_.iteration_log.push_back(it0);
    notify_callbacks(it0, /*ends_solve=*/true);
    return Termination{TerminationReason::kLinearSolverFailure,
                       "The linear solver failed in the symbolic analysis before iteration 1: " + message};
  }
  rank_check_possible_ = true;
  return std::nullopt;
}

std::optional<Termination> Minimizer::start_iterations(IterationSummary& it0) {
  program_.save_state(backup_);  // sizes the backup once
  gradient_norm_ = max_abs(normal_->gradient());
  it0.gradient_max_norm = gradient_norm_;
  it0.lambda = policy_.lambda();
  it0.cumulative_time_seconds = it0.iteration_time_seconds = seconds_since(start_);
  summary_.iteration_log.push_back(it0);
  if (options_.log) {
    write_log_header(*options_.log);
    write_log_line(*options_.log, it0);
  }
  if (notify_callbacks(it0, /*ends_solve=*/false)) {
    return Termination{TerminationReason::kUserRequested, "A callback requested stop after iteration 0"};
  }
  return gradient_tolerance_reached(gradient_norm_, options_);
}

// ---- One iteration ----------------------------------------------------------------------------

std::optional<Termination> Minimizer::iterate() {
  if (auto stop = max_iterations_reached(summary_.iterations, options_)) return stop;
  const int iteration = summary_.iterations + 1;
  if (std::string why; !restore_normal_equations(why)) {
    return Termination{TerminationReason::kNonFiniteStep,
                       "H and g at the accepted point of iteration " + std::to_string(iteration - 1) +
                           " could not be evaluated again (its residuals are not deterministic?): " + why};
  }
  const auto t_iter = Clock::now();
  summary_.iterations = iteration;
  IterationSummary it;
  it.iteration = iteration;
  it.gradient_max_norm = gradient_norm_;
  it.lambda = policy_.lambda();
  StepOutcome step = take_step(it);
  if (step.ends_solve) {
    record_iteration(it, t_iter);
    notify_callbacks(it, /*ends_solve=*/true);
    return std::move(step.ends_solve);
  }
  previous_step_accepted_ = step.accepted;
  std::optional<Termination> stop = step.accepted ? conclude_accepted_step(it, t_iter, step.previous_cost)
                                                  : conclude_rejected_step(it, t_iter, step.last_failure);
  if (stop) return stop;
  return wall_time_exhausted(seconds_since(start_), options_);
}

Minimizer::StepOutcome Minimizer::take_step(IterationSummary& it) {
  StepOutcome outcome;
  std::string step_message;
  const auto t0 = Clock::now();
  const StepStatus status = policy_.compute_step(*normal_, *linear_solver_, delta_.data(), step_message);
  summary_.linear_solver_time_seconds += seconds_since(t0);
  if (!step_message.empty()) outcome.last_failure = " (last: " + step_message + ")";
  if (status != StepStatus::kOk) {
    it.linear_solver_failed = true;
    outcome.ends_solve = step_failure(status, step_message, it.iteration);
    return outcome;
  }
  it.step_norm = euclidean_norm(delta_);
  outcome.ends_solve = parameter_tolerance_reached(it.step_norm, program_.state_norm(), options_);
  if (outcome.ends_solve) return outcome;
  program_.save_state(backup_);
  program_.apply_step(delta_.data());
  const Candidate candidate = evaluate_candidate(it, policy_.model_decrease(delta_.data(), normal_->gradient()));
  if (!candidate.ok) {
    program_.restore_state(backup_);
    it.step_is_non_finite = true;
    ++summary_.num_non_finite_steps;
    summary_.last_non_finite_message = candidate.failure;
    outcome.last_failure = " (last candidate: " + candidate.failure + ")";
    if (policy_.gauss_newton()) {
      outcome.ends_solve = Termination{TerminationReason::kNonFiniteStep,
                                       "Gauss-Newton step " + std::to_string(it.iteration) + " led to a point where " +
                                           candidate.failure + "; the previous state was restored"};
    }
  } else if (candidate.accepted) {
    accept_step(it, candidate, outcome);
  } else {
    program_.restore_state(backup_);
  }
  return outcome;
}

std::optional<Termination> Minimizer::step_failure(StepStatus status, const std::string& message, int iteration) {
  const std::string at = " at iteration " + std::to_string(iteration);
  if (status == StepStatus::kBackendFailure) {
    // Damping cannot mend a backend failure (out of memory, too large, invalid input): both
    // algorithms stop here, at the last accepted state, and the backend is not used again.
    rank_check_possible_ = false;
    return Termination{TerminationReason::kLinearSolverFailure,
                       std::string(policy_.gauss_newton() ? "Gauss-Newton" : "Levenberg-Marquardt") +
                           ": the linear solver failed" + at + ": " + message +
                           "; the state of the last accepted iteration is kept"};
  }
  if (!policy_.gauss_newton()) return std::nullopt;  // LM: rejected, λ grows
  if (status == StepStatus::kNotPositiveDefinite) {
    return Termination{TerminationReason::kLinearSolverFailure,
                       "Gauss-Newton: the normal equations are singular or not positive definite" + at + " (" +
                           message + failing_pivot(program_, message) +
                           "); the problem may have unconstrained directions (gauge freedom, unobserved blocks)"};
  }
  return Termination{TerminationReason::kLinearSolverFailure, "Gauss-Newton: linear solver failed" + at + ": " + message};
}

// ---- The candidate ----------------------------------------------------------------------------

bool Minimizer::jacobians_in_first_pass(double model_decrease) const {
  return previous_step_accepted_ &&
         (policy_.gauss_newton() || model_decrease > 8.0 * std::numeric_limits<double>::epsilon() * std::abs(cost_));
}

Minimizer::Candidate Minimizer::evaluate_candidate(IterationSummary& it, double model_decrease) {
  Candidate candidate;
  const bool with_jacobians = jacobians_in_first_pass(model_decrease);
  EvaluationResult pass = evaluate(with_jacobians, it.iteration);
  if (!pass.ok) {
    candidate.ok = false;
    candidate.failure = std::move(pass.failure);
    return candidate;
  }
  it.cost_change = cost_ - pass.cost;
  it.relative_decrease = LevenbergMarquardtPolicy::gain_ratio(it.cost_change, model_decrease);
  if (!policy_.is_step_acceptable(model_decrease, it.cost_change, it.relative_decrease)) return candidate;
  if (!with_jacobians) {
    // Evaluated for its cost only: now its Jacobians. They can still fail to be finite, which
    // rejects the candidate like a non-finite residual (g is untouched until reduce(); H is stale).
    pass = evaluate(true, it.iteration);
    if (!pass.ok) {
      candidate.ok = false;
      candidate.failure = std::move(pass.failure);
      return candidate;
    }
  }
  candidate.cost = pass.cost;  // the pass H and g come from
  reduce();
  // Finite residuals and Jacobians can still overflow in H = J^T J or g = J^T r: such a candidate
  // is rejected like a non-finite one, and H, g of the accepted point are evaluated again.
  if (std::string overflow = normal_->describe_overflow(); !overflow.empty()) {
    candidate.ok = false;
    candidate.failure = std::move(overflow) + at_iteration(it.iteration);
    h_is_stale_ = true;
    return candidate;
  }
  candidate.accepted = true;
  return candidate;
}

// ---- Accept or reject -------------------------------------------------------------------------

void Minimizer::accept_step(IterationSummary& it, const Candidate& candidate, StepOutcome& outcome) {
  outcome.accepted = true;
  outcome.previous_cost = cost_;
  cost_ = candidate.cost;
  ++summary_.successful_iterations;
  gradient_norm_ = max_abs(normal_->gradient());
  policy_.step_accepted(it.relative_decrease);
  it.step_is_successful = true;
  summary_.final_cost = cost_;
}

std::optional<Termination> Minimizer::conclude_accepted_step(IterationSummary& it, Clock::time_point t_iter,
                                                             double previous_cost) {
  record_iteration(it, t_iter);
  if (notify_callbacks(it, /*ends_solve=*/false)) {
    return Termination{TerminationReason::kUserRequested,
                       "A callback requested stop after iteration " + std::to_string(it.iteration)};
  }
  if (auto stop = function_tolerance_reached(previous_cost, cost_, options_)) return stop;
  return gradient_tolerance_reached(gradient_norm_, options_);
}

std::optional<Termination> Minimizer::conclude_rejected_step(IterationSummary& it, Clock::time_point t_iter,
                                                             const std::string& last_failure) {
  // The state is the accepted one already (take_step restored it).
  policy_.step_rejected();
  record_iteration(it, t_iter);
  if (notify_callbacks(it, /*ends_solve=*/false)) {
    return Termination{TerminationReason::kUserRequested,
                       "A callback requested stop after iteration " + std::to_string(it.iteration)};
  }
  return damping_limit_reached(policy_, options_, last_failure);
}

// ---- The end ----------------------------------------------------------------------------------

Summary Minimizer::finish(Termination termination) {
  if (options_.check_rank && rank_check_possible_) {
    if (std::string why; !restore_normal_equations(why)) {
      summary_.rank_message = "not checked: H at the returned point could not be evaluated again: " + why;
    } else {
      check_rank(summary_, options_, program_, *normal_, *linear_solver_);
    }
  }
  summary_.termination_reason = termination.reason;
  summary_.message = std::move(termination.message);
  summary_.total_time_seconds = seconds_since(start_);
  return std::move(summary_);
}

// ---- Helpers ----------------------------------------------------------------------------------

EvaluationResult Minimizer::evaluate(bool with_jacobians, int iteration) {
  const auto t0 = Clock::now();
  EvaluationResult result = program_.evaluate(with_jacobians ? normal_.get() : nullptr, pool_, iteration);
  account(result, seconds_since(t0));
  if (with_jacobians) h_is_stale_ = true;  // until this pass is reduced
  return result;
}

void Minimizer::reduce() {
  const auto t0 = Clock::now();
  normal_->reduce(pool_);
  summary_.assembly_time_seconds += seconds_since(t0);
  h_is_stale_ = false;
}

bool Minimizer::restore_normal_equations(std::string& why) {
  if (!h_is_stale_) return true;
  // H, g of the accepted (current) point once more: bit for bit those it had (the state is
  // restored bit for bit and the evaluation is deterministic).
  EvaluationResult again = evaluate(true, summary_.iterations);
  if (!again.ok) {
    why = std::move(again.failure);
    return false;
  }
  reduce();
  return true;
}

void Minimizer::account(const EvaluationResult& e, double wall_seconds) {
  const double total = e.evaluation_cpu_seconds + e.accumulation_cpu_seconds;
  const double share = total > 0.0 ? e.accumulation_cpu_seconds / total : 0.0;
  summary_.evaluation_time_seconds += wall_seconds * (1.0 - share);
  summary_.assembly_time_seconds += wall_seconds * share;
}

void Minimizer::record_iteration(IterationSummary& it, Clock::time_point t_iter) {
  it.cost = cost_;
  it.iteration_time_seconds = seconds_since(t_iter);
  it.cumulative_time_seconds = seconds_since(start_);
  summary_.iteration_log.push_back(it);
  if (options_.log) write_log_line(*options_.log, it);
}

bool Minimizer::notify_callbacks(const IterationSummary& it, bool ends_solve) const {
  for (const IterationCallback& callback : options_.callbacks) {
    if (callback(it) == CallbackReturn::kStop && !ends_solve) return true;
  }
  return false;
}

}  // namespace ctopt::detail
