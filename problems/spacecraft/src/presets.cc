// The preset registry (ctopt/spacecraft/presets.hpp).
#include "ctopt/spacecraft/presets.hpp"

#include "ctopt/core/error.hpp"

namespace ctopt::spacecraft {

namespace {

ExperimentPreset make_preset(std::string name, std::string caption, SensorSet sensors) {
  ExperimentPreset p{std::move(name), std::move(caption), ExperimentConfig{}};
  p.config.preset = p.name;
  p.config.sensors = sensors;
  return p;
}

std::vector<ExperimentPreset> build_presets() {
  std::vector<ExperimentPreset> presets;
  presets.push_back(make_preset(
      "default",
      "the paper's default configuration (Sec. IV.E): gyro + sun + TAM at 1 s, T = 0.2 h, prior "
      "120 deg off, bias 0, spl2/spl4/spl6, MADE(100 s), 100 seeds",
      SensorSet{true, true, true}));
  presets.push_back(make_preset("gyro-tam",
                                "default with gyro + TAM only (the sensors of Fig. 3 and 4)",
                                SensorSet{true, false, true}));
  presets.push_back(make_preset(
      "sun-tam", "default with sun + TAM, i.e. the dynamics model (the sensors of Fig. 9-12)",
      SensorSet{false, true, true}));
  presets.push_back(make_preset("tam", "default with the TAM only, the dynamics model (Fig. 8)",
                                SensorSet{false, false, true}));
  return presets;
}

}  // namespace

const std::vector<ExperimentPreset>& experiment_presets() {
  static const std::vector<ExperimentPreset> presets = build_presets();
  return presets;
}

const ExperimentPreset& find_preset(std::string_view name) {
  std::string known;
  for (const ExperimentPreset& p : experiment_presets()) {
    if (p.name == name) return p;
    known += known.empty() ? "" : ", ";
    known += p.name;
  }
  throw InvalidArgument("--preset '" + std::string(name) + "': unknown preset, expected one of " +
                        known + " (see --list-presets)");
}

ExperimentConfig preset_config(std::string_view name) { return find_preset(name).config; }

}  // namespace ctopt::spacecraft
