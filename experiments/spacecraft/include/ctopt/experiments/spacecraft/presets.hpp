/// \file
/// ctopt/experiments/spacecraft/presets.hpp — named experiment configurations (ctopt attitude `--preset` NAME):
/// the paper's default configuration, three sensor variants of it, and one preset per figure of
/// Section V, each a sweep of the figure's open parameter over the figure's range.
///
/// `default` is the paper's default configuration (Section IV.E), to which every experiment of
/// Section V is relative: T = 0.2 h; gyroscope, sun sensor and TAM at a sensor period of 1 s; the
/// prior attitude mean 120° off the truth (P_A = (180°)² 1, P_b = (0.2 deg/h)² 1, the estimator
/// defaults); simulated initial bias 0; no thruster; noise factor 1; the estimators spl2, spl4, spl6,
/// splVan and MEKF with the default knot spacing (the sensor period for the linear splines spl2 and
/// splVan, twice it otherwise); MADE(100 s); 100 seeds starting at 0. The sensor variants:
///
///     gyro-tam   gyroscope + TAM (the sensors of Fig. 3, 4), the default's estimators
///     sun-tam    sun sensor + TAM, i.e. the dynamics model (Fig. 9-12); spl4, spl6, spl9, MEKF
///     tam        TAM only, the dynamics model (Fig. 8); spl4, spl6, spl9, MEKF
///
/// The figure presets change the default only where the figure's caption or text says so:
///
///     preset      sensors          estimators                 swept parameter, values
///     fig3        gyro, TAM        spl2 spl4 spl6 splVan MEKF T = 0.1 0.25 0.5 0.75 1 1.5 2 h; bias 1000 deg/h
///     fig4        gyro, TAM        (as fig3)                  prior error 0 30 ... 180 deg
///     fig5        gyro, sun, TAM   (as fig3)                  noise factor F = 1 2 5 10 20 50 100 (log)
///     fig6        gyro, sun, TAM   (as fig3)                  thruster factor 0 0.1 0.25 0.5 0.75 1
///     fig7        gyro, sun, TAM   (as fig3)                  sensor period 1 2 4 8 16 32 s (log), T = 64 × period, MADE(T/8)
///     fig8        TAM              spl4 spl6 spl9 MEKF        prior error 0 30 ... 180 deg
///     fig9        sun, TAM         (as fig8)                  noise factor (as fig5)
///     fig10       sun, TAM         (as fig8)                  thruster factor (as fig6)
///     fig11       sun, TAM         (as fig8)                  sensor period (as fig7)
///     fig12       sun, TAM         spl3 4 5 6 8 10 12 13      knot spacing 720/N s, N = 115 90 72 60 48 40 30 24 20 16 12 10 9 8; MADE(T); λ = 1e6
///     fig12-gyro  gyro, sun, TAM   spl2 3 4 5 6 8 10 12 13    (as fig12, but λ = 1e4)
///     fig15       sun, TAM         spl4 spl6 spl9             knot spacing 0.25 0.5 1 2 4 8 16 32 s (log); MADE(T)
///     fig15-gyro  gyro, sun, TAM   spl4 spl6 spl9             (as fig15)
///
/// Where the paper gives only an interval (or nothing) the values are our choice: the figures plot
/// curves over the intervals of their captions (T ∈ [0, 2] h, F ∈ [1, 100], thruster 0 … 100 %,
/// period up to 32 s); Fig. 15's spacings run from a quarter of the sensor period to 32 s. The
/// dynamics-model presets have no linear splines (Sec. V.B: their angular acceleration is zero or
/// undefined; spl2 with the dynamics model is a usage error, Estimator::check_configuration). fig12 uses the acceleration
/// penalty λ = 1e6 of the rough fit for every order, as the paper needed it for orders >= 12 above
/// 80 s: measured on 4 seeds at 6.26, 20, 45, 80 and 90 s, 1e6 gives every order 3 ... 13 the same
/// MADE(T) as the default 1e4 (to all printed digits) and spl12/spl13 fewer iterations at 6.26 s.
/// fig12-gyro keeps 1e4: in the gyro-based form 1e6 changed no MADE of a converged seed and made
/// one more seed reach the iteration limit (docs/SPACECRAFT.md).
///
/// Figures 13, 14 and 16 (time per iteration, MADE over the iterations, approximation error) need
/// per-estimate measurements beyond the MADE: such a preset sets ExperimentPreset::series, which
/// `ctopt attitude` installs as RunHooks::series, and each series becomes a per-seed member of the
/// results (ctopt/experiments/spacecraft/results.hpp; merged like the MADE by ctopt/experiments/spacecraft/merge.hpp).
///
/// The registry holds presets of two kinds (PresetKind): the experiments above (experiment_presets,
/// run by run_experiment) and the approximation studies of Fig. 16 (approximation_presets, run by
/// run_approximation_study, ctopt/experiments/spacecraft/approximation.hpp):
///
///     fig16        the pure approximation error of spline fits over S/N per order 2 ... 9
///     fig16-quick  the same with fewer S/N values and trajectories
///
/// A caller (`ctopt attitude --preset NAME`) asks find_preset_entry for the kind and dispatches on
/// it; no caller needs to know a preset's name. An approximation study takes the experiment options
/// that make sense for it (ApproximationPresetOptions: the trajectory's seed, threads, fewer sweep
/// values, the test cap) through approximation_preset_config.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "ctopt/experiments/spacecraft/approximation.hpp"
#include "ctopt/experiments/spacecraft/experiment.hpp"

namespace ctopt::spacecraft {

/// A named experiment configuration.
struct ExperimentPreset {
  std::string name;     ///< as given to --preset
  std::string caption;  ///< one line for --list-presets: what the paper's figure shows
  ExperimentConfig config;  ///< config.preset == name
  /// Extra per-seed series the figure plots (RunHooks::series); empty for the MADE figures.
  SeriesHook series;
};

/// Every experiment preset, `default` first.
const std::vector<ExperimentPreset>& experiment_presets();

/// The experiment preset called `name`; throws ctopt::InvalidArgument naming `--preset` and the
/// name: for an unknown name with every preset of the registry, for an approximation-study preset
/// saying so, with the experiment presets.
const ExperimentPreset& find_preset(std::string_view name);

/// What a preset of the registry runs.
enum class PresetKind {
  kExperiment,          ///< an ensemble of seeds through the estimators, once or over a sweep (ExperimentPreset)
  kApproximationStudy,  ///< the pure approximation study of Fig. 16, no estimation (ApproximationPreset)
};

/// "experiment", "approximation study".
const char* to_string(PresetKind kind);

/// A named approximation-study configuration (Fig. 16).
struct ApproximationPreset {
  std::string name;                 ///< as given to --preset
  std::string caption;              ///< one line for --list-presets
  ApproximationStudyConfig config;  ///< config.preset == name
};

/// Every approximation-study preset: fig16 (= fig16_approximation_config()), then fig16-quick
/// (= quick_approximation_config()).
const std::vector<ApproximationPreset>& approximation_presets();

/// One preset of the registry, of either kind.
struct PresetEntry {
  std::string name;     ///< as given to --preset
  std::string caption;  ///< one line for --list-presets
  PresetKind kind;      ///< what it runs
};

/// Every preset of the registry, as --list-presets prints them: experiment_presets() in their order
/// (`default` first), then approximation_presets().
const std::vector<PresetEntry>& preset_entries();

/// The entry called `name`, or null if there is none.
const PresetEntry* find_preset_entry(std::string_view name);

/// The approximation-study preset called `name`; throws ctopt::InvalidArgument like find_preset
/// (for an experiment preset's name, with the approximation-study presets).
const ApproximationPreset& find_approximation_preset(std::string_view name);

/// The options of an experiment (`ctopt attitude`) that an approximation-study preset takes; each
/// unset one keeps the preset's value.
struct ApproximationPresetOptions {
  std::optional<std::uint64_t> first_seed;  ///< --first-seed: the seed of the simulated trajectory
  std::optional<int> threads;               ///< --threads: cells in parallel (>= 1)
  /// --sweep-points N: N of the preset's S/N values, evenly spread, the first and the last kept
  /// (thin_values, ctopt/experiments/spacecraft/sweep.hpp), 2 <= N <= the number of values.
  std::optional<int> sweep_points;
  /// --test-max-duration (for tests): only the preset's smallest sinusoid amplitude, no
  /// spacecraft trajectory, and orders 2 and 4, so that the study runs in a second.
  bool test_cap = false;
};

/// The configuration of the approximation-study preset `name` with `options` applied. Throws
/// ctopt::InvalidArgument like find_approximation_preset, and for a sweep_points outside 2 … the
/// number of S/N values: "--sweep-points 'N': expected an integer in 2 ... L (the S/N values of
/// --preset NAME)".
ApproximationStudyConfig approximation_preset_config(std::string_view name, const ApproximationPresetOptions& options);

/// The configuration of the preset called `name` (config.preset set to the name); throws like
/// find_preset.
ExperimentConfig preset_config(std::string_view name);

}  // namespace ctopt::spacecraft
