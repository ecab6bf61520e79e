// Telemetry at different rates through the file layer (ctopt/spacecraft/readings_file.hpp,
// telemetry.hpp) into every estimator form: a simulated run with the gyro at 2 Hz, the TAM at
// 1 Hz and the sun sensor every 4 s with an eclipse-like gap, written as CSV, read back and
// estimated. Each estimator must converge, use the periods it should (the reference period is the
// gyro's), and its error over the last 100 s must agree with its own posterior sigma.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ctopt/core/format.hpp"
#include "ctopt/spacecraft/estimator.hpp"
#include "ctopt/spacecraft/metric.hpp"
#include "ctopt/spacecraft/readings_file.hpp"
#include "ctopt/spacecraft/simulation.hpp"
#include "ctopt/spacecraft/telemetry.hpp"
#include "ctopt/spacecraft/uncertainty.hpp"

namespace ctopt::spacecraft {
namespace {

void append(std::string& s, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) {
    s.push_back(',');
    s.append(format_double(v(i)));
  }
}

/// The readings at times t with keep(t), in the file layout.
template <class Keep>
std::string bearing_csv(const std::vector<BearingReading>& list, ReadingsFileKind kind, Keep keep) {
  std::string text(readings_file_header(kind));
  text.push_back('\n');
  for (const BearingReading& r : list) {
    if (!keep(r.t)) continue;
    text.append(format_double(r.t));
    append(text, r.measured);
    append(text, r.reference);
    text.push_back('\n');
  }
  return text;
}

struct MultiRate {
  SimulatedData data;
  GyroFile gyro;
  BearingFile sun, tam;
};

const MultiRate& multi_rate() {
  static const MultiRate m = [] {
    SimulationConfig c;
    c.duration = 600.0;
    c.sensor_period = 0.5;
    c.prior_error = 5.0 * kDegree;  // the MEKF's linearization needs a prior near the truth
    MultiRate out{simulate(c, 3), {}, {}, {}};
    std::string gyro(readings_file_header(ReadingsFileKind::kGyro));
    gyro.push_back('\n');
    for (const GyroReading& r : out.data.readings.gyro) {
      gyro.append(format_double(r.t));
      append(gyro, r.rate);
      gyro.push_back('\n');
    }
    out.gyro = parse_gyro_file(gyro, "gyro.csv");
    out.sun = parse_bearing_file(bearing_csv(out.data.readings.sun, ReadingsFileKind::kSun,
                                             [](double t) { return std::fmod(t, 4.0) == 0.0 && !(t > 150 && t < 350); }),
                                 ReadingsFileKind::kSun, "sun.csv");
    out.tam = parse_bearing_file(
        bearing_csv(out.data.readings.tam, ReadingsFileKind::kTam, [](double t) { return std::fmod(t, 1.0) == 0.0; }),
        ReadingsFileKind::kTam, "tam.csv");
    return out;
  }();
  return m;
}

TEST(TelemetryEstimate, PeriodsOfEachSensor) {
  const MultiRate& m = multi_rate();
  EXPECT_EQ(m.gyro.report.period, 0.5);
  EXPECT_EQ(m.sun.report.period, 4.0);
  EXPECT_EQ(m.tam.report.period, 1.0);
  EXPECT_EQ(m.sun.report.gaps, 1);
  EXPECT_EQ(m.sun.report.longest_gap, 204.0);  // the readings at 148 s and 352 s
  const Telemetry t = assemble_telemetry(&m.gyro, &m.sun, &m.tam);
  EXPECT_EQ(t.readings.sensor_period, 0.5);
  EXPECT_EQ(t.readings.duration, 600.0);
  EXPECT_EQ(make_estimator("spl4")->knot_spacing(EstimatorSettings{}, t.readings.sensor_period), 1.0);
  const Telemetry d = assemble_telemetry(nullptr, &m.sun, &m.tam);
  EXPECT_EQ(d.readings.sensor_period, 1.0);  // the TAM's, the shorter bearing period
}

/// Runs `name` on the telemetry (with or without the gyro) and checks convergence and that the
/// error over the last 100 s is within 3 sigma-equivalents of the posterior (√tr Σ is about 1.09
/// times the mean rotation angle of a consistent estimate; 3x leaves room for one seed's luck).
void expect_consistent(const std::string& name, bool with_gyro) {
  const MultiRate& m = multi_rate();
  const Telemetry t = assemble_telemetry(with_gyro ? &m.gyro : nullptr, &m.sun, &m.tam);
  EstimatorSettings s;
  s.sensors = t.sensors;
  s.noise = m.data.noise;
  s.model = m.data.config.model;
  s.prior_attitude_mean = m.data.prior_attitude_mean;
  s.uncertainty_window = 100.0;
  const EstimateResult r = make_estimator(name)->estimate(t.readings, s);
  ASSERT_TRUE(r.converged) << name << ": " << r.message;
  ASSERT_FALSE(r.attitude_covariance.empty()) << r.covariance_message;
  const double error = made(m.data.truth, *r.trajectory, 600.0, 100.0);
  const double sigma = summarize_attitude_uncertainty(r.attitude_covariance, *r.trajectory).sigma_deg;
  EXPECT_LT(error, 3.0 * sigma) << name << (with_gyro ? " gyro" : " dynamics") << ": MADE " << error
                                << " deg, posterior sigma " << sigma << " deg";
  EXPECT_GT(error, sigma / 10.0) << name << ": the posterior is far more pessimistic than the error";
  if (with_gyro && name != "MEKF") {
    ASSERT_TRUE(r.bias);
    EXPECT_EQ(r.bias->knots().t_min(), r.trajectory->t_begin());
  }
  if (name == "MEKF") {
    EXPECT_EQ(r.sample_rates.size(), r.trajectory->sample_times().size());
  }
}

TEST(TelemetryEstimate, GyroSplineOnMultiRateTelemetry) { expect_consistent("spl4", true); }
TEST(TelemetryEstimate, VandersteenOnTheGyroGrid) { expect_consistent("splVan", true); }
TEST(TelemetryEstimate, MekfPropagatesOnTheGyroGrid) { expect_consistent("MEKF", true); }
TEST(TelemetryEstimate, DynamicsSplineOnMultiRateTelemetry) { expect_consistent("spl6", false); }

TEST(TelemetryEstimate, MekfRatesAreGyroMinusBias) {
  const MultiRate& m = multi_rate();
  const Telemetry t = assemble_telemetry(&m.gyro, &m.sun, &m.tam);
  EstimatorSettings s;
  s.sensors = t.sensors;
  s.noise = m.data.noise;
  s.prior_attitude_mean = m.data.prior_attitude_mean;
  const EstimateResult r = make_estimator("MEKF")->estimate(t.readings, s);
  ASSERT_TRUE(r.converged);
  // The body rate of the truth (0.5 deg/s) is what the filter reports, to the gyro noise.
  std::size_t checked = 0;
  const std::vector<double> times = r.trajectory->sample_times();
  for (std::size_t k = 0; k < times.size(); k += 50)
    for (const TruthSample& x : m.data.truth)
      if (std::abs(x.t - times[k]) < 1e-9) {
        EXPECT_LT((r.sample_rates[k] - x.omega).norm(), 1e-5) << "t = " << times[k];
        ++checked;
      }
  EXPECT_GT(checked, 10u);
}

}  // namespace
}  // namespace ctopt::spacecraft
