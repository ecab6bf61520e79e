/// \file
/// ctopt/experiments/spacecraft/approximation.hpp — the pure approximation study of the seed paper's
/// Section V.C.5 (Fig. 16): how well can an evenly spaced unit-quaternion B-spline of order O with S
/// segments represent a known attitude trajectory at all, with no estimation involved?
///
///     ApproximationStudyConfig config = fig16_approximation_config();   // or quick_approximation_config()
///     config.threads = 2;
///     const ApproximationStudyResults r = run_approximation_study(config);
///     std::cout << format_approximation_table(r);
///     save_approximation_study_json("fig16.json", r);                   // `ctopt attitude plot` draws it
///
/// Segments. The paper counts "valid segments S := I − 2O + 1" for I knots; that is exactly
/// KnotSequence::num_segments() (the knot intervals of the valid range [t_O, t_{I−O+1}], see
/// ctopt/spline/knot_sequence.hpp). Every fit uses KnotSequence::uniform_count(0, T, S, O): S equal
/// knot intervals of length T/S whose valid range is exactly [0, T], with K = S + O − 1 control
/// vertices. The abscissa of Fig. 16 is S/N with N the number of periods of the trajectory, so
/// S = (S/N) · N must be a whole number ≥ 1 for every trajectory.
///
/// Trajectories (in this order in the results):
///   1. sinusoid, one per amplitude A in config.amplitudes_deg: a rotation by the angle
///      θ(t) = A sin(2π t / P) about the fixed axis n = (1, 1, 1)/√3, i.e. q(t) = exp(½ θ(t) n) in
///      the half-angle S3 exp, with period P = config.sinusoid_period (1 s) over N =
///      config.sinusoid_periods (5) periods, T = N P = 5 s. Fig. 16's caption says A ∈ {10, 45, 90}
///      deg, the text of Section V.C.5 says {10, 90, 180}; the preset uses the caption's three and adds
///      the text's 180. Names "sinusoid A=10deg".
///   2. spacecraft, one per duration T in config.spacecraft_durations: the true attitude of
///      simulate(config, config.spacecraft_seed) (ctopt/spacecraft/simulation.hpp) with the
///      simulator's defaults (the `default` experiment: no thruster, process noise on) and that
///      duration. N := T / 720 s, chosen so that S/N = 360 is the 2 s knot spacing of the estimation
///      experiments at T = 0.2 h ("S/N ≥ 360 (≃ 2 s knot spacing)", Section V.C.5); T = 0.2 h gives
///      N = 1, T = 2 h gives N = 10. Names "spacecraft T=0.2h".
///
/// The fit: the best approximation in the least-squares sense on the rotation angle,
///
///     minimize over the K control vertices   ½ Σ_j |2 log(q(t_j) q̄_j⁻¹)|²          (rad²)
///
/// with q̄_j the trajectory at the fit times t_j and 2 log(q q̄⁻¹) the rotation vector of the error
/// (its norm is the angle between q(t_j) and q̄_j), no acceleration penalty, no weights, minimized
/// with ctopt::solve (Levenberg–Marquardt with identity damping, at most 200 iterations, residuals
/// written as expressions). Because q and −q are one rotation, each q̄_j takes the sign with
/// (q(t_j) q̄_j⁻¹).w ≥ 0 at the starting point; if a sign no longer matches after the solve the
/// residuals are rebuilt and solved again (at most 3 rounds). The problem is not convex: when the
/// knots do not resolve the motion (S/N ≲ 3 for the sinusoids) the unpenalized linear fit has
/// control points that alternate by more than 180°, and a quaternion spline cannot even represent
/// consecutive vertices more than 360° of rotation apart (log(g_{k−1}⁻¹ g_k) has |φ| < π). So every
/// cell is solved from two starts and the lower cost wins (best_approximation):
///   1. the rough fit of Section III.G (fit_any_spline, ctopt/spline/fit.hpp) with acceleration
///      penalty 0: a plain linear least-squares fit of the sign-associated quaternion coefficients,
///      the control points then normalized;
///   2. Schoenberg's variation-diminishing start (greville_vertices): vertex j = the trajectory at
///      the Greville abscissa of its basis function.
/// In the resolved regime both reach the same optimum (the test checks it against the exact 1-D
/// least-squares fit of the angle, to which a rotation about a fixed axis reduces).
///
/// Sample grids (fit and error grids never share a time):
///
///     sinusoid:   n_fit = max(config.samples_per_segment · S, 100 N) fit times at the cell midpoints
///                 t_j = (j + ½) T / n_fit; the error on the 3 n_fit + 1 times t_k = k T / (3 n_fit),
///                 k = 0 … 3 n_fit (ends included; 2k = 3(2j + 1) has no solution, so no fit time).
///     spacecraft: the truth is simulated every h/2 with h = 0.1 s / m, m ≥ 1 the smallest integer
///                 with T / (h S_max) ≥ config.samples_per_segment for the largest S of the study (m = 1,
///                 the paper's 10 Hz truth, for the default S/N up to 360). The error grid is every
///                 sample halfway between (odd indices, t = (k + ½) h: 7200 times at T = 0.2 h); the fit
///                 uses the samples at t = k h (even indices) thinned to the spacing that is the largest
///                 multiple of h not above min(1 s, T / (samples_per_segment S)) (0.2 s, 3601 samples,
///                 at S/N = 360 and T = 0.2 h; the motion of about 0.5 deg/s is resolved even at 1 s).
///                 Halving the truth period does not change the simulated trajectory (the integration
///                 steps of at most 0.01 s and their noise draws are the same).
///
/// Error: the mean over the error grid of the angle between the fitted spline and the trajectory,
/// degrees (the same measure as MADE, Eq. 64, over the whole interval); the maximum, and the mean of
/// the rough fit of Section III.G alone (start 1, unrefined), are kept too.
///
/// Cells (trajectory, order, S/N) are independent; they run on config.threads std::threads with
/// single-threaded solves, and every result depends only on its cell, so the results are identical
/// for any thread count.
///
/// Errors: ctopt::InvalidArgument "approximation study: <field>[<i>] = <value> ..., expected ..."
/// (validate_approximation_study) for an empty orders or s_over_n list, no trajectory, an order
/// outside 2 … 16 or given twice, an S/N that is not finite and > 0 or given twice, an S/N giving a
/// non-integer S for some trajectory, an amplitude outside (0, 180] deg, a period that is not finite
/// and > 0, periods < 1, a spacecraft duration that is not finite or outside (0, 24] h,
/// samples_per_segment < 4, threads < 1; refine_best_approximation for mismatched or empty samples.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "ctopt/core/json.hpp"
#include "ctopt/lie/s3.hpp"
#include "ctopt/spline/any_spline.hpp"

namespace ctopt::spacecraft {

/// Everything that defines an approximation study (see header).
struct ApproximationStudyConfig {
  /// Informational: the preset this configuration started from ("fig16"), nullopt if none.
  std::optional<std::string> preset;
  /// Spline orders O, each 2 … 16 (Fig. 16: 2 … 9).
  std::vector<int> orders{2, 3, 4, 5, 6, 7, 8, 9};
  /// The abscissa S/N, each > 0 with (S/N) · N a whole number for every trajectory.
  std::vector<double> s_over_n{1, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64, 96, 128, 192, 256, 360};
  /// Sinusoid amplitudes A, deg, each in (0, 180]; one sinusoid trajectory per amplitude.
  std::vector<double> amplitudes_deg{10, 45, 90, 180};
  double sinusoid_period = 1.0;  ///< P, s
  int sinusoid_periods = 5;      ///< N of the sinusoids (T = N P)
  /// Durations T of the simulated spacecraft trajectories, s, each in (0, 24 h]; N = T / 720 s.
  std::vector<double> spacecraft_durations{720.0, 7200.0};
  std::uint64_t spacecraft_seed = 0;  ///< seed of simulate()
  int samples_per_segment = 10;       ///< least number of fit samples per segment (≥ 4)
  int threads = 1;                    ///< cells run in parallel on this many threads (≥ 1)
};

/// The seconds of spacecraft trajectory per "period" N: N = T / kSpacecraftPeriod (see header).
inline constexpr double kSpacecraftPeriod = 720.0;

/// The Fig. 16 preset ("fig16"): the defaults above, orders 2 … 9, S/N from 1 to 360, A ∈ {10, 45,
/// 90, 180} deg, spacecraft T ∈ {0.2, 2} h, seed 0.
ApproximationStudyConfig fig16_approximation_config();

/// A quick version of fig16 (preset "fig16-quick", seconds instead of minutes): S/N ∈ {1, 2, 4, 8, 16, 32, 64, 128,
/// 360}, A ∈ {10, 45, 90} deg, spacecraft T = 0.2 h only.
ApproximationStudyConfig quick_approximation_config();

/// Throws ctopt::InvalidArgument naming the field, the value and the valid range for a bad
/// configuration (see header).
void validate_approximation_study(const ApproximationStudyConfig& config);

/// One fit: an order and an S/N on one trajectory.
struct ApproximationCell {
  int segments = 0;                   ///< S = (S/N) · N
  int fit_samples = 0;                ///< samples the fit used
  int error_samples = 0;              ///< times of the error grid
  double mean_error_deg = 0.0;        ///< mean angle over the error grid, deg (the result)
  double max_error_deg = 0.0;         ///< largest angle over the error grid, deg
  /// Mean angle of the rough fit (start 1, unrefined), deg; nullopt if it could not be built.
  std::optional<double> rough_mean_error_deg;
  int iterations = 0;                 ///< solver iterations, both starts, all rounds
  bool converged = false;             ///< every solve of the winning start converged
  std::string start;                  ///< the start that won: "rough fit" or "Greville"
  std::string message;                ///< the last solve's brief report
};

/// The cells of one trajectory.
struct ApproximationTrajectoryResult {
  std::string name;        ///< "sinusoid A=10deg", "spacecraft T=0.2h"
  double duration = 0.0;   ///< T, s
  double periods = 0.0;    ///< N
  /// cells[o][k] for config.orders[o] and config.s_over_n[k].
  std::vector<std::vector<ApproximationCell>> cells;
};

/// The outcome of run_approximation_study.
struct ApproximationStudyResults {
  ApproximationStudyConfig config;                          ///< what was run
  std::vector<ApproximationTrajectoryResult> trajectories;  ///< sinusoids, then spacecraft
  double wall_seconds = 0.0;                                ///< wall time of the study, s
};

/// Progress of a running study: cells done of total, wall time so far (s).
using ApproximationProgress = std::function<void(int done, int total, double elapsed_seconds)>;

/// Runs the study (see header): validates, builds the trajectories, fits every cell. `progress`
/// (optional) is called once at the start and after every finished cell, never concurrently.
/// Throws ctopt::InvalidArgument for a bad configuration.
ApproximationStudyResults run_approximation_study(const ApproximationStudyConfig& config,
                                                  const ApproximationProgress& progress = {});

/// The trajectory of a sinusoid: the rotation by A sin(2π t / P) about (1, 1, 1)/√3 (see header).
S3 sinusoid_attitude(double amplitude_deg, double period, double t);

/// What refine_best_approximation or best_approximation did.
struct BestApproximationReport {
  int iterations = 0;       ///< solver iterations, all rounds (both starts for best_approximation)
  int rounds = 0;           ///< solves (1 per start unless a quaternion sign changed)
  bool converged = false;   ///< every solve of the chosen start converged
  double final_cost = 0.0;  ///< ½ Σ_j |2 log(q(t_j) q̄_j⁻¹)|² at the result, rad²
  std::string start;        ///< best_approximation: the start that won, "rough fit" or "Greville"
  std::string message;      ///< the last solve's brief report
};

/// The best approximation (see header) of the samples on `knots`: refine_best_approximation from
/// both starting points — the rough fit (fit_any_spline, penalty 0) and greville_vertices — and
/// the result with the lower cost. A start that cannot be built (a fitted control point that cannot
/// be normalized, two consecutive vertices exactly 360° apart) or whose residuals are undefined is
/// skipped; throws the rough fit's ctopt::InvalidArgument if neither start can be built.
AnySpline<S3> best_approximation(const KnotSequence& knots, std::span<const double> times,
                                 std::span<const S3> attitudes, BestApproximationReport* report = nullptr);

/// Schoenberg's variation-diminishing start: control vertex j is the sample nearest in time to the
/// Greville abscissa ξ_j = (t_{j+1} + … + t_{j+O−1}) / (O − 1) (0-based knots, clamped to the
/// samples), with the sign the sign association of all samples (associate_quaternion_signs,
/// Section III.K) gives it, so that the vertices follow the trajectory continuously. Throws
/// ctopt::InvalidArgument for mismatched, empty or decreasing samples.
std::vector<S3> greville_vertices(const KnotSequence& knots, std::span<const double> times,
                                  std::span<const S3> attitudes);

/// The least-squares best approximation (see header) of the samples (times[j], attitudes[j]) by a
/// spline with the knots and order of `initial`, starting from `initial`'s control vertices.
/// Throws ctopt::InvalidArgument if the sizes differ, there are no samples, or a time is outside
/// the spline's valid range.
AnySpline<S3> refine_best_approximation(const AnySpline<S3>& initial, std::span<const double> times,
                                        std::span<const S3> attitudes, BestApproximationReport* report = nullptr);

/// Mean and maximum angle between a spline and attitude samples.
struct AngleErrors {
  double mean_deg = 0.0;  ///< mean angle over the samples, deg
  double max_deg = 0.0;   ///< largest angle over the samples, deg
};

/// The angles between spline.value(times[k]) and attitudes[k], deg (invariant under q → −q).
/// Throws ctopt::InvalidArgument if the sizes differ or there are no samples.
AngleErrors angle_errors(const AnySpline<S3>& spline, std::span<const double> times, std::span<const S3> attitudes);

/// The results as JSON:
///   {"kind": "approximation-study", "preset": "fig16" | null,
///    "error": "mean angle between spline and trajectory over the error grid, deg",
///    "orders": [2, …], "s_over_n": [1, …],
///    "trajectories": [{"name": "sinusoid A=10deg", "duration_s": 5, "periods": 5,
///                      "segments": [S per S/N], "fit_samples": [per S/N],
///                      "error_samples": [per S/N],
///                      "error_deg": [[per S/N] per order], "max_error_deg": [[…]],
///                      "rough_error_deg": [[… or null]], "converged": [[…]], "start": [[…]],
///                      "iterations": [[…]]}, …],
///    "config": {"amplitudes_deg", "sinusoid_period_s", "sinusoid_periods",
///               "spacecraft_durations_s", "spacecraft_seed", "samples_per_segment", "threads"}}
JsonValue approximation_study_json(const ApproximationStudyResults& results);

/// Writes approximation_study_json, pretty-printed, to `path`; throws ctopt::InvalidArgument naming
/// the path if it cannot be written.
void save_approximation_study_json(const std::string& path, const ApproximationStudyResults& results);

/// One table per trajectory for a terminal: a row per S/N (with S), a column per order, the mean
/// error in deg ("%.2e"); cells whose solve did not converge are marked with '*'.
std::string format_approximation_table(const ApproximationStudyResults& results);

}  // namespace ctopt::spacecraft
