// The least-squares best approximation of attitude samples by a spline, its two starting points and
// the angle errors (ctopt/experiments/spacecraft/approximation.hpp). The one translation unit that instantiates
// the fit for every order 2 … 16 (the residual expression 2 log(q(t) q̄⁻¹) per order).
#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/experiments/spacecraft/approximation.hpp"
#include "ctopt/expr.hpp"
#include "ctopt/expr/residual.hpp"
#include "ctopt/expr/spline.hpp"
#include "ctopt/solver/problem.hpp"
#include "ctopt/solver/solver.hpp"
#include "ctopt/spline/association.hpp"
#include "ctopt/spline/fit.hpp"
#include "ctopt/spline/lie_spline.hpp"

namespace ctopt::spacecraft {

namespace {

constexpr int kMaxRounds = 3;
constexpr int kMaxIterations = 200;
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

void check_samples(const char* where, std::span<const double> times, std::span<const S3> attitudes) {
  if (times.size() != attitudes.size())
    throw InvalidArgument(std::string(where) + ": " + std::to_string(times.size()) + " times but " +
                          std::to_string(attitudes.size()) + " attitudes, expected one attitude per time");
  if (times.empty()) throw InvalidArgument(std::string(where) + ": no samples, expected at least one");
}

/// e = 2 log(q(t) q̄⁻¹), the rotation vector of the error (norm = angle, rad).
template <int O>
auto approximation_error(const expr::GroupSplineVariables<S3, O>& q, double t, const S3& target) {
  return 2.0 * expr::log(q.value(t) * expr::constant(target.inverse(), "q_true^-1"));
}

/// The spline with the vertices stored in `data` (K × 4, projected onto S3 against round-off).
template <int O>
LieSpline<S3, O> spline_from(const KnotSequence& knots, const std::vector<double>& data) {
  std::vector<S3> vertices;
  vertices.reserve(data.size() / 4);
  for (std::size_t k = 0; k < data.size() / 4; ++k)
    vertices.push_back(S3::project(Eigen::Map<const Eigen::Vector4d>(data.data() + 4 * k)));
  return LieSpline<S3, O>(knots, std::move(vertices));
}

/// The targets with the sign that makes (q(t_j) q̄_j⁻¹).w ≥ 0 for the spline; true if any sign
/// differs from `targets` as given.
template <int O>
bool align_signs(const LieSpline<S3, O>& spline, std::span<const double> times, std::vector<S3>& targets) {
  bool changed = false;
  for (std::size_t j = 0; j < times.size(); ++j) {
    if ((spline.value(times[j]) * targets[j].inverse()).w() < 0.0) {
      targets[j] = S3::from_coeffs(-targets[j].coeffs());
      changed = true;
    }
  }
  return changed;
}

template <int O>
AnySpline<S3> refine(const LieSpline<S3, O>& initial, std::span<const double> times, std::span<const S3> attitudes,
                     BestApproximationReport& report) {
  const KnotSequence& knots = initial.knots();
  for (std::size_t j = 0; j < times.size(); ++j) {
    if (!knots.contains(times[j]))
      throw InvalidArgument("refine_best_approximation: times[" + std::to_string(j) + "] = " +
                            format_double(times[j]) + " is outside the valid range [" + format_double(knots.t_min()) +
                            ", " + format_double(knots.t_max()) + "] of the spline");
  }
  std::vector<double> data(4 * initial.control_vertices().size());
  for (std::size_t k = 0; k < initial.control_vertices().size(); ++k)
    Eigen::Map<Eigen::Vector4d>(data.data() + 4 * k) = initial.control_vertices()[k].coeffs();
  std::vector<S3> targets(attitudes.begin(), attitudes.end());
  align_signs(initial, times, targets);

  SolverOptions options;
  options.max_iterations = kMaxIterations;
  options.damping = Damping::kIdentity;
  options.initial_lambda = 1e-9;
  options.function_tolerance = 1e-10;
  options.parameter_tolerance = 1e-12;
  options.gradient_tolerance = 0.0;  // the residuals may be tiny: stop on the relative criteria only
  report = BestApproximationReport{};
  report.converged = true;
  for (int round = 0; round < kMaxRounds; ++round) {
    const expr::GroupSplineVariables<S3, O> q(knots, data.data(), "q");
    Problem problem;
    expr::ParameterBlockRegistry registry;
    for (std::size_t j = 0; j < times.size(); ++j)
      registry.add(problem, expr::make_residual_block(approximation_error(q, times[j], targets[j])));
    const Summary summary = solve(problem, options);
    ++report.rounds;
    report.iterations += summary.iterations;
    report.converged = report.converged && summary.converged();
    report.message = summary.brief_report();
    // A start where some residual is undefined (log(−1)) must never win on its cost of 0.
    report.final_cost = summary.termination_reason == TerminationReason::kInvalidInitialPoint
                            ? std::numeric_limits<double>::infinity()
                            : summary.final_cost;
    if (!align_signs(spline_from<O>(knots, data), times, targets)) break;
  }
  return AnySpline<S3>(spline_from<O>(knots, data));
}

}  // namespace

AnySpline<S3> refine_best_approximation(const AnySpline<S3>& initial, std::span<const double> times,
                                        std::span<const S3> attitudes, BestApproximationReport* report) {
  check_samples("refine_best_approximation", times, attitudes);
  BestApproximationReport local;
  AnySpline<S3> result =
      initial.visit([&](const auto& typed) { return refine(typed, times, attitudes, report ? *report : local); });
  return result;
}

std::vector<S3> greville_vertices(const KnotSequence& knots, std::span<const double> times,
                                  std::span<const S3> attitudes) {
  check_samples("greville_vertices", times, attitudes);
  for (std::size_t j = 1; j < times.size(); ++j) {
    if (!(times[j] >= times[j - 1]))
      throw InvalidArgument("greville_vertices: times[" + std::to_string(j) + "] = " + format_double(times[j]) +
                            " is smaller than times[" + std::to_string(j - 1) + "] = " + format_double(times[j - 1]) +
                            ", expected nondecreasing times");
  }
  // The signs of the dense samples follow the trajectory continuously (Section III.K), so that
  // consecutive vertices may be more than 180° of rotation apart (up to 360°, which an S3 spline
  // still represents) without being wrapped the short way round.
  const std::vector<S3> path = associate_quaternion_signs(attitudes).quaternions;
  const int order = knots.order();
  const auto& t = knots.knots();
  std::vector<S3> vertices;
  for (int j = 0; j < knots.num_control_vertices(); ++j) {
    double xi = 0.0;  // Greville abscissa: the mean of knots()[j + 1] … knots()[j + O − 1]
    for (int i = 1; i < order; ++i) xi += t[static_cast<std::size_t>(j + i)];
    xi /= order - 1;
    const auto it = std::lower_bound(times.begin(), times.end(), xi);
    std::size_t k = static_cast<std::size_t>(it - times.begin());
    if (k == times.size() || (k > 0 && xi - times[k - 1] <= times[k] - xi)) k = k == 0 ? 0 : k - 1;
    vertices.push_back(path[k]);
  }
  return vertices;
}

AnySpline<S3> best_approximation(const KnotSequence& knots, std::span<const double> times,
                                 std::span<const S3> attitudes, BestApproximationReport* report) {
  check_samples("best_approximation", times, attitudes);
  FitOptions plain;
  plain.acceleration_penalty = 0.0;
  // A start that cannot be built (a fitted control point that cannot be normalized, or two
  // consecutive vertices exactly 360° apart) is skipped; if both fail, the first error is thrown.
  struct Start {
    std::optional<AnySpline<S3>> spline;
    BestApproximationReport report;
    std::exception_ptr error;
  };
  const auto run = [&](auto make_initial) {
    Start s;
    try {
      s.spline = refine_best_approximation(make_initial(), times, attitudes, &s.report);
    } catch (const InvalidArgument&) {
      s.error = std::current_exception();
    }
    return s;
  };
  Start rough = run([&] { return fit_any_spline<S3>(knots, times, attitudes, plain); });
  Start greville = run([&] { return AnySpline<S3>(knots, greville_vertices(knots, times, attitudes)); });
  if (!rough.spline && !greville.spline) std::rethrow_exception(rough.error);
  const bool use_greville =
      !rough.spline || (greville.spline && greville.report.final_cost < rough.report.final_cost);
  if (report) {
    *report = use_greville ? greville.report : rough.report;
    report->start = use_greville ? "Greville" : "rough fit";
    report->iterations = rough.report.iterations + greville.report.iterations;
    report->rounds = rough.report.rounds + greville.report.rounds;
  }
  return use_greville ? std::move(*greville.spline) : std::move(*rough.spline);
}

AngleErrors angle_errors(const AnySpline<S3>& spline, std::span<const double> times, std::span<const S3> attitudes) {
  check_samples("angle_errors", times, attitudes);
  return spline.visit([&](const auto& typed) {
    AngleErrors e;
    double sum = 0.0;
    for (std::size_t k = 0; k < times.size(); ++k) {
      const double angle = rotation_angle_between(typed.value(times[k]), attitudes[k]) * kRadToDeg;
      sum += angle;
      e.max_deg = std::max(e.max_deg, angle);
    }
    e.mean_deg = sum / static_cast<double>(times.size());
    return e;
  });
}

}  // namespace ctopt::spacecraft
