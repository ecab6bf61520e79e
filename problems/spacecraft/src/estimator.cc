// The estimator registry and the spline estimator pipeline (ctopt/spacecraft/estimator.hpp,
// ctopt/spacecraft/spline_estimator.hpp, src/spline_pipeline.hpp).
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/solver/covariance.hpp"
#include "ctopt/spacecraft/estimator.hpp"
#include "ctopt/spacecraft/initial_state_search.hpp"
#include "ctopt/spacecraft/initialization.hpp"
#include "ctopt/spacecraft/mekf.hpp"
#include "ctopt/spacecraft/spline_estimator.hpp"
#include "ctopt/spacecraft/spline_problem.hpp"
#include "ctopt/spacecraft/vandersteen_estimator.hpp"
#include "ctopt/spline/any_spline.hpp"
#include "ctopt/spline/order_dispatch.hpp"
#include "spline_pipeline.hpp"

namespace ctopt::spacecraft {

namespace {

/// One solve of the order-O problem, type-erased.
struct SplineSolve {
  AnySpline<S3> attitude;
  Eigen::Vector3d final_bias;
  std::shared_ptr<const AnySpline<Rn<3>>> bias;  ///< gyro-based form only
  Summary summary;
  std::vector<AttitudeCovarianceSample> covariance;  ///< at the requested times
  std::string covariance_message;                   ///< why covariance is empty, if it is
};

/// The posterior covariance of q(t) at `times` (ctopt/spacecraft/attitude_covariance.hpp): A H⁻¹ Aᵀ
/// with A = J_value_phi(t) on the O active attitude vertices. Throws DomainError (H not positive
/// definite) and InvalidArgument (a vertex that is not a parameter block: a bug).
template <int O>
std::vector<AttitudeCovarianceSample> attitude_covariance(SplineAttitudeProblem<O>& problem,
                                                          const std::vector<double>& times) {
  const LieSpline<S3, O> q = problem.attitude();
  const std::vector<double*>& vertices = problem.attitude_variables().vertices();
  std::vector<TangentLinearMap> maps;
  maps.reserve(times.size());
  for (const double t : times) {
    const auto jacobian = q.J_value_phi(std::clamp(t, q.t_min(), q.t_max()));
    TangentLinearMap map{3, {}};
    for (int j = 0; j < O; ++j) {
      const std::size_t k = static_cast<std::size_t>(jacobian.first_vertex + j);
      const std::optional<ParameterBlockId> id = problem.registry().find(vertices.at(k));
      if (!id) throw InvalidArgument("attitude vertex " + std::to_string(k) + " is not a parameter block");
      map.terms.emplace_back(*id, jacobian.blocks[static_cast<std::size_t>(j)]);
    }
    maps.push_back(std::move(map));
  }
  const std::vector<Eigen::MatrixXd> cov = compute_linear_map_covariances(problem.problem(), maps);
  std::vector<AttitudeCovarianceSample> out;
  // The vertices' chart is S3's φ (exp(φ) rotates by 2|φ|, Eq. 33): δθ = 2φ, Cov(δθ) = 4 Cov(φ).
  for (std::size_t i = 0; i < times.size(); ++i) out.push_back({times[i], 4.0 * cov[i]});
  return out;
}

/// Solves the order-O problem from `init`; with `iterates`, appends the estimate at iteration 0
/// and after every further iteration (the solver's callbacks see the state after each one).
SplineSolve solve_spline(int order, const SensorReadings& readings, const EstimatorSettings& settings,
                         SplineGrid grid, const AttitudeSequence& init, SolverOptions options,
                         std::vector<std::shared_ptr<const AttitudeTrajectory>>* iterates = nullptr,
                         const std::vector<double>* covariance_times = nullptr) {
  return dispatch_order(order, [&](auto order_constant) {
    constexpr int O = decltype(order_constant)::value;
    SplineAttitudeProblem<O> problem(readings, settings, grid, init.times, init.attitudes);
    if (iterates != nullptr) {
      options.callbacks.push_back([&problem, iterates](const IterationSummary&) {
        iterates->push_back(std::make_shared<SplineTrajectory>(AnySpline<S3>(problem.attitude())));
        return CallbackReturn::kContinue;
      });
    }
    Summary summary = problem.solve(options);
    SplineSolve out{AnySpline<S3>(problem.attitude()), problem.bias(grid.t_end), nullptr, std::move(summary), {}, {}};
    if (problem.gyro_based()) {
      std::vector<Rn<3>> b;
      for (const double* v : problem.bias_variables().vertices()) b.emplace_back(Eigen::Vector3d(v[0], v[1], v[2]));
      out.bias = std::make_shared<const AnySpline<Rn<3>>>(problem.knots(), std::move(b));
    }
    if (covariance_times != nullptr && !covariance_times->empty()) {
      try {
        out.covariance = attitude_covariance(problem, *covariance_times);
      } catch (const DomainError& e) {
        out.covariance_message = e.what();
      }
    }
    return out;
  });
}

/// The sequence `estimate` at `times`.
AttitudeSequence resample(const AnySpline<S3>& estimate, const std::vector<double>& times) {
  AttitudeSequence seq{times, {}};
  for (double t : times) seq.attitudes.push_back(estimate.value(std::min(t, estimate.t_max())));
  return seq;
}

void check_settings(const SensorReadings& readings, const EstimatorSettings& s) {
  const double T = readings.duration;
  if (!std::isfinite(T) || !(T > 0.0)) {
    throw InvalidArgument("spline estimator: duration = " + format_double(T) + " s, expected a finite value > 0");
  }
  if (!std::isfinite(s.knot_spacing) || s.knot_spacing < 0.0) {
    throw InvalidArgument("spline estimator: knot spacing = " + format_double(s.knot_spacing) +
                          " s, expected a finite value > 0 (or 0 for the default)");
  }
  if (s.max_iterations < 1) {
    throw InvalidArgument("spline estimator: max_iterations = " + std::to_string(s.max_iterations) +
                          ", expected at least 1");
  }
  for (const auto& [value, name] : {std::pair{s.function_tolerance, "function_tolerance"},
                                    std::pair{s.parameter_tolerance, "parameter_tolerance"},
                                    std::pair{s.gradient_tolerance, "gradient_tolerance"}}) {
    if (!std::isfinite(value) || value < 0.0)
      throw InvalidArgument(std::string("spline estimator: ") + name + " = " + format_double(value) +
                            ", expected a finite value >= 0");
  }
  if (s.loss != RobustLoss::kNone && (!std::isfinite(s.loss_scale) || !(s.loss_scale > 0.0))) {
    throw InvalidArgument("spline estimator: loss_scale = " + format_double(s.loss_scale) +
                          " (sigma), expected a finite value > 0");
  }
  if (!std::isfinite(s.init_subbatch) || !(s.init_subbatch > 0.0)) {
    throw InvalidArgument("spline estimator: init_subbatch = " + format_double(s.init_subbatch) +
                          " s, expected a finite value > 0");
  }
  if (!std::isfinite(s.uncertainty_window) || s.uncertainty_window < 0.0) {
    throw InvalidArgument("spline estimator: uncertainty_window = " + format_double(s.uncertainty_window) +
                          " s, expected a finite value >= 0 (0 = no covariance)");
  }
  if (s.uncertainty_samples < 1) {
    throw InvalidArgument("spline estimator: uncertainty_samples = " + std::to_string(s.uncertainty_samples) +
                          ", expected at least 1");
  }
  if (!std::isfinite(s.prior_rate_sigma) || !(s.prior_rate_sigma > 0.0)) {
    throw InvalidArgument("spline estimator: prior_rate_sigma = " + format_double(s.prior_rate_sigma) +
                          " rad/s, expected a finite value > 0");
  }
  try {
    check_search_options(s.search);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(std::string("spline estimator: ") + e.what());
  }
}

}  // namespace

const char* to_string(InitialGuess guess) {
  switch (guess) {
    case InitialGuess::kInitialStateSearch: return "search";
    case InitialGuess::kSectionIVE: return "section-iv-e";
    case InitialGuess::kConstantAtPrior: return "constant-at-prior";
  }
  return "search";
}

InitialGuess parse_initial_guess(std::string_view text) {
  for (const InitialGuess g : {InitialGuess::kInitialStateSearch, InitialGuess::kSectionIVE, InitialGuess::kConstantAtPrior})
    if (text == to_string(g)) return g;
  throw InvalidArgument("unknown initial guess '" + std::string(text) +
                        "', expected search, section-iv-e or constant-at-prior");
}

SplineEstimator::SplineEstimator(int order) : order_(order) { check_supported_order(order); }

std::string SplineEstimator::name() const { return "spl" + std::to_string(order_); }

std::optional<double> SplineEstimator::knot_spacing(const EstimatorSettings& settings, double sensor_period) const {
  if (settings.knot_spacing > 0.0) return settings.knot_spacing;
  return (order_ == 2 ? 1.0 : 2.0) * sensor_period;
}

void SplineEstimator::check_configuration(const EstimatorSettings& settings, double /*sensor_period*/) const {
  if (order_ == 2 && !settings.sensors.gyro) {
    throw InvalidArgument(
        "spl2 cannot use the dynamics model (the model of the estimators without the gyro): a linear spline's "
        "angular acceleration is zero inside a segment and undefined at the knots, so Euler's equation (Eq. 54) "
        "does not constrain it; expected gyro among the sensors, or a spline order >= 3");
  }
}

EstimateResult SplineEstimator::estimate(const SensorReadings& readings, const EstimatorSettings& settings) const {
  check_configuration(settings, readings.sensor_period);
  return detail::estimate_with_spline(order_, *knot_spacing(settings, readings.sensor_period), GyroTerm::kRate,
                                      readings, settings);
}

namespace detail {

EstimateResult estimate_with_spline(int order, double spacing, GyroTerm gyro_term, const SensorReadings& input,
                                    const EstimatorSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  check_settings(input, settings);
  // Non-finite readings and repeated times left out (or rejected), unsorted ones rejected.
  const std::string who = gyro_term == GyroTerm::kVandersteenStep ? "splVan" : "spl" + std::to_string(order);
  const ScreenedReadings screened(input, settings.sensors, settings.bad_readings, who);
  const SensorReadings& readings = screened.readings();
  const double T = readings.duration;
  // The problem builder's checks, before any work (throws InvalidArgument).
  validate_spline_problem(readings, settings, {T, spacing, gyro_term});

  SolverOptions options;
  // Levenberg's identity damping: Marquardt's scaled diagonal (the solver's default) needs 15
  // iterations at order 4 in the default configuration and does not converge within 100 at orders
  // >= 12 with 2 s knots, whose near-null vertex directions it barely damps; the identity converges
  // in 3 and about 60 (docs/SPACECRAFT.md).
  options.damping = settings.damping;
  options.max_iterations = settings.max_iterations;
  options.function_tolerance = settings.function_tolerance;
  options.parameter_tolerance = settings.parameter_tolerance;
  options.gradient_tolerance = settings.gradient_tolerance;
  options.log = settings.log;

  EstimateResult result;
  const auto seconds = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  try {
    AttitudeSequence init;
    InitializationStrategy strategy = initialization_strategy(settings.sensors);
    if (settings.initial_guess == InitialGuess::kConstantAtPrior) strategy = InitializationStrategy::kConstant;
    if (settings.initial_guess == InitialGuess::kInitialStateSearch && strategy != InitializationStrategy::kQMethod)
      strategy = InitializationStrategy::kInitialStateSearch;
    switch (strategy) {
      case InitializationStrategy::kInitialStateSearch:
        init = search_initial_state(readings, settings, T, settings.search).sequence;
        break;
      case InitializationStrategy::kQMethod:
        init = qmethod_sequence(readings, settings.noise, T);
        break;
      case InitializationStrategy::kConstant:
        init = constant_sequence(bearing_times(readings, settings.sensors, T), settings.prior_attitude_mean);
        break;
      case InitializationStrategy::kGyroIntegration: {
        const int n = std::max(1, static_cast<int>(std::lround(T / settings.init_subbatch)));
        S3 q_start = settings.prior_attitude_mean;
        Eigen::Vector3d bias = settings.prior_bias_mean;
        for (int k = 0; k < n; ++k) {
          const double t_a = T * k / n, t_b = k + 1 == n ? T : T * (k + 1) / n;
          AttitudeSequence part = integrate_gyro(readings.gyro, t_a, t_b, q_start, bias);
          const std::size_t skip = init.times.empty() ? 0 : 1;  // t_a is already the last element
          init.times.insert(init.times.end(), part.times.begin() + skip, part.times.end());
          init.attitudes.insert(init.attitudes.end(), part.attitudes.begin() + skip, part.attitudes.end());
          if (k + 1 == n) break;
          const SplineSolve sub =
              solve_spline(order, readings, settings, {t_b, std::min(spacing, t_b), gyro_term}, init, options);
          init = resample(sub.attitude, init.times);
          q_start = init.attitudes.back();
          bias = sub.final_bias;
        }
        break;
      }
    }
    const std::vector<double> covariance_times =
        settings.uncertainty_window > 0.0
            ? uncertainty_sample_times(readings, settings.sensors, T, settings.uncertainty_window,
                                       settings.uncertainty_samples)
            : std::vector<double>{};
    const SplineSolve final_solve = solve_spline(order, readings, settings, {T, spacing, gyro_term}, init, options,
                                                 settings.record_iterates ? &result.iterates : nullptr,
                                                 &covariance_times);
    result.attitude_covariance = final_solve.covariance;
    result.covariance_message = final_solve.covariance_message;
    if (settings.uncertainty_window > 0.0 && covariance_times.empty())
      result.covariance_message = "no bearing reading in the uncertainty window";
    const Summary& s = final_solve.summary;
    for (const IterationSummary& it : s.iteration_log) {
      if (it.iteration > 0) result.iteration_seconds.push_back(it.iteration_time_seconds);
    }
    result.trajectory = std::make_shared<SplineTrajectory>(final_solve.attitude);
    result.bias = final_solve.bias;
    result.converged = s.converged() && std::isfinite(s.final_cost);
    result.message = s.brief_report();
    result.iterations = s.iterations;
    result.final_cost = s.final_cost;
  } catch (const DomainError& e) {
    result.converged = false;
    result.message = std::string("numerical failure: ") + e.what();
  } catch (const InvalidArgument& e) {
    result.converged = false;
    result.message = std::string("failed: ") + e.what();
  }
  result.data = screened.report;
  if (result.data.total() > 0) result.message += "; " + result.data.summary();
  result.solve_seconds = seconds();
  return result;
}

}  // namespace detail

std::unique_ptr<Estimator> make_estimator(std::string_view name) {
  if (name == "MEKF") return std::make_unique<MekfEstimator>();
  if (name.size() > 3 && name.substr(0, 3) == "spl") {
    int order = 0;
    const std::string_view digits = name.substr(3);
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), order);
    if (ec == std::errc() && end == digits.data() + digits.size() && order >= kMinOrder && order <= kMaxOrder &&
        digits.front() != '0') {
      return std::make_unique<SplineEstimator>(order);
    }
  }
  if (name == VandersteenEstimator::kName) return std::make_unique<VandersteenEstimator>();
  std::string known;
  for (const std::string& n : known_estimator_names()) known += (known.empty() ? "" : ", ") + n;
  // "splO" with a well-formed order outside 2 … 16 gets its own message (the family is known).
  if (name.size() > 3 && name.substr(0, 3) == "spl" && name[3] != '0' &&
      std::all_of(name.begin() + 3, name.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    throw InvalidArgument("spline order " + std::string(name.substr(3)) + " is outside " + std::to_string(kMinOrder) +
                          " ... " + std::to_string(kMaxOrder) + ", expected splO with O = " +
                          std::to_string(kMinOrder) + " ... " + std::to_string(kMaxOrder) + " (unknown estimator '" +
                          std::string(name) + "', expected one of " + known + ")");
  }
  throw InvalidArgument("unknown estimator '" + std::string(name) + "', expected one of " + known);
}

std::vector<std::string> known_estimator_names() {
  std::vector<std::string> names;
  for (int o = kMinOrder; o <= kMaxOrder; ++o) names.push_back("spl" + std::to_string(o));
  names.emplace_back(VandersteenEstimator::kName);
  names.push_back("MEKF");
  return names;
}

}  // namespace ctopt::spacecraft
