#include "ctopt/expr/jacobian_checker.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt::expr {

namespace {
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Checks the arguments of check_jacobians; returns the blocks' tangent sizes.
std::vector<int> checked_tangent_sizes(int residual_dim, const std::vector<const double*>& parameters,
                                       const std::vector<int>& block_ambient_sizes,
                                       const std::vector<std::shared_ptr<const Manifold>>& manifolds,
                                       const JacobianCheckOptions& options) {
  const std::size_t n = parameters.size();
  if (residual_dim < 1) {
    throw InvalidArgument("check_jacobians: residual_dim " + std::to_string(residual_dim) + ", expected >= 1");
  }
  if (manifolds.size() != n || block_ambient_sizes.size() != n) {
    throw InvalidArgument("check_jacobians: " + std::to_string(n) + " parameter blocks but " +
                          std::to_string(manifolds.size()) + " manifolds and " +
                          std::to_string(block_ambient_sizes.size()) + " block sizes; expected equal counts");
  }
  if (!(options.step > 0.0) || !std::isfinite(options.step)) {
    throw InvalidArgument("check_jacobians: step " + format_double(options.step) + ", expected a positive finite number");
  }
  std::vector<int> tangent(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (parameters[i] == nullptr) {
      throw InvalidArgument("check_jacobians: parameter block " + std::to_string(i) + " is a null pointer");
    }
    tangent[i] = manifolds[i] ? manifolds[i]->tangent_size() : block_ambient_sizes[i];
    if (manifolds[i] && manifolds[i]->ambient_size() != block_ambient_sizes[i]) {
      throw InvalidArgument("check_jacobians: block " + std::to_string(i) + " has ambient size " +
                            std::to_string(block_ambient_sizes[i]) + " but its manifold expects " +
                            std::to_string(manifolds[i]->ambient_size()));
    }
  }
  return tangent;
}

/// The central-difference Jacobian of the residual in the tangent directions of block i (ambient
/// size `ambient`, tangent size `tangent`, values `x`), with the other blocks at `perturbed` (whose
/// entry i is pointed at a perturbed copy meanwhile). False and `failure` if the residual cannot be
/// evaluated at a perturbed point.
bool numeric_block_jacobian(const ResidualEvaluator& evaluate, int residual_dim, std::size_t i, int ambient, int tangent,
                            const std::vector<double>& x, const Manifold* manifold, double h,
                            std::vector<const double*>& perturbed, Eigen::MatrixXd& num, std::string& failure) {
  num.resize(residual_dim, tangent);
  std::vector<double> x_plus(static_cast<std::size_t>(ambient));
  const double* const original = perturbed[i];
  perturbed[i] = x_plus.data();
  for (int k = 0; k < tangent; ++k) {
    Eigen::VectorXd delta = Eigen::VectorXd::Zero(tangent);
    Eigen::VectorXd rp(residual_dim), rm(residual_dim);
    for (int sign = 0; sign < 2; ++sign) {
      delta(k) = sign == 0 ? h : -h;
      if (manifold) {
        manifold->plus(x.data(), delta.data(), x_plus.data());
      } else {
        for (int a = 0; a < ambient; ++a) x_plus[static_cast<std::size_t>(a)] = x[static_cast<std::size_t>(a)] + delta(a);
      }
      if (!evaluate(perturbed.data(), sign == 0 ? rp.data() : rm.data(), nullptr)) {
        failure = "the residual could not be evaluated at a perturbed point (block " + std::to_string(i) +
                  ", direction " + std::to_string(k) + ")";
        return false;
      }
    }
    num.col(k) = (rp - rm) / (2.0 * h);
  }
  perturbed[i] = original;
  return true;
}

/// Compares block `block`'s analytic and numeric Jacobians entry by entry: the maxima and `ok` of
/// `result`, every entry appended to `entries`.
void compare_block(int block, const RowMajor& analytic, const Eigen::MatrixXd& numeric,
                   const JacobianCheckOptions& options, JacobianCheckResult& result,
                   std::vector<JacobianEntryError>& entries) {
  for (int r = 0; r < static_cast<int>(analytic.rows()); ++r) {
    for (int c = 0; c < static_cast<int>(analytic.cols()); ++c) {
      JacobianEntryError e;
      e.block = block;
      e.row = r;
      e.col = c;
      e.analytic = analytic(r, c);
      e.numeric = numeric(r, c);
      e.abs_error = std::abs(e.analytic - e.numeric);
      const double scale = std::max(std::abs(e.analytic), std::abs(e.numeric));
      e.rel_error = scale > 0.0 ? e.abs_error / scale : 0.0;
      e.excess = e.abs_error - (options.absolute_tolerance + options.relative_tolerance * scale);
      if (!(e.excess <= 0.0)) result.ok = false;  // NaN fails too
      result.max_abs_error = std::max(result.max_abs_error, e.abs_error);
      result.max_rel_error = std::max(result.max_rel_error, e.rel_error);
      entries.push_back(e);
    }
  }
}

}  // namespace

JacobianCheckResult check_jacobians(const ResidualEvaluator& evaluate, int residual_dim,
                                    const std::vector<const double*>& parameters,
                                    const std::vector<int>& block_ambient_sizes,
                                    const std::vector<std::shared_ptr<const Manifold>>& manifolds,
                                    const JacobianCheckOptions& options) {
  const std::vector<int> tangent =
      checked_tangent_sizes(residual_dim, parameters, block_ambient_sizes, manifolds, options);
  const std::size_t n = parameters.size();
  JacobianCheckResult result;
  // Analytic Jacobians at x.
  std::vector<RowMajor> jac(n);
  std::vector<double*> jac_ptr(n);
  for (std::size_t i = 0; i < n; ++i) {
    jac[i] = RowMajor::Zero(residual_dim, tangent[i]);
    jac_ptr[i] = jac[i].data();
  }
  Eigen::VectorXd r0(residual_dim);
  if (!evaluate(parameters.data(), r0.data(), jac_ptr.data())) {
    result.ok = false;
    result.message = "the residual could not be evaluated at the given parameters";
    return result;
  }
  // Numeric Jacobians: perturb one block at a time on a copy.
  std::vector<const double*> perturbed(parameters);
  std::vector<JacobianEntryError> entries;
  for (std::size_t i = 0; i < n; ++i) {
    const int ambient = block_ambient_sizes[i];
    const std::vector<double> x(parameters[i], parameters[i] + ambient);
    Eigen::MatrixXd num;
    if (!numeric_block_jacobian(evaluate, residual_dim, i, ambient, tangent[i], x, manifolds[i].get(), options.step,
                                perturbed, num, result.message)) {
      result.ok = false;
      return result;
    }
    compare_block(static_cast<int>(i), jac[i], num, options, result, entries);
    result.analytic.emplace_back(jac[i]);
    result.numeric.push_back(std::move(num));
  }
  std::sort(entries.begin(), entries.end(),
            [](const JacobianEntryError& a, const JacobianEntryError& b) { return a.excess > b.excess; });
  const std::size_t keep = std::min(entries.size(), static_cast<std::size_t>(std::max(0, options.max_reported_entries)));
  result.worst.assign(entries.begin(), entries.begin() + static_cast<std::ptrdiff_t>(keep));
  return result;
}

JacobianCheckResult check_jacobians(const ResidualFunction& function, const std::vector<const double*>& parameters,
                                    const std::vector<std::shared_ptr<const Manifold>>& manifolds,
                                    const JacobianCheckOptions& options) {
  const std::vector<ParameterBlockSize> sizes = function.parameter_block_sizes();
  std::vector<int> ambient(parameters.size());
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    if (i < manifolds.size() && manifolds[i]) {
      ambient[i] = manifolds[i]->ambient_size();
    } else if (i < sizes.size()) {
      ambient[i] = sizes[i].ambient;
    } else {
      throw InvalidArgument("check_jacobians: block " + std::to_string(i) +
                            " has no manifold and the function reports no parameter block sizes");
    }
  }
  return check_jacobians(
      [&function](const double* const* p, double* r, double* const* j) { return function.evaluate(p, r, j); },
      function.residual_dim(), parameters, ambient, manifolds, options);
}

std::string JacobianCheckResult::report() const {
  std::ostringstream os;
  if (!message.empty()) {
    os << "Jacobian check could not run: " << message << "\n";
    return os.str();
  }
  os << "Jacobian check " << (ok ? "PASSED" : "FAILED") << ": max abs error " << format_double(max_abs_error)
     << ", max rel error " << format_double(max_rel_error) << "\n";
  if (!worst.empty()) os << "worst entries (block, row, col: analytic vs numeric, abs error, rel error):\n";
  for (const JacobianEntryError& e : worst) {
    os << "  " << e.block << ", " << e.row << ", " << e.col << ": " << format_double(e.analytic) << " vs "
       << format_double(e.numeric) << ", " << format_double(e.abs_error) << ", " << format_double(e.rel_error)
       << (e.excess > 0.0 || !(e.excess <= 0.0) ? "  <-- exceeds tolerance" : "") << "\n";
  }
  return os.str();
}

}  // namespace ctopt::expr
