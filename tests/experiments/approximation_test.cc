// Tests of the approximation study of Fig. 16 (ctopt/experiments/spacecraft/approximation.hpp): the error falls
// with S/N, the fit is the least-squares optimum (checked against the exact 1-D fit of the angle,
// which a rotation about a fixed axis reduces to), order 2 matches the asymptotic closed form, the
// paper's "below 1e-4 deg at S/N = 360" on the spacecraft trajectory, thread-count independence,
// the JSON document, the table and every configuration error.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/expect_error.hpp"
#include "ctopt/core/json.hpp"
#include "ctopt/experiments/spacecraft/approximation.hpp"
#include "ctopt/lie/rn.hpp"
#include "ctopt/spline/fit.hpp"
#include "ctopt/spline/knot_sequence.hpp"

namespace ctopt::spacecraft {
namespace {

using test_support::expect_invalid;

constexpr double kPi = 3.14159265358979323846;

/// A study with only sinusoids.
ApproximationStudyConfig sinusoid_study(std::vector<int> orders, std::vector<double> s_over_n,
                                        std::vector<double> amplitudes) {
  ApproximationStudyConfig c;
  c.orders = std::move(orders);
  c.s_over_n = std::move(s_over_n);
  c.amplitudes_deg = std::move(amplitudes);
  c.spacecraft_durations.clear();
  return c;
}

TEST(SinusoidAttitude, RotatesByTheSineAngleAboutTheFixedAxis) {
  for (double t : {0.0, 0.1, 0.25, 0.6, 1.75}) {
    const S3 q = sinusoid_attitude(90.0, 1.0, t);
    EXPECT_NEAR(q.rotation_angle(), std::abs(0.5 * kPi * std::sin(2.0 * kPi * t)), 1e-12) << "t = " << t;
    if (q.rotation_angle() > 1e-6) {
      const Eigen::Vector3d axis = q.vec().normalized() * (std::sin(2.0 * kPi * t) > 0 ? 1.0 : -1.0);
      EXPECT_NEAR((axis - Eigen::Vector3d(1, 1, 1).normalized()).norm(), 0.0, 1e-12);
    }
  }
}

TEST(ApproximationStudy, ErrorDecreasesWithSOverNForEveryOrderOnTheSinusoid) {
#ifdef CTOPT_SANITIZED
  const std::vector<int> orders{2, 5};  // orders 3 ... 9 are the Release build's (order 9: the Greville test)
#else
  const std::vector<int> orders{2, 3, 4, 5, 6, 7, 8, 9};
#endif
  const ApproximationStudyResults r = run_approximation_study(sinusoid_study(orders, {3, 6, 12}, {45.0}));
  ASSERT_EQ(r.trajectories.size(), 1u);
  const ApproximationTrajectoryResult& t = r.trajectories[0];
  EXPECT_EQ(t.name, "sinusoid A=45deg");
  EXPECT_EQ(t.periods, 5.0);
  EXPECT_EQ(t.duration, 5.0);
  for (std::size_t o = 0; o < orders.size(); ++o) {
    for (std::size_t k = 0; k < 3; ++k) {
      const ApproximationCell& cell = t.cells[o][k];
      EXPECT_EQ(cell.segments, 15 * (1 << k));
      EXPECT_TRUE(cell.converged) << "order " << orders[o] << ", S/N index " << k << ": " << cell.message;
      EXPECT_GE(cell.max_error_deg, cell.mean_error_deg);
      if (k > 0) {
        EXPECT_LT(cell.mean_error_deg, 0.5 * t.cells[o][k - 1].mean_error_deg) << "order " << orders[o];
      }
    }
    // Higher orders approximate better once the knots resolve the period (S/N = 12).
    if (o > 0) {
      EXPECT_LT(t.cells[o][2].mean_error_deg, t.cells[o - 1][2].mean_error_deg) << "order " << orders[o];
    }
  }
}

/// About a fixed axis every rotation is exp(½ θ n), the spline stays in that one-parameter group and
/// 2 log(q(t) q̄⁻¹) = (θ_fit(t) − θ(t)) n: the best approximation is the linear least-squares B-spline
/// of the angle θ(t), computed here independently with the additive fit (penalty 0).
TEST(ApproximationStudy, BestFitIsTheLeastSquaresFitOfTheAngleAboutAFixedAxis) {
  const double amplitude = 90.0, T = 5.0;
  for (int order : {2, 4, 7}) {
    const int segments = 40;
    const KnotSequence knots = KnotSequence::uniform_count(0.0, T, segments, order);
    std::vector<double> times, eval_times;
    std::vector<S3> attitudes, eval_attitudes;
    std::vector<R3> angles;
    for (int j = 0; j < 600; ++j) {
      const double t = (j + 0.5) * T / 600;
      times.push_back(t);
      attitudes.push_back(sinusoid_attitude(amplitude, 1.0, t));
      angles.push_back(R3(Eigen::Vector3d(amplitude * kPi / 180.0 * std::sin(2.0 * kPi * t), 0.0, 0.0)));
    }
    for (int k = 0; k <= 1800; ++k) {
      eval_times.push_back(k * T / 1800);
      eval_attitudes.push_back(sinusoid_attitude(amplitude, 1.0, eval_times.back()));
    }
    FitOptions plain;
    plain.acceleration_penalty = 0.0;
    const AnySpline<S3> rough = fit_any_spline<S3>(knots, times, attitudes, plain);
    BestApproximationReport report;
    const AnySpline<S3> best = refine_best_approximation(rough, times, attitudes, &report);
    EXPECT_TRUE(report.converged) << report.message;
    EXPECT_EQ(report.rounds, 1);
    const AnySpline<R3> reference = fit_any_spline<R3>(knots, times, angles, plain);
    double reference_mean = 0.0;
    for (double t : eval_times) {
      const double theta = amplitude * kPi / 180.0 * std::sin(2.0 * kPi * t);
      reference_mean += std::abs(reference.value(t).coeffs()(0) - theta) * 180.0 / kPi;
    }
    reference_mean /= static_cast<double>(eval_times.size());
    const AngleErrors e = angle_errors(best, eval_times, eval_attitudes);
    EXPECT_NEAR(e.mean_deg, reference_mean, 1e-7 * reference_mean) << "order " << order;
    // The rough fit (quaternion coefficients, normalized) is not the optimum.
    EXPECT_GT(angle_errors(rough, eval_times, eval_attitudes).mean_deg, e.mean_deg * (1.0 + 1e-4)) << "order " << order;
  }
}

/// With A = 180° and 6 knots per period consecutive vertices must be more than 180° of rotation
/// apart; the unpenalized rough fit then starts the solver in a poor local minimum, the Greville
/// start (vertices on the trajectory, signs following it) does not.
TEST(ApproximationStudy, TheGrevilleStartWinsWhereTheRoughFitIsAPoorStart) {
  const double T = 5.0;
  const KnotSequence knots = KnotSequence::uniform_count(0.0, T, 30, 9);
  std::vector<double> times, eval_times;
  std::vector<S3> attitudes, eval_attitudes;
  for (int j = 0; j < 500; ++j) {
    times.push_back((j + 0.5) * T / 500);
    attitudes.push_back(sinusoid_attitude(180.0, 1.0, times.back()));
  }
  for (int k = 0; k <= 1500; ++k) {
    eval_times.push_back(k * T / 1500);
    eval_attitudes.push_back(sinusoid_attitude(180.0, 1.0, eval_times.back()));
  }
  const std::vector<S3> start = greville_vertices(knots, times, attitudes);
  ASSERT_EQ(start.size(), 38u);
  // Vertex 10's Greville abscissa is the mean of knots 11 … 18, t = (14.5 − 8) / 6 s.
  EXPECT_EQ(start[10].coeffs(), sinusoid_attitude(180.0, 1.0, times[108]).coeffs());
  EXPECT_NEAR(times[108], 6.5 / 6.0, 0.5 * T / 500);  // the nearest sample
  BestApproximationReport report;
  const AnySpline<S3> best = best_approximation(knots, times, attitudes, &report);
  EXPECT_EQ(report.start, "Greville");
  EXPECT_TRUE(report.converged) << report.message;
  const double best_error = angle_errors(best, eval_times, eval_attitudes).mean_deg;
  EXPECT_LT(best_error, 1e-3);
#ifndef CTOPT_SANITIZED
  // The error of the solve from the rough fit, again (best_approximation compared the two starts'
  // costs, which the report's start "Greville" states; the sanitizer build does not repeat the solve).
  FitOptions plain;
  plain.acceleration_penalty = 0.0;
  const AnySpline<S3> from_rough =
      refine_best_approximation(fit_any_spline<S3>(knots, times, attitudes, plain), times, attitudes);
  EXPECT_LE(best_error, angle_errors(from_rough, eval_times, eval_attitudes).mean_deg);
#endif

  const std::vector<double> backwards{0.5, 0.25};
  const std::vector<S3> two(2);
  expect_invalid([&] { greville_vertices(knots, backwards, two); },
                 "greville_vertices: times[1] = 0.25 is smaller than times[0] = 0.5, expected nondecreasing times");
  expect_invalid([&] { best_approximation(knots, {}, {}); }, "best_approximation: no samples");
}

/// Order 2, h = P/(S/N) small: the best continuous piecewise-linear fit leaves e(t) ≈ ½ θ''(t) h²
/// (s² − s + 1/6) on each segment (s ∈ [0, 1], the Legendre P₂ remainder, orthogonal to every line),
/// so mean |e| ≈ ½ h² · mean|θ''| · ∫₀¹ |s² − s + 1/6| ds = ½ h² · (8π A / P²) · 1/(9√3).
TEST(ApproximationStudy, OrderTwoMatchesTheAsymptoticClosedForm) {
  const ApproximationStudyResults r = run_approximation_study(sinusoid_study({2}, {32, 64}, {10.0}));
  for (std::size_t k = 0; k < 2; ++k) {
    const double h = 1.0 / r.config.s_over_n[k];
    const double predicted = 0.5 * h * h * (8.0 * kPi * 10.0) / (9.0 * std::sqrt(3.0));
    EXPECT_NEAR(r.trajectories[0].cells[0][k].mean_error_deg, predicted, 0.02 * predicted)
        << "S/N = " << r.config.s_over_n[k];
  }
}

/// Section V.C.5: "The approximation accuracy S/N = 360 is clearly better than 1e-4 deg", on the
/// simulated spacecraft trajectory (T = 0.2 h, N = 1, so 2 s knots).
TEST(ApproximationStudy, SpacecraftTrajectoryAtSOverN360IsBelow1e4DegForOrdersFromFour) {
  ApproximationStudyConfig c;
#ifdef CTOPT_SANITIZED
  c.orders = {4};
#else
  c.orders = {4, 5, 6, 7, 8, 9};
#endif
  c.s_over_n = {360};
  c.amplitudes_deg.clear();
  c.spacecraft_durations = {720.0};
  c.threads = 2;  // the results do not depend on it
  const ApproximationStudyResults r = run_approximation_study(c);
  ASSERT_EQ(r.trajectories.size(), 1u);
  EXPECT_EQ(r.trajectories[0].name, "spacecraft T=0.2h");
  EXPECT_EQ(r.trajectories[0].periods, 1.0);
  for (std::size_t o = 0; o < c.orders.size(); ++o) {
    const ApproximationCell& cell = r.trajectories[0].cells[o][0];
    EXPECT_EQ(cell.segments, 360);
    EXPECT_EQ(cell.fit_samples, 3601);    // every 0.2 s: 10 per segment
    EXPECT_EQ(cell.error_samples, 7200);  // halfway between the 10 Hz truth times
    EXPECT_TRUE(cell.converged) << cell.message;
    EXPECT_LT(cell.mean_error_deg, 1e-4) << "order " << c.orders[o];
    EXPECT_GT(cell.mean_error_deg, 0.0);
    RecordProperty("mean_error_deg_order_" + std::to_string(c.orders[o]), std::to_string(cell.mean_error_deg));
  }
}

TEST(ApproximationStudy, ResultsDoNotDependOnTheThreadCountAndTheJsonHasTheLayout) {
#ifdef CTOPT_SANITIZED
  const int second_order = 3;  // the cost of a cell grows with the order; the sanitizer build runs 2 and 3
#else
  const int second_order = 5;
#endif
  ApproximationStudyConfig c = sinusoid_study({2, second_order}, {4, 8}, {10.0, 180.0});
  c.preset = "fig16";
  const ApproximationStudyResults one = run_approximation_study(c);
  c.threads = 2;
  int calls = 0, last_done = -1;
  const ApproximationStudyResults two = run_approximation_study(c, [&](int done, int total, double) {
    ++calls;
    EXPECT_EQ(total, 8);
    EXPECT_EQ(done, last_done + 1);
    last_done = done;
  });
  EXPECT_EQ(calls, 9);
  ASSERT_EQ(one.trajectories.size(), 2u);
  for (std::size_t t = 0; t < 2; ++t)
    for (std::size_t o = 0; o < 2; ++o)
      for (std::size_t k = 0; k < 2; ++k) {
        EXPECT_EQ(one.trajectories[t].cells[o][k].mean_error_deg, two.trajectories[t].cells[o][k].mean_error_deg);
        EXPECT_EQ(one.trajectories[t].cells[o][k].max_error_deg, two.trajectories[t].cells[o][k].max_error_deg);
      }

  const JsonValue j = parse_json(write_json(approximation_study_json(two)), "approximation.json");
  EXPECT_EQ(j.find("kind")->as_string(), "approximation-study");
  EXPECT_EQ(j.find("preset")->as_string(), "fig16");
  EXPECT_EQ(j.find("orders")->as_array().size(), 2u);
  EXPECT_EQ(j.find("orders")->as_array()[1].as_number(), second_order);
  EXPECT_EQ(j.find("s_over_n")->as_array()[1].as_number(), 8.0);
  const auto& trajectories = j.find("trajectories")->as_array();
  ASSERT_EQ(trajectories.size(), 2u);
  EXPECT_EQ(trajectories[1].find("name")->as_string(), "sinusoid A=180deg");
  EXPECT_EQ(trajectories[1].find("segments")->as_array()[1].as_number(), 40.0);
  EXPECT_EQ(trajectories[1].find("fit_samples")->as_array()[1].as_number(), 500.0);  // 100 per period
  EXPECT_EQ(trajectories[1].find("error_samples")->as_array()[1].as_number(), 1501.0);
  EXPECT_TRUE(trajectories[1].find("start")->as_array()[0].as_array()[0].is_string());
  EXPECT_TRUE(trajectories[1].find("iterations")->as_array()[0].as_array()[0].is_number());
  const auto& errors = trajectories[1].find("error_deg")->as_array();
  ASSERT_EQ(errors.size(), 2u);  // per order
  ASSERT_EQ(errors[1].as_array().size(), 2u);  // per S/N
  EXPECT_EQ(errors[1].as_array()[0].as_number(), two.trajectories[1].cells[1][0].mean_error_deg);
  EXPECT_TRUE(trajectories[1].find("converged")->as_array()[0].as_array()[0].is_bool());
  EXPECT_NE(trajectories[1].find("max_error_deg"), nullptr);
  EXPECT_TRUE(trajectories[1].find("rough_error_deg")->as_array()[0].as_array()[0].is_number());
  EXPECT_EQ(j.find("config")->find("sinusoid_periods")->as_number(), 5.0);

  const std::string table = format_approximation_table(two);
  EXPECT_NE(table.find("sinusoid A=180deg (T = 5 s, N = 5)"), std::string::npos) << table;
  EXPECT_NE(table.find("O=" + std::to_string(second_order)), std::string::npos) << table;
  EXPECT_NE(table.find("(preset fig16)"), std::string::npos) << table;
}

TEST(ApproximationStudy, PresetsAreTheFigure16Settings) {
  const ApproximationStudyConfig full = fig16_approximation_config();
  EXPECT_EQ(full.preset.value(), "fig16");
  EXPECT_EQ(full.orders, (std::vector<int>{2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(full.s_over_n.back(), 360.0);
  EXPECT_EQ(full.spacecraft_durations, (std::vector<double>{720.0, 7200.0}));
  EXPECT_NO_THROW(validate_approximation_study(full));
  const ApproximationStudyConfig quick = quick_approximation_config();
  EXPECT_EQ(quick.preset.value(), "fig16-quick");
  EXPECT_EQ(quick.s_over_n.back(), 360.0);
  EXPECT_NO_THROW(validate_approximation_study(quick));
}

TEST(ApproximationStudy, BadConfigurationsAreRejectedWithTheValueAndTheRange) {
  const auto with = [](auto change) {
    ApproximationStudyConfig c = quick_approximation_config();
    change(c);
    return c;
  };
  const auto invalid = [](const ApproximationStudyConfig& c, const std::string& part) {
    expect_invalid([&] { run_approximation_study(c); }, part);
  };
  invalid(with([](auto& c) { c.orders = {2, 1}; }), "orders[1] = 1 is not a supported spline order, expected an order in 2..16");
  invalid(with([](auto& c) { c.orders = {17}; }), "orders[0] = 17 is not a supported spline order");
  invalid(with([](auto& c) { c.orders = {4, 4}; }), "orders[1] = 4 is given twice");
  invalid(with([](auto& c) { c.orders.clear(); }), "no orders given, expected at least one spline order in 2..16");
  invalid(with([](auto& c) { c.s_over_n = {0}; }), "s_over_n[0] = 0 is invalid, expected a finite S/N > 0");
  invalid(with([](auto& c) { c.s_over_n = {4, -2}; }), "s_over_n[1] = -2 is invalid");
  invalid(with([](auto& c) { c.s_over_n = {std::nan("")}; }), "s_over_n[0] = nan is invalid");
  invalid(with([](auto& c) { c.s_over_n.clear(); }), "no S/N values given");
  invalid(with([](auto& c) { c.s_over_n = {0.3}; }),
          "s_over_n[0] = 0.3 gives S = 1.5 segments for 'sinusoid A=10deg' (N = 5 periods), expected S/N values with "
          "S = (S/N) N a whole number");
  invalid(with([](auto& c) {
            c.amplitudes_deg.clear();
            c.s_over_n = {0.2};
          }),
          "s_over_n[0] = 0.2 gives S = 0.2 segments for 'spacecraft T=0.2h' (N = 1 periods)");
  invalid(with([](auto& c) { c.amplitudes_deg = {0}; }), "amplitudes_deg[0] = 0 deg is invalid, expected an angle in (0, 180] deg");
  invalid(with([](auto& c) { c.amplitudes_deg = {10, 200}; }), "amplitudes_deg[1] = 200 deg is invalid");
  invalid(with([](auto& c) { c.sinusoid_period = 0; }), "sinusoid_period = 0 s is invalid");
  invalid(with([](auto& c) { c.sinusoid_periods = 0; }), "sinusoid_periods = 0 is invalid");
  invalid(with([](auto& c) { c.spacecraft_durations = {-1}; }), "spacecraft_durations[0] = -1 s is invalid");
  invalid(with([](auto& c) { c.spacecraft_durations = {1e6}; }), "expected a duration in (0, 86400] s");
  invalid(with([](auto& c) {
            c.amplitudes_deg.clear();
            c.spacecraft_durations.clear();
          }),
          "no trajectories");
  invalid(with([](auto& c) { c.samples_per_segment = 3; }), "samples_per_segment = 3 is invalid, expected an integer in 4..10000");
  invalid(with([](auto& c) { c.threads = 0; }), "threads = 0 is invalid, expected an integer >= 1");
  invalid(with([](auto& c) { c.s_over_n = {1e7}; }), "needs 5e+08 fit samples for 'sinusoid A=10deg'");
}

TEST(ApproximationStudy, FitFunctionsRejectMismatchedSamples) {
  const KnotSequence knots = KnotSequence::uniform_count(0.0, 1.0, 2, 3);
  const AnySpline<S3> s(knots, std::vector<S3>(4));
  const std::vector<double> times{0.0, 0.5};
  const std::vector<S3> one(1);
  expect_invalid([&] { refine_best_approximation(s, times, one); },
                 "refine_best_approximation: 2 times but 1 attitudes, expected one attitude per time");
  expect_invalid([&] { refine_best_approximation(s, {}, {}); }, "refine_best_approximation: no samples");
  const std::vector<double> outside{0.5, 1.5};
  const std::vector<S3> two(2);
  expect_invalid([&] { refine_best_approximation(s, outside, two); },
                 "refine_best_approximation: times[1] = 1.5 is outside the valid range [0, 1]");
  expect_invalid([&] { angle_errors(s, times, one); }, "angle_errors: 2 times but 1 attitudes");
  const AngleErrors e = angle_errors(s, times, two);
  EXPECT_EQ(e.mean_deg, 0.0);
  EXPECT_EQ(e.max_deg, 0.0);
}

}  // namespace
}  // namespace ctopt::spacecraft
