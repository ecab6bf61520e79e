#include "ctopt/solver/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "linear_solver_backends.hpp"
#include "normal_equations.hpp"
#include "program.hpp"
#include "thread_pool.hpp"

namespace ctopt {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void check_option(bool ok, const std::string& name, double value, const char* expected) {
  if (!ok) {
    throw InvalidArgument("SolverOptions: " + name + " = " + format_double(value) + " is invalid, expected " + expected);
  }
}

void validate(const SolverOptions& o) {
  check_option(o.max_iterations >= 0, "max_iterations", o.max_iterations, ">= 0");
  check_option(std::isfinite(o.function_tolerance) && o.function_tolerance >= 0, "function_tolerance",
               o.function_tolerance, "finite and >= 0");
  check_option(std::isfinite(o.parameter_tolerance) && o.parameter_tolerance >= 0, "parameter_tolerance",
               o.parameter_tolerance, "finite and >= 0");
  check_option(std::isfinite(o.gradient_tolerance) && o.gradient_tolerance >= 0, "gradient_tolerance",
               o.gradient_tolerance, "finite and >= 0");
  if (o.max_wall_time_seconds) {
    check_option(std::isfinite(*o.max_wall_time_seconds) && *o.max_wall_time_seconds > 0, "max_wall_time_seconds",
                 *o.max_wall_time_seconds, "finite and > 0");
  }
  check_option(std::isfinite(o.initial_lambda) && o.initial_lambda > 0, "initial_lambda", o.initial_lambda,
               "finite and > 0");
  check_option(o.max_lambda > o.initial_lambda, "max_lambda", o.max_lambda, "> initial_lambda");
  check_option(std::isfinite(o.min_relative_decrease) && o.min_relative_decrease >= 0 && o.min_relative_decrease < 1,
               "min_relative_decrease", o.min_relative_decrease, "in [0, 1)");
  check_option(std::isfinite(o.min_diagonal) && o.min_diagonal > 0, "min_diagonal", o.min_diagonal, "finite and > 0");
  check_option(o.max_diagonal >= o.min_diagonal, "max_diagonal", o.max_diagonal, ">= min_diagonal");
  check_option(o.num_threads >= 1, "num_threads", o.num_threads, ">= 1");
  check_option(std::isfinite(o.rank_deficiency_threshold) && o.rank_deficiency_threshold >= 0 &&
                   o.rank_deficiency_threshold < 1,
               "rank_deficiency_threshold", o.rank_deficiency_threshold, "in [0, 1)");
}

std::string sci2(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2e", v);
  return buf;
}

void write_log_header(std::ostream& os) {
  os << "iter      cost      cost_change  |gradient|   |step|     lambda    iter_time  total_time\n";
}

void write_log_line(std::ostream& os, const IterationSummary& it) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%4d % 14.6e  % 10.2e  % 10.2e  % 9.2e  % 9.2e  % 9.2e  % 10.2e%s\n", it.iteration,
                it.cost, it.cost_change, it.gradient_max_norm, it.step_norm, it.lambda,
                it.iteration_time_seconds, it.cumulative_time_seconds,
                it.iteration == 0 ? "" : (it.step_is_successful ? "" : (it.linear_solver_failed ? "  (not PD)" : (it.step_is_non_finite ? "  (non-finite, rejected)" : "  (rejected)"))));
  os << buf;
}

/// Names the parameter block owning tangent column c.
std::string describe_column(const detail::Program& program, int c) {
  for (int v = 0; v < program.num_variables(); ++v) {
    if (c < program.var_tangent_offset(v) + program.var_tangent_size(v)) {
      return "tangent coordinate " + std::to_string(c - program.var_tangent_offset(v)) + " of parameter block " +
             std::to_string(program.param_of_var(v));
    }
  }
  return "column " + std::to_string(c);
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (const double x : v) m = std::max(m, std::abs(x));
  return m;
}

/// "; first failing pivot at tangent coordinate k of parameter block p" if the backend's message
/// names a column ("... column c ..."), else "".
std::string failing_pivot(const detail::Program& program, const std::string& factor_message) {
  const auto pos = factor_message.find("column ");
  if (pos == std::string::npos) return {};
  const int col = std::atoi(factor_message.c_str() + pos + 7);
  if (col < 0 || col >= program.num_tangent()) return {};
  return "; first failing pivot at " + describe_column(program, col);
}

/// "" if the gradient and diag(H) are finite, else a description of the first non-finite entry
/// (finite residuals and Jacobians can still overflow in JᵀJ or Jᵀr).
std::string normal_equations_overflow(const detail::Program& program, const detail::NormalEquations& normal) {
  for (int c = 0; c < program.num_tangent(); ++c) {
    const double g = normal.gradient()[static_cast<std::size_t>(c)];
    const double h = normal.diagonal()[static_cast<std::size_t>(c)];
    if (!std::isfinite(g) || !std::isfinite(h)) {
      return "the normal equations overflow (gradient " + format_double(g) + ", diagonal of H " + format_double(h) +
             " at " + describe_column(program, c) + ") although every residual and Jacobian is finite";
    }
  }
  return {};
}

/// The rank report (SolverOptions::check_rank): one factorization of the undamped H at the
/// current point; see summary.hpp.
void check_rank(Summary& summary, const SolverOptions& options, const detail::Program& program,
                detail::NormalEquations& normal, LinearSolver& linear_solver) {
  const auto t0 = Clock::now();
  const int n = program.num_tangent();
  normal.set_damped_diagonal(std::vector<double>(static_cast<std::size_t>(n), 0.0));
  std::string message;
  const FactorizationStatus fs = linear_solver.factorize(normal.matrix(), &message);
  if (fs == FactorizationStatus::kFailure) {
    summary.rank_message = "rank check not done: " + message;
  } else if (fs == FactorizationStatus::kNotPositiveDefinite) {
    summary.rank_checked = true;
    summary.rank_deficient = true;
    summary.reciprocal_condition_estimate = 0.0;
    summary.rank_message = "H = J^T J at the returned point is singular (" + message + failing_pivot(program, message) +
                           "): a direction the residuals do not observe (gauge freedom, an unobserved block or "
                           "axis, a missing prior)";
  } else {
    summary.rank_checked = true;
    std::vector<double> d(static_cast<std::size_t>(n), 0.0);
    linear_solver.pivots(d.data());
    double rcond = 1.0;
    int worst = 0;
    for (int c = 0; c < n; ++c) {
      const double h = normal.diagonal()[static_cast<std::size_t>(c)];
      const double ratio = h > 0.0 ? d[static_cast<std::size_t>(c)] / h : 0.0;
      if (ratio < rcond) {
        rcond = ratio;
        worst = c;
      }
    }
    summary.reciprocal_condition_estimate = rcond;
    if (rcond < options.rank_deficiency_threshold) {
      summary.rank_deficient = true;
      summary.rank_message = "H = J^T J at the returned point is numerically rank deficient: reciprocal condition "
                             "estimate " + sci2(rcond) + " < rank_deficiency_threshold = " +
                             sci2(options.rank_deficiency_threshold) + " at " + describe_column(program, worst) +
                             " (that direction is almost unobserved)";
    } else {
      summary.rank_message = "full rank: reciprocal condition estimate " + sci2(rcond) + " (smallest at " +
                             describe_column(program, worst) + ") >= rank_deficiency_threshold = " +
                             sci2(options.rank_deficiency_threshold);
    }
  }
  summary.linear_solver_time_seconds += seconds_since(t0);
}

}  // namespace

Summary solve(Problem& problem, const SolverOptions& options) {
  const auto t_start = Clock::now();
  validate(options);
  problem.check_parameters_finite();
  const bool lm = options.algorithm == Algorithm::kLevenbergMarquardt;

  Summary summary;
  summary.num_parameter_blocks = problem.num_parameter_blocks();
  summary.num_residual_blocks = problem.num_residual_blocks();
  summary.num_residuals = problem.num_residuals();
  summary.num_threads = options.num_threads;
  // Runs the callbacks on an iteration that ends the solve anyway (a stop request changes nothing).
  auto notify_final = [&](const IterationSummary& it) {
    for (const IterationCallback& cb : options.callbacks) cb(it);
  };
  // Set once H is assembled and analyzed: finish() then runs the rank check at the returned point.
  const detail::Program* rank_program = nullptr;
  detail::NormalEquations* rank_normal = nullptr;
  LinearSolver* rank_solver = nullptr;
  // A pass with Jacobians writes the blocks of H each chunk owns (normal_equations.hpp), so after
  // one whose candidate is not accepted H is stale until the accepted point is evaluated again
  // (refresh_normal, set once H exists); g and diag(H) change only when a pass is reduced.
  bool normal_stale = false;
  std::function<bool(std::string&)> refresh_normal;
  auto finish = [&](TerminationReason reason, std::string message) {
    if (options.check_rank && rank_normal) {
      std::string why;
      if (normal_stale && !refresh_normal(why)) {
        summary.rank_message = "not checked: H at the returned point could not be evaluated again: " + why;
      } else {
        check_rank(summary, options, *rank_program, *rank_normal, *rank_solver);
      }
    }
    summary.termination_reason = reason;
    summary.message = std::move(message);
    summary.total_time_seconds = seconds_since(t_start);
    return summary;
  };

  detail::Program program(problem);
  detail::ThreadPool pool(options.num_threads);
  summary.num_variable_blocks = program.num_variables();
  summary.num_tangent_variables = program.num_tangent();
  std::unique_ptr<LinearSolver> linear_solver = detail::make_solve_linear_solver(options.linear_solver);
  summary.linear_solver = linear_solver->name();

  // The evaluation streams into the normal equations (normal_equations.hpp): each pass with
  // Jacobians leaves per-chunk partials, which reduce() sums into H and g. Its time is split into
  // evaluation and assembly by the CPU time of the two parts of the fused pass.
  auto account = [&](const detail::EvaluationResult& e, double wall) {
    const double total = e.evaluation_cpu_seconds + e.accumulation_cpu_seconds;
    const double share = total > 0.0 ? e.accumulation_cpu_seconds / total : 0.0;
    summary.evaluation_time_seconds += wall * (1.0 - share);
    summary.assembly_time_seconds += wall * share;
  };
  auto t0 = Clock::now();
  std::unique_ptr<detail::NormalEquations> normal_storage;
  if (program.num_variables() > 0) normal_storage = std::make_unique<detail::NormalEquations>(program);
  summary.assembly_time_seconds += seconds_since(t0);

  t0 = Clock::now();
  detail::EvaluationResult eval = program.evaluate(normal_storage.get(), pool, 0);
  account(eval, seconds_since(t0));
  if (!eval.ok) return finish(TerminationReason::kInvalidInitialPoint, "Cannot start: " + eval.failure);
  double cost = eval.cost;
  summary.initial_cost = summary.final_cost = cost;

  // Reserved up front so that recording iterations does not allocate inside the loop.
  summary.iteration_log.reserve(static_cast<std::size_t>(std::min(options.max_iterations, 100000)) + 1);
  IterationSummary it0;
  it0.cost = cost;
  if (program.num_variables() == 0) {
    it0.cumulative_time_seconds = seconds_since(t_start);
    summary.iteration_log.push_back(it0);
    notify_final(it0);
    return finish(TerminationReason::kNoVariables, "No variable parameter block is touched by a residual block");
  }

  detail::NormalEquations& normal = *normal_storage;
  t0 = Clock::now();
  normal.reduce(pool);
  summary.assembly_time_seconds += seconds_since(t0);
  summary.hessian_nonzeros = static_cast<long long>(normal.matrix().values.size());

  if (const std::string overflow = normal_equations_overflow(program, normal); !overflow.empty()) {
    summary.iteration_log.push_back(it0);
    notify_final(it0);
    return finish(TerminationReason::kInvalidInitialPoint, "Cannot start: " + overflow + detail::at_iteration(0));
  }

  t0 = Clock::now();
  std::string analyze_message;
  const FactorizationStatus analyzed = linear_solver->analyze(normal.matrix(), &analyze_message);
  summary.symbolic_analysis_time_seconds = seconds_since(t0);
  summary.linear_solver_time_seconds += summary.symbolic_analysis_time_seconds;
  if (analyzed != FactorizationStatus::kSuccess) {
    summary.iteration_log.push_back(it0);
    notify_final(it0);
    return finish(TerminationReason::kLinearSolverFailure,
                  "The linear solver failed in the symbolic analysis before iteration 1: " + analyze_message);
  }
  rank_program = &program;
  rank_normal = &normal;
  rank_solver = linear_solver.get();
  // H, g of the accepted (current) point once more: bit for bit those it had (the state is
  // restored bit for bit and the evaluation is deterministic).
  refresh_normal = [&](std::string& why) {
    auto t = Clock::now();
    const detail::EvaluationResult again = program.evaluate(&normal, pool, summary.iterations);
    account(again, seconds_since(t));
    if (!again.ok) {
      why = again.failure;
      return false;
    }
    t = Clock::now();
    normal.reduce(pool);
    summary.assembly_time_seconds += seconds_since(t);
    normal_stale = false;
    return true;
  };

  const int n = program.num_tangent();
  std::vector<double> rhs(static_cast<std::size_t>(n)), delta(static_cast<std::size_t>(n)),
      damping(static_cast<std::size_t>(n), 0.0), backup;
  program.save_state(backup);  // sizes the backup once

  double gradient_norm = max_abs(normal.gradient());
  it0.gradient_max_norm = gradient_norm;
  it0.lambda = lm ? options.initial_lambda : 0.0;
  it0.cumulative_time_seconds = it0.iteration_time_seconds = seconds_since(t_start);
  summary.iteration_log.push_back(it0);
  if (options.log) {
    write_log_header(*options.log);
    write_log_line(*options.log, it0);
  }
  for (const IterationCallback& cb : options.callbacks) {
    if (cb(it0) == CallbackReturn::kStop) return finish(TerminationReason::kUserRequested, "A callback requested stop after iteration 0");
  }
  if (gradient_norm <= options.gradient_tolerance) {
    return finish(TerminationReason::kGradientTolerance,
                  "Gradient tolerance reached: |gradient|_inf = " + sci2(gradient_norm) +
                      " <= gradient_tolerance = " + sci2(options.gradient_tolerance));
  }

  // Records an iteration (its times, the current cost) in the summary and the log.
  auto record_iteration = [&](IterationSummary& it, Clock::time_point t_iter) {
    it.cost = cost;
    it.iteration_time_seconds = seconds_since(t_iter);
    it.cumulative_time_seconds = seconds_since(t_start);
    summary.iteration_log.push_back(it);
    if (options.log) write_log_line(*options.log, it);
  };
  // The same for an iteration that ends the solve, then the callbacks (a stop request changes nothing).
  auto record_final_iteration = [&](IterationSummary& it, Clock::time_point t_iter) {
    record_iteration(it, t_iter);
    notify_final(it);
  };
  double lambda = options.initial_lambda;
  double nu = 2.0;
  // How a candidate is evaluated. After an accepted step the next candidate is evaluated with its
  // Jacobians, streamed into H and the chunk partials (one pass if it is accepted too: the common
  // case while converging; if it is rejected, the accepted point is evaluated again to restore H,
  // once, before the next factorization), unless its predicted decrease is within the cost's
  // round-off. After a rejected step — the steps LM rejects come in runs, near a minimum or while
  // λ grows — it is evaluated for its cost only, as Ceres does, and the Jacobians are evaluated in
  // a second pass only if it is accepted.
  bool speculate_jacobians = true;
  for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
    if (std::string why; normal_stale && !refresh_normal(why)) {
      return finish(TerminationReason::kNonFiniteStep,
                    "H and g at the accepted point of iteration " + std::to_string(iteration - 1) +
                        " could not be evaluated again (its residuals are not deterministic?): " + why);
    }
    const auto t_iter = Clock::now();
    summary.iterations = iteration;
    IterationSummary it;
    it.iteration = iteration;
    it.gradient_max_norm = gradient_norm;
    it.lambda = lm ? lambda : 0.0;

    // Damped factorization.
    for (int c = 0; c < n; ++c) {
      if (!lm) {
        damping[static_cast<std::size_t>(c)] = 0.0;
      } else if (options.damping == Damping::kScaledDiagonal) {
        damping[static_cast<std::size_t>(c)] =
            lambda * std::clamp(normal.diagonal()[static_cast<std::size_t>(c)], options.min_diagonal, options.max_diagonal);
      } else {
        damping[static_cast<std::size_t>(c)] = lambda;
      }
    }
    normal.set_damped_diagonal(damping);
    t0 = Clock::now();
    std::string factor_message;
    FactorizationStatus fs = linear_solver->factorize(normal.matrix(), &factor_message);
    bool step_ok = fs == FactorizationStatus::kSuccess;
    if (step_ok) {
      for (int c = 0; c < n; ++c) rhs[static_cast<std::size_t>(c)] = -normal.gradient()[static_cast<std::size_t>(c)];
      if (!linear_solver->solve(rhs.data(), delta.data(), &factor_message)) {
        fs = FactorizationStatus::kFailure;
        step_ok = false;
      }
      for (std::size_t c = 0; step_ok && c < delta.size(); ++c) {
        const double d = delta[c];
        if (!std::isfinite(d)) {
          step_ok = false;
          factor_message = "the linear solve produced a non-finite step";
          break;
        }
      }
    }
    summary.linear_solver_time_seconds += seconds_since(t0);

    bool accepted = false;
    std::string failure;
    if (!step_ok) {
      it.linear_solver_failed = true;
      if (fs == FactorizationStatus::kFailure) {
        // A backend failure (out of memory, too large, invalid input): damping cannot fix it, so
        // both algorithms stop here, at the last accepted state.
        record_final_iteration(it, t_iter);
        rank_normal = nullptr;  // the backend just failed; do not factorize again
        return finish(TerminationReason::kLinearSolverFailure,
                      std::string(lm ? "Levenberg-Marquardt" : "Gauss-Newton") + ": the linear solver failed at iteration " +
                          std::to_string(iteration) + ": " + factor_message +
                          "; the state of the last accepted iteration is kept");
      }
      if (!lm) {
        if (fs == FactorizationStatus::kNotPositiveDefinite) {
          // Name the parameter block of the failing column if the message carries one.
          const std::string where = failing_pivot(program, factor_message);
          record_final_iteration(it, t_iter);
          return finish(TerminationReason::kLinearSolverFailure,
                        "Gauss-Newton: the normal equations are singular or not positive definite at iteration " +
                            std::to_string(iteration) + " (" + factor_message + where +
                            "); the problem may have unconstrained directions (gauge freedom, unobserved blocks)");
        }
        record_final_iteration(it, t_iter);
        return finish(TerminationReason::kLinearSolverFailure, "Gauss-Newton: linear solver failed at iteration " +
                                                                   std::to_string(iteration) + ": " + factor_message);
      }
    } else {
      double step_sq = 0.0;
      for (const double d : delta) step_sq += d * d;
      it.step_norm = std::sqrt(step_sq);
      const double x_norm = program.state_norm();
      if (it.step_norm <= options.parameter_tolerance * (x_norm + options.parameter_tolerance)) {
        record_final_iteration(it, t_iter);
        return finish(TerminationReason::kParameterTolerance,
                      "Parameter tolerance reached: |step| = " + sci2(it.step_norm) +
                          " <= parameter_tolerance * (|x| + parameter_tolerance) = " +
                          sci2(options.parameter_tolerance * (x_norm + options.parameter_tolerance)) +
                          " (parameter_tolerance = " + sci2(options.parameter_tolerance) + ")");
      }
      program.save_state(backup);
      program.apply_step(delta.data());
      double model = 0.0;  // L(0) - L(δ) = ½ δᵀ(λDδ − g), g at the accepted point
      for (int c = 0; c < n; ++c) {
        model += delta[static_cast<std::size_t>(c)] *
                 (damping[static_cast<std::size_t>(c)] * delta[static_cast<std::size_t>(c)] -
                  normal.gradient()[static_cast<std::size_t>(c)]);
      }
      model *= 0.5;
      // Jacobians with the cost in one pass only where acceptance is likely: after an accepted
      // step, and (LM) not for a step whose predicted decrease is within the cost's round-off
      // (model ≤ 8 ε · cost), whose acceptance round-off decides — the tail of rejections near a
      // minimum starts with one — so that such a step does not leave H stale to be refreshed.
      const bool jacobians_in_first_pass =
          speculate_jacobians && (!lm || model > 8.0 * std::numeric_limits<double>::epsilon() * std::abs(cost));
      t0 = Clock::now();
      detail::EvaluationResult cand = program.evaluate(jacobians_in_first_pass ? &normal : nullptr, pool, iteration);
      account(cand, seconds_since(t0));
      normal_stale = normal_stale || jacobians_in_first_pass;  // until this pass is reduced
      if (cand.ok) {
        it.cost_change = cost - cand.cost;
        it.relative_decrease = model > 0.0 ? it.cost_change / model : 0.0;
        accepted = !lm || (model > 0.0 && it.cost_change > 0.0 && it.relative_decrease > options.min_relative_decrease);
        if (accepted && !jacobians_in_first_pass) {
          // Evaluated for its cost only: now its Jacobians. They can still fail to be finite, which
          // rejects the candidate like a non-finite residual (g is untouched until reduce(); H is
          // then stale and evaluated again at the accepted point before it is used).
          t0 = Clock::now();
          detail::EvaluationResult with_jacobians = program.evaluate(&normal, pool, iteration);
          account(with_jacobians, seconds_since(t0));
          normal_stale = true;  // until this pass is reduced
          if (!with_jacobians.ok) {
            cand = std::move(with_jacobians);
            accepted = false;
          } else {
            cand.cost = with_jacobians.cost;  // the pass H and g come from
          }
        }
        if (accepted) {
          // H and g of the candidate: the shared blocks and g from the partials its evaluation left
          // (a rejected candidate's pass is never reduced: g stays that of the accepted point, and
          // H, whose owned blocks the pass wrote, is stale until refresh_normal).
          t0 = Clock::now();
          normal.reduce(pool);
          summary.assembly_time_seconds += seconds_since(t0);
          normal_stale = false;
          // Finite residuals and Jacobians can still overflow in H = J^T J or g = J^T r: such a
          // candidate is rejected like a non-finite one, and H, g of the accepted point are
          // evaluated and assembled again there before they are used (refresh_normal).
          if (std::string overflow = normal_equations_overflow(program, normal); !overflow.empty()) {
            cand.ok = false;
            cand.failure = std::move(overflow) + detail::at_iteration(iteration);
            accepted = false;
            program.restore_state(backup);
            normal_stale = true;  // refreshed before H is used again
          }
        }
      }
      if (!cand.ok) {
        program.restore_state(backup);
        it.step_is_non_finite = true;
        failure = cand.failure;
        ++summary.num_non_finite_steps;
        summary.last_non_finite_message = cand.failure;
        if (!lm) {
          record_final_iteration(it, t_iter);
          return finish(TerminationReason::kNonFiniteStep,
                        "Gauss-Newton step " + std::to_string(iteration) + " led to a point where " + cand.failure +
                            "; the previous state was restored");
        }
      } else if (accepted) {
        const double old_cost = cost;
        cost = cand.cost;
        ++summary.successful_iterations;
        gradient_norm = max_abs(normal.gradient());
        if (lm) {
          const double f = 2.0 * it.relative_decrease - 1.0;
          lambda *= std::max(1.0 / 3.0, 1.0 - f * f * f);
          nu = 2.0;
        }
        it.step_is_successful = true;
        summary.final_cost = cost;
        record_iteration(it, t_iter);
        for (const IterationCallback& cb : options.callbacks) {
          if (cb(it) == CallbackReturn::kStop) {
            return finish(TerminationReason::kUserRequested,
                          "A callback requested stop after iteration " + std::to_string(iteration));
          }
        }
        if (std::abs(old_cost - cost) <= options.function_tolerance * old_cost) {
          return finish(TerminationReason::kFunctionTolerance,
                        "Function tolerance reached: |cost change| / cost = " +
                            sci2(old_cost > 0 ? std::abs(old_cost - cost) / old_cost : 0.0) +
                            " <= function_tolerance = " + sci2(options.function_tolerance));
        }
        if (gradient_norm <= options.gradient_tolerance) {
          return finish(TerminationReason::kGradientTolerance,
                        "Gradient tolerance reached: |gradient|_inf = " + sci2(gradient_norm) +
                            " <= gradient_tolerance = " + sci2(options.gradient_tolerance));
        }
      } else {
        program.restore_state(backup);
      }
    }
    speculate_jacobians = accepted;
    if (!accepted) {
      // LM: rejected step (not PD, non-finite candidate, or no decrease). State already restored.
      lambda *= nu;
      nu *= 2.0;
      record_iteration(it, t_iter);
      for (const IterationCallback& cb : options.callbacks) {
        if (cb(it) == CallbackReturn::kStop) {
          return finish(TerminationReason::kUserRequested,
                        "A callback requested stop after iteration " + std::to_string(iteration));
        }
      }
      if (!(lambda <= options.max_lambda)) {
        return finish(TerminationReason::kDampingLimit,
                      "Levenberg-Marquardt: lambda = " + sci2(lambda) + " exceeded max_lambda = " +
                          sci2(options.max_lambda) + " without an acceptable step" +
                          (failure.empty() ? (factor_message.empty() ? std::string() : " (last: " + factor_message + ")")
                                           : " (last candidate: " + failure + ")"));
      }
    }
    if (options.max_wall_time_seconds && seconds_since(t_start) > *options.max_wall_time_seconds) {
      return finish(TerminationReason::kMaxWallTime, "Wall-time budget exhausted: " + sci2(seconds_since(t_start)) +
                                                         " s > max_wall_time_seconds = " +
                                                         sci2(*options.max_wall_time_seconds));
    }
  }
  return finish(TerminationReason::kMaxIterations,
                "Maximum number of iterations reached: " + std::to_string(summary.iterations) +
                    " (max_iterations = " + std::to_string(options.max_iterations) + ")");
}

}  // namespace ctopt
