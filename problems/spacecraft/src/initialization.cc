// Initialization sequences of Section IV.E (ctopt/spacecraft/initialization.hpp).
#include "ctopt/spacecraft/initialization.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/spacecraft/qmethod.hpp"

namespace ctopt::spacecraft {

namespace {
constexpr double kTimeMatch = 1e-9;
bool in_range(double t, double t_begin, double t_end) { return t >= t_begin - kTimeMatch && t <= t_end + kTimeMatch; }
}  // namespace

InitializationStrategy initialization_strategy(const SensorSet& sensors) {
  if (sensors.sun && sensors.tam) return InitializationStrategy::kQMethod;
  if (sensors.gyro) return InitializationStrategy::kGyroIntegration;
  return InitializationStrategy::kConstant;
}

const char* to_string(InitializationStrategy strategy) {
  switch (strategy) {
    case InitializationStrategy::kQMethod: return "q-method";
    case InitializationStrategy::kGyroIntegration: return "gyro integration";
    case InitializationStrategy::kInitialStateSearch: return "initial-state search";
    default: return "constant";
  }
}

AttitudeSequence qmethod_sequence(const SensorReadings& readings, const SensorNoise& noise, double t_end) {
  AttitudeSequence seq;
  std::size_t j = 0;
  for (const BearingReading& sun : readings.sun) {
    if (!in_range(sun.t, 0.0, t_end)) continue;
    while (j < readings.tam.size() && readings.tam[j].t < sun.t - kTimeMatch) ++j;
    if (j == readings.tam.size()) break;
    const BearingReading& tam = readings.tam[j];
    if (std::abs(tam.t - sun.t) > kTimeMatch) continue;
    const double sigma_tam = noise.tam / tam.reference.norm();  // angular σ of the field direction
    const std::array<VectorObservation, 2> obs{
        VectorObservation{sun.measured, sun.reference, 1.0 / (noise.sun * noise.sun)},
        VectorObservation{tam.measured, tam.reference, 1.0 / (sigma_tam * sigma_tam)}};
    try {
      seq.attitudes.push_back(davenport_q_method(obs));
    } catch (const InvalidArgument& e) {
      throw InvalidArgument("qmethod_sequence: at t = " + format_double(sun.t) + " s: " + e.what());
    }
    seq.times.push_back(sun.t);
  }
  if (seq.times.empty()) {
    throw InvalidArgument("qmethod_sequence: no time in [0, " + format_double(t_end) +
                          "] s with both a sun and a TAM reading, expected at least one");
  }
  return seq;
}

AttitudeSequence integrate_gyro(const std::vector<GyroReading>& gyro, double t_begin, double t_end, const S3& start,
                                const Eigen::Vector3d& bias) {
  std::vector<const GyroReading*> used;
  for (const GyroReading& r : gyro)
    if (in_range(r.t, t_begin, t_end)) used.push_back(&r);
  if (used.empty()) {
    throw InvalidArgument("integrate_gyro: no gyro reading in [" + format_double(t_begin) + ", " +
                          format_double(t_end) + "] s, expected at least one");
  }
  AttitudeSequence seq;
  seq.times.push_back(t_begin);
  seq.attitudes.push_back(start);
  S3 q = start;
  double t = t_begin;
  Eigen::Vector3d rate = used.front()->rate;
  for (const GyroReading* r : used) {
    const double dt = r->t - t;
    if (dt <= kTimeMatch) {
      rate = r->rate;
      continue;
    }
    const Eigen::Vector3d omega = 0.5 * (rate + r->rate) - bias;
    q = (S3::exp(-0.5 * dt * omega) * q).normalized();
    t = r->t;
    rate = r->rate;
    seq.times.push_back(t);
    seq.attitudes.push_back(q);
  }
  return seq;
}

AttitudeSequence constant_sequence(const std::vector<double>& times, const S3& attitude) {
  return AttitudeSequence{times, std::vector<S3>(times.size(), attitude)};
}

std::vector<double> bearing_times(const SensorReadings& readings, const SensorSet& sensors, double t_end) {
  std::vector<double> times;
  const auto add = [&](const std::vector<BearingReading>& list) {
    for (const BearingReading& r : list)
      if (in_range(r.t, 0.0, t_end)) times.push_back(r.t);
  };
  if (sensors.sun) add(readings.sun);
  if (sensors.tam) add(readings.tam);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end(), [](double a, double b) { return std::abs(a - b) <= kTimeMatch; }),
              times.end());
  return times;
}

}  // namespace ctopt::spacecraft
