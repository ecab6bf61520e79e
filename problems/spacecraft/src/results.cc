// The results document and the summary table (ctopt/spacecraft/results.hpp); the CSV dump is in
// dump.cc.
#include "ctopt/spacecraft/results.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt::spacecraft {

namespace {

JsonValue optional_number(const std::optional<double>& x) { return x ? JsonValue(*x) : JsonValue(); }

/// x rounded to 12 significant digits: for values converted between units (h and s, rad and
/// deg), so that 0.2 deg/h is written as 0.2 and not 0.20000000000000004.
double converted(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.12g", x);
  return std::strtod(buffer, nullptr);
}

JsonValue seed_number(std::uint64_t seed) { return JsonValue(static_cast<double>(seed)); }

JsonValue string_array(const std::vector<std::string>& xs) {
  JsonValue::Array a;
  for (const std::string& x : xs) a.emplace_back(x);
  return JsonValue(std::move(a));
}

JsonValue estimator_json(const EstimatorResults& r) {
  JsonValue::Array made, failed, iterations;
  for (const auto& m : r.made_deg) made.push_back(optional_number(m));
  for (std::uint64_t s : r.failed) failed.push_back(seed_number(s));
  for (int i : r.iterations) iterations.emplace_back(i);
  return JsonValue(JsonValue::Object{{"value", JsonValue()},
                                     {"estimator", r.estimator},
                                     {"made_deg", JsonValue(std::move(made))},
                                     {"mean_deg", optional_number(r.mean_deg)},
                                     {"std_deg", optional_number(r.std_deg)},
                                     {"failed", JsonValue(std::move(failed))},
                                     {"iterations", JsonValue(std::move(iterations))},
                                     {"solve_seconds", JsonValue::number_array(r.solve_seconds)}});
}

/// printf-style formatting of one number.
std::string printf_number(const char* format, double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, x);
  return buffer;
}

std::string failed_cell(const EstimatorResults& r) {
  std::string cell = std::to_string(r.failed.size());
  if (r.failed.empty() || r.failed.size() > 5) return cell;
  cell += r.failed.size() == 1 ? " (seed " : " (seeds ";
  for (std::size_t i = 0; i < r.failed.size(); ++i) cell += (i ? ", " : "") + std::to_string(r.failed[i]);
  return cell + ")";
}

}  // namespace

JsonValue experiment_config_json(const ExperimentConfig& c) {
  std::vector<std::string> sensors;
  if (c.sensors.gyro) sensors.emplace_back("gyro");
  if (c.sensors.sun) sensors.emplace_back("sun");
  if (c.sensors.tam) sensors.emplace_back("tam");
  std::vector<double> spacing;
  for (const std::string& name : c.estimators) spacing.push_back(effective_knot_spacing(c, name));
  const EstimatorSettings estimator_defaults;
  const SimulationConfig simulation_defaults;
  return JsonValue(JsonValue::Object{
      {"sensors", string_array(sensors)},
      {"sensor_period_s", c.sensor_period},
      {"duration_s", c.duration},
      {"duration_h", converted(c.duration / 3600.0)},
      {"estimators", string_array(c.estimators)},
      {"knot_spacing_s", JsonValue::number_array(spacing)},
      {"noise_factor", c.noise_factor},
      {"thruster_factor", c.thruster_factor},
      {"prior_error_deg", c.prior_error_deg},
      {"initial_bias_deg_per_h", c.initial_bias_deg_per_h},
      {"made_window_s", c.made_window},
      {"accel_penalty", c.accel_penalty},
      {"seeds", c.seeds},
      {"first_seed", seed_number(c.first_seed)},
      {"threads", c.threads},
      {"truth_period_s", simulation_defaults.truth_period},
      {"prior_attitude_sigma_deg", converted(estimator_defaults.prior_attitude_sigma / kDegree)},
      {"prior_bias_sigma_deg_per_h", converted(estimator_defaults.prior_bias_sigma / kDegreePerHour)},
  });
}

JsonValue experiment_results_json(const ExperimentResults& results) {
  JsonValue::Array estimators;
  for (const EstimatorResults& r : results.estimators) estimators.push_back(estimator_json(r));
  return JsonValue(JsonValue::Object{
      {"preset", results.config.preset ? JsonValue(*results.config.preset) : JsonValue()},
      {"parameter", JsonValue()},
      {"config", experiment_config_json(results.config)},
      {"results", JsonValue(std::move(estimators))},
  });
}

void save_experiment_json(const std::string& path, const ExperimentResults& results) {
  save_json_file(path, experiment_results_json(results));
}

std::string format_results_table(const ExperimentResults& results) {
  const ExperimentConfig& c = results.config;
  std::ostringstream out;
  out << "MADE(" << format_double(c.made_window) << " s) in deg over " << c.seeds
      << (c.seeds == 1 ? " seed (" : " seeds (") << c.first_seed;
  if (c.seeds > 1) out << " ... " << c.first_seed + static_cast<std::uint64_t>(c.seeds - 1);
  out << "); T = " << printf_number("%.6g", c.duration / 3600.0) << " h, sensors " << format_sensor_list(c.sensors)
      << " every " << format_double(c.sensor_period) << " s";
  if (c.preset) out << ", preset " << *c.preset;
  out << "\n";

  std::vector<std::vector<std::string>> rows{
      {"estimator", "MADE mean deg", "MADE std deg", "failed", "mean iterations", "mean solve s"}};
  for (const EstimatorResults& r : results.estimators)
    rows.push_back({r.estimator, r.mean_deg ? printf_number("%.4g", *r.mean_deg) : "-",
                    r.std_deg ? printf_number("%.4g", *r.std_deg) : "-", failed_cell(r),
                    printf_number("%.1f", r.mean_iterations()), printf_number("%.3g", r.mean_solve_seconds())});
  std::vector<std::size_t> width(rows[0].size(), 0);
  for (const auto& row : rows)
    for (std::size_t j = 0; j < row.size(); ++j) width[j] = std::max(width[j], row[j].size());
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t j = 0; j < row.size(); ++j) {
      // The name and the failures left-aligned, the numbers right-aligned.
      const bool left = j == 0 || j == 3;
      const std::string pad(width[j] - row[j].size(), ' ');
      line += left ? row[j] + pad : pad + row[j];
      if (j + 1 < row.size()) line += "  ";
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << "\n";
  }
  return out.str();
}

}  // namespace ctopt::spacecraft
