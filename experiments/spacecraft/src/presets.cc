// The preset registry (ctopt/experiments/spacecraft/presets.hpp): the paper's default configuration, three
// sensor variants of it, one preset per figure of Section V, and the approximation studies of
// Fig. 16, each entry with its kind.
#include "ctopt/experiments/spacecraft/presets.hpp"

#include <algorithm>
#include <numeric>

#include "ctopt/core/error.hpp"
#include "ctopt/core/json.hpp"
#include "ctopt/experiments/spacecraft/sweep.hpp"
#include "ctopt/spacecraft/metric.hpp"

namespace ctopt::spacecraft {

namespace {

const SensorSet kAll{true, true, true};
const SensorSet kGyroTam{true, false, true};
const SensorSet kSunTam{false, true, true};
const SensorSet kTam{false, false, true};

/// The estimators of the gyro-based figures (3-7) and of the default configuration.
const std::vector<std::string> kGyroEstimators{"spl2", "spl4", "spl6", "splVan", "MEKF"};
/// The estimators of the dynamics-model figures (8-11): no linear splines (Section V.B).
const std::vector<std::string> kDynamicsEstimators{"spl4", "spl6", "spl9", "MEKF"};

ExperimentPreset make_preset(std::string name, std::string caption, SensorSet sensors,
                             std::vector<std::string> estimators) {
  ExperimentPreset p{std::move(name), std::move(caption), ExperimentConfig{}, SeriesHook()};
  p.config.preset = p.name;
  p.config.sensors = sensors;
  p.config.estimators = std::move(estimators);
  return p;
}

ExperimentPreset sweep_preset(std::string name, std::string caption, SensorSet sensors,
                              std::vector<std::string> estimators, SweepParameter parameter,
                              std::vector<double> values, bool log_scale = false) {
  ExperimentPreset p = make_preset(std::move(name), std::move(caption), sensors, std::move(estimators));
  p.config.sweep = Sweep{parameter, std::move(values), log_scale};
  return p;
}

// The sweep values (the paper plots curves; where it gives no values we chose these).
const std::vector<double> kDurations{0.1, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0};         // h, Fig. 3: T in ]0, 2] h
const std::vector<double> kPriorErrors{0, 30, 60, 90, 120, 150, 180};               // deg
const std::vector<double> kNoiseFactors{1, 2, 5, 10, 20, 50, 100};                  // F in [1, 100]
const std::vector<double> kThrusterFactors{0, 0.1, 0.25, 0.5, 0.75, 1.0};           // 0 ... 100 %
const std::vector<double> kSensorPeriods{1, 2, 4, 8, 16, 32};                        // s
/// Fig. 15: from well below to well above the sensor period (1 s), on a log scale.
const std::vector<double> kLogKnotSpacings{0.25, 0.5, 1, 2, 4, 8, 16, 32};           // s

/// Fig. 12: 720 s / N for N = 115 ... 8 segments ("N = ceil(720 s / Δt) ranging from 115 to 8").
std::vector<double> fig12_knot_spacings() {
  std::vector<double> spacings;
  for (int segments : {115, 90, 72, 60, 48, 40, 30, 24, 20, 16, 12, 10, 9, 8}) spacings.push_back(720.0 / segments);
  return spacings;
}

/// Fig. 12: orders 2 ... 13 (a readable subset). The dynamics form starts at order 3: a linear
/// spline's angular acceleration is zero inside a segment and undefined at the knots (Sec. V.B).
const std::vector<std::string> kFig12Gyro{"spl2", "spl3", "spl4", "spl5", "spl6", "spl8", "spl10", "spl12", "spl13"};
const std::vector<std::string> kFig12Dynamics{"spl3", "spl4", "spl5", "spl6", "spl8", "spl10", "spl12", "spl13"};
const std::vector<std::string> kFig15{"spl4", "spl6", "spl9"};
/// Fig. 13: time per iteration per order; Fig. 14: convergence per order (the paper mentions 10).
const std::vector<std::string> kFig13{"spl4", "spl6", "spl9", "spl13"};
const std::vector<std::string> kFig14Gyro{"spl2", "spl4", "spl6", "spl8", "spl10"};
const std::vector<std::string> kFig14Dynamics{"spl4", "spl6", "spl8", "spl10"};

/// Fig. 7, 11: 64 readings per sensor, T = 64 × period, MADE(T / 8).
ExperimentPreset period_preset(std::string name, std::string caption, SensorSet sensors,
                               std::vector<std::string> estimators) {
  ExperimentPreset p = sweep_preset(std::move(name), std::move(caption), sensors, std::move(estimators),
                                    SweepParameter::kSensorPeriod, kSensorPeriods, true);
  p.config.readings_per_sensor = 64;
  p.config.made_window_fraction = 0.125;
  return p;
}

/// Fig. 12, 15: MADE(T), with the acceleration penalty `accel_penalty` of the rough fit (see
/// presets.hpp for why fig12 uses 1e6).
ExperimentPreset knot_preset(std::string name, std::string caption, SensorSet sensors,
                             std::vector<std::string> estimators, std::vector<double> spacings, bool log_scale,
                             double accel_penalty) {
  ExperimentPreset p = sweep_preset(std::move(name), std::move(caption), sensors, std::move(estimators),
                                    SweepParameter::kKnotSpacing, std::move(spacings), log_scale);
  p.config.made_window_fraction = 1.0;
  p.config.accel_penalty = accel_penalty;
  return p;
}

/// Fig. 13's series: "seconds_per_iteration", the mean wall time of the final solve's iterations
/// (null for an estimator without iterations, e.g. the MEKF).
SeedSeries time_per_iteration(const SimulatedData&, std::string_view, const EstimateResult& r) {
  if (r.iteration_seconds.empty()) return {{"seconds_per_iteration", JsonValue()}};
  const double sum = std::accumulate(r.iteration_seconds.begin(), r.iteration_seconds.end(), 0.0);
  return {{"seconds_per_iteration", JsonValue(sum / static_cast<double>(r.iteration_seconds.size()))}};
}

/// Fig. 14's series: "made_per_iteration_deg", MADE(T) of the estimate after every iteration of the
/// final solve (index 0 = the initialization), from EstimateResult::iterates (record_iterates).
SeedSeries made_per_iteration(const SimulatedData& data, std::string_view, const EstimateResult& r) {
  const double T = data.readings.duration;
  std::vector<double> made_deg;
  made_deg.reserve(r.iterates.size());
  for (const auto& estimate : r.iterates) made_deg.push_back(made(data.truth, *estimate, T, T));
  return {{"made_per_iteration_deg", JsonValue::number_array(made_deg)}};
}

/// Fig. 14: no sweep; the batch estimators start from the prior mean (constant, 120° off) and
/// report MADE(T) after every iteration.
ExperimentPreset convergence_preset(std::string name, std::string caption, SensorSet sensors,
                                    std::vector<std::string> estimators) {
  ExperimentPreset p = make_preset(std::move(name), std::move(caption), sensors, std::move(estimators));
  p.config.initial_guess = InitialGuess::kConstantAtPrior;
  p.config.record_iterates = true;
  p.config.made_window_fraction = 1.0;
  p.series = made_per_iteration;
  return p;
}

std::vector<ExperimentPreset> build_presets() {
  std::vector<ExperimentPreset> presets;
  presets.push_back(make_preset(
      "default",
      "the paper's default configuration (Sec. IV.E): gyro + sun + TAM at 1 s, T = 0.2 h, prior "
      "120 deg off, bias 0, spl2/spl4/spl6/splVan/MEKF, MADE(100 s), 100 seeds",
      kAll, kGyroEstimators));
  presets.push_back(make_preset("gyro-tam", "default with gyro + TAM only (the sensors of Fig. 3 and 4)", kGyroTam,
                                kGyroEstimators));
  presets.push_back(make_preset("sun-tam",
                                "default with sun + TAM, i.e. the dynamics model (the sensors of Fig. 9-12), "
                                "spl4/spl6/spl9/MEKF",
                                kSunTam, kDynamicsEstimators));
  presets.push_back(make_preset("tam", "default with the TAM only, the dynamics model (Fig. 8), spl4/spl6/spl9/MEKF",
                                kTam, kDynamicsEstimators));

  ExperimentPreset fig3 = sweep_preset(
      "fig3",
      "Fig. 3: MADE(100 s) over the observation time T = 0.1 ... 2 h, initial gyro bias 1000 deg/h; "
      "gyro + TAM; spl2/spl4/spl6/splVan/MEKF",
      kGyroTam, kGyroEstimators, SweepParameter::kDuration, kDurations);
  fig3.config.initial_bias_deg_per_h = 1000.0;
  presets.push_back(std::move(fig3));
  presets.push_back(sweep_preset("fig4",
                                 "Fig. 4: MADE(100 s) over the prior error 0 ... 180 deg; T = 0.2 h; gyro + TAM; "
                                 "spl2/spl4/spl6/splVan/MEKF",
                                 kGyroTam, kGyroEstimators, SweepParameter::kPriorError, kPriorErrors));
  presets.push_back(sweep_preset("fig5",
                                 "Fig. 5: MADE(100 s) over the noise factor F = 1 ... 100 (log scale); T = 0.2 h; "
                                 "gyro + sun + TAM; spl2/spl4/spl6/splVan/MEKF",
                                 kAll, kGyroEstimators, SweepParameter::kNoiseFactor, kNoiseFactors, true));
  presets.push_back(sweep_preset("fig6",
                                 "Fig. 6: MADE(100 s) over the thruster power factor 0 ... 100 %; T = 0.2 h; "
                                 "gyro + sun + TAM; spl2/spl4/spl6/splVan/MEKF",
                                 kAll, kGyroEstimators, SweepParameter::kThrusterFactor, kThrusterFactors));
  presets.push_back(period_preset("fig7",
                                  "Fig. 7: MADE(T/8) over the sensor period 1 ... 32 s (log scale), T = 64 readings "
                                  "x period; gyro + sun + TAM; spl2/spl4/spl6/splVan/MEKF",
                                  kAll, kGyroEstimators));
  presets.push_back(sweep_preset("fig8",
                                 "Fig. 8: MADE(100 s) over the prior error 0 ... 180 deg; T = 0.2 h; TAM only "
                                 "(dynamics model); spl4/spl6/spl9/MEKF",
                                 kTam, kDynamicsEstimators, SweepParameter::kPriorError, kPriorErrors));
  presets.push_back(sweep_preset("fig9",
                                 "Fig. 9: MADE(100 s) over the noise factor F = 1 ... 100 (log scale); T = 0.2 h; "
                                 "sun + TAM (dynamics model); spl4/spl6/spl9/MEKF",
                                 kSunTam, kDynamicsEstimators, SweepParameter::kNoiseFactor, kNoiseFactors, true));
  presets.push_back(sweep_preset("fig10",
                                 "Fig. 10: MADE(100 s) over the thruster power factor 0 ... 100 %; T = 0.2 h; "
                                 "sun + TAM (dynamics model); spl4/spl6/spl9/MEKF",
                                 kSunTam, kDynamicsEstimators, SweepParameter::kThrusterFactor, kThrusterFactors));
  presets.push_back(period_preset("fig11",
                                  "Fig. 11: MADE(T/8) over the sensor period 1 ... 32 s (log scale), T = 64 "
                                  "readings x period; sun + TAM (dynamics model); spl4/spl6/spl9/MEKF",
                                  kSunTam, kDynamicsEstimators));
  presets.push_back(knot_preset("fig12",
                                "Fig. 12: MADE(T) over the knot spacing 6.26 ... 90 s (N = 115 ... 8 segments of "
                                "T = 0.2 h); sun + TAM (dynamics model); spl3 ... spl13; acceleration penalty 1e6",
                                kSunTam, kFig12Dynamics, fig12_knot_spacings(), false, 1e6));
  presets.push_back(knot_preset("fig12-gyro",
                                "Fig. 12, gyro-based form (Sec. V.C.1): MADE(T) over the knot spacing 6.26 ... 90 s; "
                                "gyro + sun + TAM; spl2 ... spl13",
                                kAll, kFig12Gyro, fig12_knot_spacings(), false, 1e4));
  presets.push_back(knot_preset("fig15",
                                "Fig. 15: MADE(T) over the knot spacing 0.25 ... 32 s (log scale; sensor period "
                                "1 s); sun + TAM (dynamics model); spl4/spl6/spl9",
                                kSunTam, kFig15, kLogKnotSpacings, true, 1e4));
  presets.push_back(knot_preset("fig15-gyro",
                                "Fig. 15, gyro-based form (Sec. V.C.4: unstable for knot spacings near and below "
                                "the sensor period): MADE(T) over the knot spacing 0.25 ... 32 s (log scale); "
                                "gyro + sun + TAM; spl4/spl6/spl9",
                                kAll, kFig15, kLogKnotSpacings, true, 1e4));

  ExperimentPreset fig13 = knot_preset(
      "fig13",
      "Fig. 13: time per solver iteration over the knot spacing 6.26 ... 90 s per order (T = 0.2 h, 720 "
      "readings per sensor); sun + TAM (dynamics model); spl4/spl6/spl9/spl13; run with --threads 1",
      kSunTam, kFig13, fig12_knot_spacings(), false, 1e6);
  fig13.series = time_per_iteration;
  presets.push_back(std::move(fig13));

  presets.push_back(convergence_preset(
      "fig14",
      "Fig. 14: MADE(T) after every solver iteration from a constant initialization at the prior, 120 deg off; "
      "T = 0.2 h; gyro + TAM; spl2/spl4/spl6/spl8/spl10",
      kGyroTam, kFig14Gyro));
  presets.push_back(convergence_preset(
      "fig14-dynamics",
      "Fig. 14, dynamics-model form: MADE(T) after every solver iteration from a constant initialization at the "
      "prior, 120 deg off; T = 0.2 h; TAM only; spl4/spl6/spl8/spl10",
      kTam, kFig14Dynamics));

  // Fig. 3 with a bias prior that admits the simulated bias (docs/RESULTS.md: with the paper's
  // P_b = (0.2 deg/h)² the 1000 deg/h bias is 5000 σ off the prior).
  ExperimentPreset fig3w = sweep_preset(
      "fig3-bias-prior",
      "Fig. 3 with the bias prior widened to 1000 deg/h (the paper's 0.2 deg/h puts the simulated 1000 deg/h "
      "bias 5000 sigma off): MADE(100 s) over T = 0.1 ... 2 h; gyro + TAM; spl2/spl4/spl6/splVan/MEKF",
      kGyroTam, kGyroEstimators, SweepParameter::kDuration, kDurations);
  fig3w.config.initial_bias_deg_per_h = 1000.0;
  fig3w.config.prior_bias_sigma_deg_per_h = 1000.0;
  presets.push_back(std::move(fig3w));

  // Beyond the paper (issue 24): the convergence over T that Sec. V.B skips for the dynamics model
  // "because we do not have an initialization method reliable enough"; the batch estimators start
  // from the initial-state search (ctopt/spacecraft/initial_state_search.hpp), the prior 120 deg off.
  presets.push_back(sweep_preset(
      "fig3-dynamics",
      "Beyond the paper: Fig. 3's convergence over T = 0.1 ... 2 h for the dynamics model, TAM only, prior "
      "120 deg off (the paper skips it for want of an initialization): MADE(100 s); spl4/spl6/spl9/MEKF",
      kTam, kDynamicsEstimators, SweepParameter::kDuration, kDurations));
  presets.push_back(sweep_preset(
      "fig3-dynamics-sun-tam",
      "Beyond the paper: as fig3-dynamics with sun + TAM: MADE(100 s) over T = 0.1 ... 2 h; spl4/spl6/spl9/MEKF",
      kSunTam, kDynamicsEstimators, SweepParameter::kDuration, kDurations));
  return presets;
}

std::vector<ApproximationPreset> build_approximation_presets() {
  return {
      {"fig16",
       "Fig. 16: pure approximation error of spline fits (no estimation) over S/N per order 2 ... 9; "
       "sinusoids and the simulated trajectory (= ctopt attitude approximation)",
       fig16_approximation_config()},
      {"fig16-quick", "Fig. 16, fewer S/N values and trajectories (= ctopt attitude approximation --quick)",
       quick_approximation_config()},
  };
}

std::vector<PresetEntry> build_entries() {
  std::vector<PresetEntry> entries;
  for (const ExperimentPreset& p : experiment_presets()) entries.push_back({p.name, p.caption, PresetKind::kExperiment});
  for (const ApproximationPreset& p : approximation_presets())
    entries.push_back({p.name, p.caption, PresetKind::kApproximationStudy});
  return entries;
}

/// "a, b, c" of the names of the entries of `kind` (of every entry if nullopt).
std::string names_of(std::optional<PresetKind> kind) {
  std::string names;
  for (const PresetEntry& e : preset_entries()) {
    if (kind && e.kind != *kind) continue;
    names += names.empty() ? "" : ", ";
    names += e.name;
  }
  return names;
}

}  // namespace

const std::vector<ExperimentPreset>& experiment_presets() {
  static const std::vector<ExperimentPreset> presets = build_presets();
  return presets;
}

const std::vector<ApproximationPreset>& approximation_presets() {
  static const std::vector<ApproximationPreset> presets = build_approximation_presets();
  return presets;
}

const std::vector<PresetEntry>& preset_entries() {
  static const std::vector<PresetEntry> entries = build_entries();
  return entries;
}

const char* to_string(PresetKind kind) {
  return kind == PresetKind::kExperiment ? "experiment" : "approximation study";
}

const PresetEntry* find_preset_entry(std::string_view name) {
  const auto& entries = preset_entries();
  const auto it = std::find_if(entries.begin(), entries.end(), [&](const PresetEntry& e) { return e.name == name; });
  return it == entries.end() ? nullptr : &*it;
}

const ExperimentPreset& find_preset(std::string_view name) {
  for (const ExperimentPreset& p : experiment_presets())
    if (p.name == name) return p;
  const PresetEntry* other = find_preset_entry(name);
  throw InvalidArgument("--preset '" + std::string(name) + "': " +
                        (other ? "an " + std::string(to_string(other->kind)) + " preset, not an experiment"
                               : std::string("unknown preset")) +
                        ", expected one of " + names_of(other ? std::optional(PresetKind::kExperiment) : std::nullopt) +
                        " (see --list-presets)");
}

const ApproximationPreset& find_approximation_preset(std::string_view name) {
  for (const ApproximationPreset& p : approximation_presets())
    if (p.name == name) return p;
  const PresetEntry* other = find_preset_entry(name);
  throw InvalidArgument("--preset '" + std::string(name) + "': " +
                        (other ? "an " + std::string(to_string(other->kind)) + " preset, not an approximation study"
                               : std::string("unknown preset")) +
                        ", expected one of " + names_of(other ? std::optional(PresetKind::kApproximationStudy) : std::nullopt) +
                        " (see --list-presets)");
}

ApproximationStudyConfig approximation_preset_config(std::string_view name, const ApproximationPresetOptions& options) {
  ApproximationStudyConfig c = find_approximation_preset(name).config;
  if (options.first_seed) c.spacecraft_seed = *options.first_seed;
  if (options.threads) c.threads = *options.threads;
  if (options.sweep_points) {
    const int n = *options.sweep_points;
    if (n < 2 || n > static_cast<int>(c.s_over_n.size()))
      throw InvalidArgument("--sweep-points '" + std::to_string(n) + "': expected an integer in 2 ... " +
                            std::to_string(c.s_over_n.size()) + " (the S/N values of --preset " + std::string(name) +
                            ")");
    c.s_over_n = thin_values(c.s_over_n, n);
  }
  if (options.test_cap) {
    c.spacecraft_durations.clear();
    if (!c.amplitudes_deg.empty()) c.amplitudes_deg = {*std::min_element(c.amplitudes_deg.begin(), c.amplitudes_deg.end())};
    c.orders = {2, 4};
  }
  return c;
}

ExperimentConfig preset_config(std::string_view name) { return find_preset(name).config; }

}  // namespace ctopt::spacecraft
