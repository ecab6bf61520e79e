// The approximation study of Section V.C.5 / Fig. 16 (ctopt/experiments/spacecraft/approximation.hpp): its
// configuration, the trajectories and sample grids, the runner, the JSON document and the table.
// The fit itself is in approximation_fit.cc.
#include "ctopt/experiments/spacecraft/approximation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/spacecraft/simulation.hpp"
#include "ctopt/spline/fit.hpp"
#include "ctopt/spline/knot_sequence.hpp"
#include "ctopt/spline/order_dispatch.hpp"
#include "worker_queue.hpp"

namespace ctopt::spacecraft {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMaxDuration = 24.0 * 3600.0;
/// Least fit samples per period of a sinusoid (the grid must resolve the trajectory, not only S).
constexpr int kSinusoidSamplesPerPeriod = 100;
/// Fit-sample spacing of the spacecraft truth at m = 1 (the paper's 10 Hz), s.
constexpr double kSpacecraftFitSpacing = 0.1;
/// The spacecraft fit samples are never farther apart than this, s (the motion is slow: 0.5 deg/s).
constexpr double kSpacecraftCoarsestFitSpacing = 1.0;

[[noreturn]] void reject(const std::string& what, const std::string& expected) {
  throw InvalidArgument("approximation study: " + what + ", expected " + expected);
}

std::string element(const char* field, std::size_t i) { return std::string(field) + "[" + std::to_string(i) + "]"; }

/// "0.2", "2", "10" — hours or degrees in a trajectory name.
std::string short_number(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

/// One trajectory of the study before any fit: name, T, N, and how to sample it.
struct TrajectorySpec {
  bool sinusoid = true;
  double amplitude_deg = 0.0;  // sinusoid
  double duration = 0.0;       // T, s
  double periods = 0.0;        // N
  std::string name;
};

std::vector<TrajectorySpec> trajectory_specs(const ApproximationStudyConfig& c) {
  std::vector<TrajectorySpec> specs;
  for (double a : c.amplitudes_deg)
    specs.push_back({true, a, c.sinusoid_periods * c.sinusoid_period, static_cast<double>(c.sinusoid_periods),
                     "sinusoid A=" + short_number(a) + "deg"});
  for (double T : c.spacecraft_durations)
    specs.push_back({false, 0.0, T, T / kSpacecraftPeriod, "spacecraft T=" + short_number(T / 3600.0) + "h"});
  return specs;
}

/// S = (S/N) · N if it is a whole number ≥ 1 (relative round-off 1e-9 allowed), else nullopt.
std::optional<int> segment_count(double s_over_n, double periods) {
  const double s = s_over_n * periods;
  const double r = std::round(s);
  if (!(r >= 1.0) || r > 1e8 || std::abs(s - r) > 1e-9 * std::max(1.0, r)) return std::nullopt;
  return static_cast<int>(r);
}

/// Time-stamped attitudes.
struct Samples {
  std::vector<double> times;
  std::vector<S3> attitudes;
};

/// The fit and error grids of one trajectory for one S (see the header); the spacecraft grids do
/// not depend on S (they are fixed by the largest S of the study).
struct TrajectoryData {
  TrajectorySpec spec;
  Samples spacecraft_fit, spacecraft_error;  // spacecraft only
};

Samples sinusoid_samples(const TrajectorySpec& spec, double period, int count, bool midpoints) {
  Samples s;
  const double T = spec.duration;
  const int n = midpoints ? count : count + 1;
  s.times.reserve(static_cast<std::size_t>(n));
  s.attitudes.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double t = midpoints ? (k + 0.5) * T / count : (k == count ? T : k * T / count);
    s.times.push_back(t);
    s.attitudes.push_back(sinusoid_attitude(spec.amplitude_deg, period, t));
  }
  return s;
}

/// The simulated spacecraft truth split into the fit (even) and error (odd) samples.
void simulate_spacecraft(const ApproximationStudyConfig& c, int max_segments, TrajectoryData& data) {
  const double T = data.spec.duration;
  const int m = std::max(1, static_cast<int>(std::ceil(kSpacecraftFitSpacing * c.samples_per_segment * max_segments / T -
                                                       1e-9)));
  SimulationConfig sim;
  sim.duration = T;
  sim.truth_period = kSpacecraftFitSpacing / m / 2.0;
  const SimulatedData simulated = simulate(sim, c.spacecraft_seed);
  for (std::size_t k = 0; k < simulated.truth.size(); ++k) {
    Samples& target = k % 2 == 0 ? data.spacecraft_fit : data.spacecraft_error;
    target.times.push_back(simulated.truth[k].t);
    target.attitudes.push_back(simulated.truth[k].attitude);
  }
}

ApproximationCell fit_cell(const ApproximationStudyConfig& c, const TrajectoryData& data, int order, int segments) {
  const TrajectorySpec& spec = data.spec;
  Samples fit_local, error_local;
  const Samples* fit = &fit_local;
  const Samples* error = &data.spacecraft_error;
  if (spec.sinusoid) {
    const int n_fit = std::max(c.samples_per_segment * segments, kSinusoidSamplesPerPeriod * c.sinusoid_periods);
    fit_local = sinusoid_samples(spec, c.sinusoid_period, n_fit, true);
    error_local = sinusoid_samples(spec, c.sinusoid_period, 3 * n_fit, false);
    error = &error_local;
  } else {
    // Every stride-th fit sample: spacing the largest multiple of the truth's that is at most
    // min(1 s, T / (samples_per_segment S)).
    const Samples& all = data.spacecraft_fit;
    const double h = all.times.size() > 1 ? all.times[1] - all.times[0] : 1.0;
    const double wanted = std::min(kSpacecraftCoarsestFitSpacing, spec.duration / (c.samples_per_segment * segments));
    const std::size_t stride = std::max<std::size_t>(1, static_cast<std::size_t>(std::floor(wanted / h + 1e-6)));
    for (std::size_t k = 0; k < all.times.size(); k += stride) {
      fit_local.times.push_back(all.times[k]);
      fit_local.attitudes.push_back(all.attitudes[k]);
    }
  }
  const KnotSequence knots = KnotSequence::uniform_count(0.0, spec.duration, segments, order);
  BestApproximationReport report;
  const AnySpline<S3> best = best_approximation(knots, fit->times, fit->attitudes, &report);
  const AngleErrors e = angle_errors(best, error->times, error->attitudes);
  ApproximationCell cell;
  cell.segments = segments;
  cell.fit_samples = static_cast<int>(fit->times.size());
  cell.error_samples = static_cast<int>(error->times.size());
  cell.mean_error_deg = e.mean_deg;
  cell.max_error_deg = e.max_deg;
  try {
    FitOptions rough_options;
    rough_options.acceleration_penalty = 0.0;
    const AnySpline<S3> rough = fit_any_spline<S3>(knots, fit->times, fit->attitudes, rough_options);
    cell.rough_mean_error_deg = angle_errors(rough, error->times, error->attitudes).mean_deg;
  } catch (const InvalidArgument&) {
    // best_approximation used the other start; there is no rough-fit error to report
  }
  cell.iterations = report.iterations;
  cell.converged = report.converged;
  cell.start = report.start;
  cell.message = report.message;
  return cell;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

JsonValue int_array(const std::vector<int>& xs) {
  JsonValue::Array a;
  for (int x : xs) a.emplace_back(x);
  return JsonValue(std::move(a));
}

template <class F>
JsonValue cell_matrix(const ApproximationTrajectoryResult& t, F value) {
  JsonValue::Array rows;
  for (const auto& row : t.cells) {
    JsonValue::Array r;
    for (const ApproximationCell& cell : row) r.push_back(value(cell));
    rows.emplace_back(std::move(r));
  }
  return JsonValue(std::move(rows));
}

}  // namespace

ApproximationStudyConfig fig16_approximation_config() {
  ApproximationStudyConfig c;
  c.preset = "fig16";
  return c;
}

ApproximationStudyConfig quick_approximation_config() {
  ApproximationStudyConfig c;
  c.preset = "fig16-quick";
  c.s_over_n = {1, 2, 4, 8, 16, 32, 64, 128, 360};
  c.amplitudes_deg = {10, 45, 90};
  c.spacecraft_durations = {720.0};
  return c;
}

S3 sinusoid_attitude(double amplitude_deg, double period, double t) {
  const double theta = amplitude_deg * kPi / 180.0 * std::sin(2.0 * kPi * t / period);
  return S3::exp(0.5 * theta * Eigen::Vector3d(1.0, 1.0, 1.0).normalized());
}

void validate_approximation_study(const ApproximationStudyConfig& c) {
  if (c.orders.empty()) reject("no orders given", "at least one spline order in 2..16");
  for (std::size_t i = 0; i < c.orders.size(); ++i) {
    const int o = c.orders[i];
    if (o < kMinOrder || o > kMaxOrder)
      reject(element("orders", i) + " = " + std::to_string(o) + " is not a supported spline order",
             "an order in " + std::to_string(kMinOrder) + ".." + std::to_string(kMaxOrder));
    if (std::find(c.orders.begin(), c.orders.begin() + static_cast<std::ptrdiff_t>(i), o) !=
        c.orders.begin() + static_cast<std::ptrdiff_t>(i))
      reject(element("orders", i) + " = " + std::to_string(o) + " is given twice", "each order once");
  }
  if (c.s_over_n.empty()) reject("no S/N values given (s_over_n is empty)", "at least one S/N > 0");
  for (std::size_t i = 0; i < c.s_over_n.size(); ++i) {
    const double x = c.s_over_n[i];
    if (!std::isfinite(x) || !(x > 0.0))
      reject(element("s_over_n", i) + " = " + format_double(x) + " is invalid", "a finite S/N > 0");
    if (std::find(c.s_over_n.begin(), c.s_over_n.begin() + static_cast<std::ptrdiff_t>(i), x) !=
        c.s_over_n.begin() + static_cast<std::ptrdiff_t>(i))
      reject(element("s_over_n", i) + " = " + format_double(x) + " is given twice", "each S/N once");
  }
  for (std::size_t i = 0; i < c.amplitudes_deg.size(); ++i) {
    const double a = c.amplitudes_deg[i];
    if (!std::isfinite(a) || !(a > 0.0) || a > 180.0)
      reject(element("amplitudes_deg", i) + " = " + format_double(a) + " deg is invalid", "an angle in (0, 180] deg");
  }
  if (!c.amplitudes_deg.empty()) {
    if (!std::isfinite(c.sinusoid_period) || !(c.sinusoid_period > 0.0))
      reject("sinusoid_period = " + format_double(c.sinusoid_period) + " s is invalid", "a finite period > 0 s");
    if (c.sinusoid_periods < 1 || c.sinusoid_periods > 1000000)
      reject("sinusoid_periods = " + std::to_string(c.sinusoid_periods) + " is invalid",
             "a number of periods in 1..1000000");
  }
  for (std::size_t i = 0; i < c.spacecraft_durations.size(); ++i) {
    const double T = c.spacecraft_durations[i];
    if (!std::isfinite(T) || !(T > 0.0) || T > kMaxDuration)
      reject(element("spacecraft_durations", i) + " = " + format_double(T) + " s is invalid",
             "a duration in (0, 86400] s (at most 24 h)");
  }
  if (c.amplitudes_deg.empty() && c.spacecraft_durations.empty())
    reject("no trajectories (amplitudes_deg and spacecraft_durations are both empty)",
           "at least one sinusoid amplitude or spacecraft duration");
  if (c.samples_per_segment < 4 || c.samples_per_segment > 10000)
    reject("samples_per_segment = " + std::to_string(c.samples_per_segment) + " is invalid", "an integer in 4..10000");
  for (const TrajectorySpec& spec : trajectory_specs(c)) {
    for (std::size_t i = 0; i < c.s_over_n.size(); ++i) {
      const double samples = c.s_over_n[i] * spec.periods * c.samples_per_segment;
      if (samples > 2e7)
        reject(element("s_over_n", i) + " = " + format_double(c.s_over_n[i]) + " needs " + format_double(samples) +
                   " fit samples for '" + spec.name + "'",
               "at most 2e7 (fewer segments or samples_per_segment)");
    }
  }
  if (c.threads < 1) reject("threads = " + std::to_string(c.threads) + " is invalid", "an integer >= 1");
  for (const TrajectorySpec& spec : trajectory_specs(c)) {
    for (std::size_t i = 0; i < c.s_over_n.size(); ++i) {
      if (!segment_count(c.s_over_n[i], spec.periods))
        reject(element("s_over_n", i) + " = " + format_double(c.s_over_n[i]) + " gives S = " +
                   format_double(c.s_over_n[i] * spec.periods) + " segments for '" + spec.name + "' (N = " +
                   format_double(spec.periods) + " periods)",
               "S/N values with S = (S/N) N a whole number in 1..1e8");
    }
  }
}

ApproximationStudyResults run_approximation_study(const ApproximationStudyConfig& config,
                                                  const ApproximationProgress& progress) {
  validate_approximation_study(config);
  const auto start = std::chrono::steady_clock::now();
  const std::vector<TrajectorySpec> specs = trajectory_specs(config);
  const std::size_t n_orders = config.orders.size(), n_ratios = config.s_over_n.size();

  std::vector<TrajectoryData> data(specs.size());
  for (std::size_t t = 0; t < specs.size(); ++t) {
    data[t].spec = specs[t];
    if (specs[t].sinusoid) continue;
    int max_segments = 1;
    for (double x : config.s_over_n) max_segments = std::max(max_segments, *segment_count(x, specs[t].periods));
    simulate_spacecraft(config, max_segments, data[t]);
  }

  ApproximationStudyResults results;
  results.config = config;
  for (const TrajectorySpec& spec : specs) {
    ApproximationTrajectoryResult r;
    r.name = spec.name;
    r.duration = spec.duration;
    r.periods = spec.periods;
    r.cells.assign(n_orders, std::vector<ApproximationCell>(n_ratios));
    results.trajectories.push_back(std::move(r));
  }

  // Cells in a fixed order (largest S first, so the longest fits start early); each result is
  // stored at its own index, so the thread count changes nothing but the wall time.
  struct CellIndex {
    std::size_t trajectory, order, ratio;
  };
  std::vector<CellIndex> cells;
  for (std::size_t t = 0; t < specs.size(); ++t)
    for (std::size_t o = 0; o < n_orders; ++o)
      for (std::size_t k = 0; k < n_ratios; ++k) cells.push_back({t, o, k});
  std::stable_sort(cells.begin(), cells.end(), [&](const CellIndex& a, const CellIndex& b) {
    return config.s_over_n[a.ratio] * specs[a.trajectory].periods > config.s_over_n[b.ratio] * specs[b.trajectory].periods;
  });

  std::mutex mutex;  // guards done and the progress callback
  int done = 0;
  const int total = static_cast<int>(cells.size());
  if (progress) progress(0, total, 0.0);
  detail::run_indexed_tasks(cells.size(), config.threads, [&](std::size_t i) {
    const CellIndex& ci = cells[i];
    const int segments = *segment_count(config.s_over_n[ci.ratio], specs[ci.trajectory].periods);
    results.trajectories[ci.trajectory].cells[ci.order][ci.ratio] =
        fit_cell(config, data[ci.trajectory], config.orders[ci.order], segments);
    const std::lock_guard lock(mutex);
    ++done;
    if (progress) progress(done, total, seconds_since(start));
  });
  results.wall_seconds = seconds_since(start);
  return results;
}

JsonValue approximation_study_json(const ApproximationStudyResults& results) {
  const ApproximationStudyConfig& c = results.config;
  JsonValue::Array trajectories;
  for (const ApproximationTrajectoryResult& t : results.trajectories) {
    std::vector<int> segments, fit_samples, error_samples;
    if (!t.cells.empty()) {
      for (const ApproximationCell& cell : t.cells.front()) {
        segments.push_back(cell.segments);
        fit_samples.push_back(cell.fit_samples);
        error_samples.push_back(cell.error_samples);
      }
    }
    trajectories.emplace_back(JsonValue::Object{
        {"name", t.name},
        {"duration_s", t.duration},
        {"periods", t.periods},
        {"segments", int_array(segments)},
        {"fit_samples", int_array(fit_samples)},
        {"error_samples", int_array(error_samples)},
        {"error_deg", cell_matrix(t, [](const ApproximationCell& x) { return JsonValue(x.mean_error_deg); })},
        {"max_error_deg", cell_matrix(t, [](const ApproximationCell& x) { return JsonValue(x.max_error_deg); })},
        {"rough_error_deg", cell_matrix(t, [](const ApproximationCell& x) {
           return x.rough_mean_error_deg ? JsonValue(*x.rough_mean_error_deg) : JsonValue();
         })},
        {"converged", cell_matrix(t, [](const ApproximationCell& x) { return JsonValue(x.converged); })},
        {"start", cell_matrix(t, [](const ApproximationCell& x) { return JsonValue(x.start); })},
        {"iterations", cell_matrix(t, [](const ApproximationCell& x) { return JsonValue(x.iterations); })},
    });
  }
  return JsonValue(JsonValue::Object{
      {"kind", "approximation-study"},
      {"preset", c.preset ? JsonValue(*c.preset) : JsonValue()},
      {"error", "mean angle between spline and trajectory over the error grid, deg"},
      {"orders", int_array(c.orders)},
      {"s_over_n", JsonValue::number_array(c.s_over_n)},
      {"trajectories", JsonValue(std::move(trajectories))},
      {"config", JsonValue(JsonValue::Object{
                     {"amplitudes_deg", JsonValue::number_array(c.amplitudes_deg)},
                     {"sinusoid_period_s", c.sinusoid_period},
                     {"sinusoid_periods", c.sinusoid_periods},
                     {"spacecraft_durations_s", JsonValue::number_array(c.spacecraft_durations)},
                     {"spacecraft_seed", static_cast<double>(c.spacecraft_seed)},
                     {"samples_per_segment", c.samples_per_segment},
                     {"threads", c.threads},
                 })},
  });
}

void save_approximation_study_json(const std::string& path, const ApproximationStudyResults& results) {
  save_json_file(path, approximation_study_json(results));
}

std::string format_approximation_table(const ApproximationStudyResults& results) {
  const ApproximationStudyConfig& c = results.config;
  std::ostringstream out;
  out << "approximation error: mean angle between the best-fit spline and the trajectory, deg";
  if (c.preset) out << " (preset " << *c.preset << ")";
  out << "\n";
  bool any_unconverged = false;
  for (const ApproximationTrajectoryResult& t : results.trajectories) {
    out << "\n" << t.name << " (T = " << short_number(t.duration) << " s, N = " << short_number(t.periods) << ")\n";
    std::vector<std::vector<std::string>> rows;
    std::vector<std::string> header{"S/N", "S"};
    for (int o : c.orders) header.push_back("O=" + std::to_string(o));
    rows.push_back(std::move(header));
    for (std::size_t k = 0; k < c.s_over_n.size(); ++k) {
      std::vector<std::string> row{short_number(c.s_over_n[k]),
                                   t.cells.empty() ? "" : std::to_string(t.cells.front()[k].segments)};
      for (std::size_t o = 0; o < c.orders.size(); ++o) {
        const ApproximationCell& cell = t.cells[o][k];
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.2e%s", cell.mean_error_deg, cell.converged ? "" : "*");
        any_unconverged = any_unconverged || !cell.converged;
        row.emplace_back(buffer);
      }
      rows.push_back(std::move(row));
    }
    std::vector<std::size_t> width(rows.front().size(), 0);
    for (const auto& row : rows)
      for (std::size_t j = 0; j < row.size(); ++j) width[j] = std::max(width[j], row[j].size());
    for (const auto& row : rows) {
      std::string line;
      for (std::size_t j = 0; j < row.size(); ++j)
        line += std::string(width[j] - row[j].size(), ' ') + row[j] + (j + 1 < row.size() ? "  " : "");
      out << line << "\n";
    }
  }
  if (any_unconverged) out << "\n* the solve did not converge (the error is that of the last iterate)\n";
  return out.str();
}

}  // namespace ctopt::spacecraft
