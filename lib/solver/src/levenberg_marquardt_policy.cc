#include "levenberg_marquardt_policy.hpp"

#include <algorithm>
#include <cmath>

#include "normal_equations.hpp"

namespace ctopt::detail {

LevenbergMarquardtPolicy::LevenbergMarquardtPolicy(const SolverOptions& options, int num_tangent)
    : gauss_newton_(options.algorithm == Algorithm::kGaussNewton),
      damping_kind_(options.damping),
      min_diagonal_(options.min_diagonal),
      max_diagonal_(options.max_diagonal),
      max_lambda_(options.max_lambda),
      min_relative_decrease_(options.min_relative_decrease),
      lambda_(options.initial_lambda),
      damping_(static_cast<std::size_t>(num_tangent), 0.0),
      rhs_(static_cast<std::size_t>(num_tangent)) {}

void LevenbergMarquardtPolicy::set_damping(const std::vector<double>& diagonal) {
  for (std::size_t c = 0; c < damping_.size(); ++c) {
    if (gauss_newton_) {
      damping_[c] = 0.0;
    } else if (damping_kind_ == Damping::kScaledDiagonal) {
      damping_[c] = lambda_ * std::clamp(diagonal[c], min_diagonal_, max_diagonal_);
    } else {
      damping_[c] = lambda_;
    }
  }
}

StepStatus LevenbergMarquardtPolicy::compute_step(NormalEquations& normal, LinearSolver& linear_solver, double* delta,
                                                  std::string& message) {
  set_damping(normal.diagonal());
  normal.set_damped_diagonal(damping_);
  const FactorizationStatus factorization = linear_solver.factorize(normal.matrix(), &message);
  if (factorization == FactorizationStatus::kFailure) return StepStatus::kBackendFailure;
  if (factorization == FactorizationStatus::kNotPositiveDefinite) return StepStatus::kNotPositiveDefinite;
  const std::vector<double>& gradient = normal.gradient();
  for (std::size_t c = 0; c < rhs_.size(); ++c) rhs_[c] = -gradient[c];
  if (!linear_solver.solve(rhs_.data(), delta, &message)) return StepStatus::kBackendFailure;
  for (std::size_t c = 0; c < rhs_.size(); ++c) {
    if (!std::isfinite(delta[c])) {
      message = "the linear solve produced a non-finite step";
      return StepStatus::kNonFiniteStep;
    }
  }
  return StepStatus::kOk;
}

double LevenbergMarquardtPolicy::model_decrease(const double* delta, const std::vector<double>& gradient) const {
  double model = 0.0;
  for (std::size_t c = 0; c < damping_.size(); ++c) model += delta[c] * (damping_[c] * delta[c] - gradient[c]);
  return 0.5 * model;
}

bool LevenbergMarquardtPolicy::is_step_acceptable(double model_decrease, double cost_change,
                                                  double relative_decrease) const {
  if (gauss_newton_) return true;
  return model_decrease > 0.0 && cost_change > 0.0 && relative_decrease > min_relative_decrease_;
}

void LevenbergMarquardtPolicy::step_accepted(double relative_decrease) {
  if (gauss_newton_) return;
  const double f = 2.0 * relative_decrease - 1.0;
  lambda_ *= std::max(1.0 / 3.0, 1.0 - f * f * f);
  nu_ = 2.0;
}

void LevenbergMarquardtPolicy::step_rejected() {
  if (gauss_newton_) return;
  lambda_ *= nu_;
  nu_ *= 2.0;
}

}  // namespace ctopt::detail
