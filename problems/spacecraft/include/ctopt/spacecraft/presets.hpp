// ctopt/spacecraft/presets.hpp — named experiment configurations (ctopt attitude --preset NAME).
//
// `default` is the paper's default configuration (Section IV.E), to which every experiment of
// Section V is relative: T = 0.2 h; gyroscope, sun sensor and TAM at a sensor period of 1 s; the
// prior attitude mean 120° off the truth (P_A = (180°)² 1, P_b = (0.2 deg/h)² 1, the estimator
// defaults); simulated initial bias 0; no thruster; noise factor 1; the spline estimators spl2, spl4
// and spl6 with the default knot spacing (the sensor period for spl2, twice it otherwise);
// MADE(100 s); 100 seeds starting at 0. The other presets change only the sensors, and name the
// figures of Section V whose fixed settings they are (each figure then varies one parameter):
//
//   gyro-tam   gyroscope + TAM (Fig. 3, 4; Fig. 3 also starts the bias at 1000 deg/h)
//   sun-tam    sun sensor + TAM, i.e. the dynamics model (Fig. 9-12)
//   tam        TAM only, the dynamics model (Fig. 8)
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "ctopt/spacecraft/experiment.hpp"

namespace ctopt::spacecraft {

/// A named experiment configuration.
struct ExperimentPreset {
  std::string name;     ///< as given to --preset
  std::string caption;  ///< one line for --list-presets
  ExperimentConfig config;  ///< config.preset == name
};

/// Every preset, `default` first.
const std::vector<ExperimentPreset>& experiment_presets();

/// The preset called `name`; throws ctopt::InvalidArgument naming --preset, the name and the
/// known presets.
const ExperimentPreset& find_preset(std::string_view name);

/// The configuration of the preset called `name` (config.preset set to the name); throws like
/// find_preset.
ExperimentConfig preset_config(std::string_view name);

}  // namespace ctopt::spacecraft
