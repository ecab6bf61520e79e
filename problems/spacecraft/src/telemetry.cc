// The readings files of one recording as one SensorReadings (ctopt/spacecraft/telemetry.hpp).
#include "ctopt/spacecraft/telemetry.hpp"

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt::spacecraft {

namespace {

/// The first and last reading time of one file.
struct Span {
  const ReadingsFileReport* report = nullptr;
  double first = 0.0;
  double last = 0.0;
};

template <class Readings>
Span span_of(const Readings& readings, const ReadingsFileReport& report) {
  return {&report, readings.front().t, readings.back().t};
}

std::string seconds(double t) { return format_double(t) + " s"; }

}  // namespace

Telemetry assemble_telemetry(const GyroFile* gyro, const BearingFile* sun, const BearingFile* tam) {
  if (sun == nullptr && tam == nullptr)
    throw InvalidArgument("no sun or TAM readings, expected a sun-sensor or a magnetometer file (the gyro alone "
                          "cannot observe the attitude)");
  std::vector<Span> spans;
  if (gyro != nullptr) spans.push_back(span_of(gyro->readings, gyro->report));
  if (sun != nullptr) spans.push_back(span_of(sun->readings, sun->report));
  if (tam != nullptr) spans.push_back(span_of(tam->readings, tam->report));
  for (std::size_t i = 0; i < spans.size() && spans.size() > 1; ++i) {
    double first = std::numeric_limits<double>::infinity(), last = -first;
    for (std::size_t j = 0; j < spans.size(); ++j) {
      if (j == i) continue;
      first = std::min(first, spans[j].first);
      last = std::max(last, spans[j].last);
    }
    if (spans[i].last < first || spans[i].first > last)
      throw InvalidArgument(spans[i].report->source + ": readings from t = " + seconds(spans[i].first) + " to " +
                            seconds(spans[i].last) + " do not overlap those of the other files (t = " +
                            seconds(first) + " to " + seconds(last) +
                            "), expected the files of one recording with times on one origin");
  }
  double t0 = std::numeric_limits<double>::infinity(), t_end = -t0;
  for (const Span& s : spans) {
    t0 = std::min(t0, s.first);
    t_end = std::max(t_end, s.last);
  }
  Telemetry out;
  out.t0 = t0;
  SensorReadings& r = out.readings;
  r.duration = t_end - t0;
  if (!(r.duration > 0.0))
    throw InvalidArgument("the readings span " + seconds(r.duration) + " (all at t = " + seconds(t0) +
                          "), expected a recording of positive length");
  if (gyro != nullptr) {
    out.sensors.gyro = true;
    r.gyro.reserve(gyro->readings.size());
    for (const GyroReading& g : gyro->readings) r.gyro.push_back({g.t - t0, g.rate});
    r.gyro_period = gyro->report.period;
  }
  const auto shift = [t0](const std::vector<BearingReading>& in, std::vector<BearingReading>& to) {
    to.reserve(in.size());
    for (const BearingReading& b : in) to.push_back({b.t - t0, b.measured, b.reference});
  };
  if (sun != nullptr) {
    out.sensors.sun = true;
    shift(sun->readings, r.sun);
    r.sun_period = sun->report.period;
  }
  if (tam != nullptr) {
    out.sensors.tam = true;
    shift(tam->readings, r.tam);
    r.tam_period = tam->report.period;
  }
  double reference = 0.0;
  if (r.gyro_period > 0.0) {
    reference = r.gyro_period;
  } else {
    for (const double p : {r.sun_period, r.tam_period})
      if (p > 0.0 && (reference == 0.0 || p < reference)) reference = p;
  }
  // reference > 0: with positive duration and overlapping files, some file has two readings.
  r.sensor_period = reference;
  return out;
}

}  // namespace ctopt::spacecraft
