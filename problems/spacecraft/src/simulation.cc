// The simulated spacecraft (Section IV.C): true attitude by RK4 on Euler's equation (Eq. 52) and the
// quaternion kinematics, the gyro bias walk (Eq. 46b), the sensor readings (Eq. 43, 46a) and the
// prior mean of Section IV.E. See ctopt/spacecraft/simulation.hpp for the specification.
#include "ctopt/spacecraft/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/spacecraft/random.hpp"

namespace ctopt::spacecraft {
namespace {

constexpr double kPi = 3.14159265358979323846;

[[noreturn]] void reject(const std::string& field, const std::string& value, const std::string& expected) {
  throw InvalidArgument("SimulationConfig." + field + " = " + value + ", expected " + expected);
}

void require_positive(const std::string& field, double value) {
  if (!std::isfinite(value) || value <= 0.0) reject(field, format_double(value), "a finite value > 0");
}

void require_nonnegative(const std::string& field, double value) {
  if (!std::isfinite(value) || value < 0.0) reject(field, format_double(value), "a finite value >= 0");
}

void require_finite(const std::string& field, double value) {
  if (!std::isfinite(value)) reject(field, format_double(value), "a finite value");
}

// The grid t_k = k · period, k = 0 … count − 1, of the times ≤ T. A k · period that exceeds T by at
// most kEndTolerance · period (the round-off of a T that is a multiple of the period, e.g.
// 3 · 0.1 = 0.30000000000000004 for T = 0.3) still belongs to the grid, with its time set to T.
class TimeGrid {
 public:
  static constexpr double kEndTolerance = 1e-9;

  TimeGrid(double duration, double period) : duration_(duration), period_(period) {
    const double limit = duration + kEndTolerance * period;
    double k = std::floor(duration / period);
    while ((k + 1.0) * period <= limit) k += 1.0;
    while (k > 0.0 && k * period > limit) k -= 1.0;
    count_ = static_cast<std::size_t>(k) + 1;
  }

  std::size_t count() const { return count_; }
  double time(std::size_t k) const { return std::min(static_cast<double>(k) * period_, duration_); }

 private:
  double duration_;
  double period_;
  std::size_t count_ = 0;
};

// Largest number of stored samples of one kind (truth samples, readings per sensor).
constexpr double kMaxSamples = 1e8;
constexpr const char* kMaxSamplesText = "100000000";
// Largest number of integration steps (about an hour of computing).
constexpr double kMaxSteps = 1e10;
constexpr const char* kMaxStepsText = "10000000000";

void check_config(const SimulationConfig& c) {
  require_positive("duration", c.duration);
  require_positive("sensor_period", c.sensor_period);
  require_positive("truth_period", c.truth_period);
  require_positive("max_step", c.max_step);
  require_positive("noise_factor", c.noise_factor);
  require_finite("initial_bias", c.initial_bias);
  require_nonnegative("initial_rate", c.initial_rate);
  if (!(c.prior_error >= 0.0 && c.prior_error <= kPi)) {
    reject("prior_error", format_double(c.prior_error) + " rad",
           "a value in [0, " + format_double(kPi) + "] rad (0 to 180 deg)");
  }
  const Eigen::Matrix3d& inertia = c.model.inertia;
  const bool symmetric = (inertia - inertia.transpose()).cwiseAbs().maxCoeff() <=
                         1e-12 * inertia.cwiseAbs().maxCoeff();
  if (!all_finite(inertia) || !symmetric || inertia.llt().info() != Eigen::Success) {
    reject("model.inertia", format_values(inertia), "a finite symmetric positive-definite matrix (kg m^2)");
  }
  require_finite("model.thruster_factor", c.model.thruster_factor);
  require_nonnegative("model.torque_noise_density", c.model.torque_noise_density);
  require_finite("environment.epoch_julian_date", c.environment.epoch_julian_date);
  require_positive("environment.altitude_km", c.environment.altitude_km);
  require_finite("environment.inclination_deg", c.environment.inclination_deg);
  const auto require_count = [&](const char* field, double period) {
    const double n = c.duration / period;
    if (n > kMaxSamples) {
      reject(field, format_double(period),
             std::string("a period giving at most ") + kMaxSamplesText + " samples over duration " +
                 format_double(c.duration) + " (it gives " + format_double(std::floor(n) + 1.0) + ")");
    }
  };
  require_count("truth_period", c.truth_period);
  require_count("sensor_period", c.sensor_period);
  if (c.duration / c.max_step > kMaxSteps) {
    reject("max_step", format_double(c.max_step),
           std::string("a step giving at most ") + kMaxStepsText + " integration steps over duration " +
               format_double(c.duration));
  }
}

// The integrated state: attitude q = q_BI (coefficients [ε; η]) and body rate ω.
struct State {
  Eigen::Vector4d q;
  Eigen::Vector3d omega;
};

// Right-hand side of the joint ODE for a given total torque u + w:
//   q̇ = −½ (V ω) q (Eq. 36 solved for q̇),   ω̇ = I⁻¹ (u + w − ω × I ω) (Eq. 52).
class Dynamics {
 public:
  explicit Dynamics(const Eigen::Matrix3d& inertia) : inertia_(inertia), inertia_inverse_(inertia.inverse()) {}

  State derivative(const State& x, const Eigen::Vector3d& torque) const {
    return {-0.5 * S3::algebra_product(S3::hat(x.omega), x.q),
            inertia_inverse_ * (torque - x.omega.cross(inertia_ * x.omega))};
  }

 private:
  Eigen::Matrix3d inertia_;
  Eigen::Matrix3d inertia_inverse_;
};

// One classical RK4 step of length h from x with the known torque at t, t + h/2, t + h and the
// noise torque w held constant; q is renormalized afterwards.
State rk4_step(const Dynamics& f, const State& x, double h, const Eigen::Vector3d& u0,
               const Eigen::Vector3d& u_half, const Eigen::Vector3d& u1, const Eigen::Vector3d& w) {
  const auto shifted = [](const State& s, const State& k, double a) {
    return State{s.q + a * k.q, s.omega + a * k.omega};
  };
  const State k1 = f.derivative(x, u0 + w);
  const State k2 = f.derivative(shifted(x, k1, 0.5 * h), u_half + w);
  const State k3 = f.derivative(shifted(x, k2, 0.5 * h), u_half + w);
  const State k4 = f.derivative(shifted(x, k3, h), u1 + w);
  State next{x.q + (h / 6.0) * (k1.q + 2.0 * k2.q + 2.0 * k3.q + k4.q),
             x.omega + (h / 6.0) * (k1.omega + 2.0 * k2.omega + 2.0 * k3.omega + k4.omega)};
  next.q /= next.q.norm();
  return next;
}

}  // namespace

void validate_simulation_config(const SimulationConfig& config) { check_config(config); }

SimulatedData simulate(const SimulationConfig& config, std::uint64_t seed) {
  validate_simulation_config(config);

  SimulatedData data;
  data.config = config;
  data.seed = seed;
  data.noise = SensorNoise::paper(config.noise_factor);
  const SensorNoise& noise = data.noise;
  const SpacecraftModel& model = config.model;
  const Environment& env = config.environment;

  Random initial_rng(seed, RandomStream::kInitialState);
  Random process_rng(seed, RandomStream::kProcessNoise);
  Random bias_rng(seed, RandomStream::kBiasWalk);
  Random gyro_rng(seed, RandomStream::kGyroNoise);
  Random sun_rng(seed, RandomStream::kSunNoise);
  Random tam_rng(seed, RandomStream::kTamNoise);
  Random prior_rng(seed, RandomStream::kPriorMeanAxis);

  // Initial state: q_BI(0) uniform on SO(3), ω(0) of norm initial_rate in a uniform direction.
  State x;
  x.q = initial_rng.unit_quaternion();
  x.omega = config.initial_rate * initial_rng.unit_vector();
  Eigen::Vector3d bias = Eigen::Vector3d::Constant(config.initial_bias);

  // Prior mean μ_A = exp(a e/2) q_BI(0): rotation angle e about a (S3 exp: angle 2|φ|).
  const S3 q0 = S3::from_coeffs(x.q);
  data.prior_attitude_mean = S3::exp(prior_rng.unit_vector() * (0.5 * config.prior_error)) * q0;

  const TimeGrid truth_grid(config.duration, config.truth_period);
  const TimeGrid sensor_grid(config.duration, config.sensor_period);
  data.truth.reserve(truth_grid.count());
  SensorReadings& readings = data.readings;
  readings.duration = config.duration;
  readings.sensor_period = config.sensor_period;
  readings.gyro.reserve(sensor_grid.count());
  readings.sun.reserve(sensor_grid.count());
  readings.tam.reserve(sensor_grid.count());

  const Dynamics dynamics(model.inertia);
  // Events (truth or sensor times) closer than this are one integration point.
  const double merge_tolerance = 1e-9 * std::min(config.truth_period, config.sensor_period);
  const double noise_density = model.torque_noise_density;  // √Q_d, N m/√s (Eq. 53)
  const double bias_walk = noise.gyro_bias_walk;             // σ_u, rad/s^{3/2} (Eq. 46b)

  std::size_t next_truth = 0, next_sensor = 0;
  double t = 0.0;
  const double infinity = std::numeric_limits<double>::infinity();
  while (next_truth < truth_grid.count() || next_sensor < sensor_grid.count()) {
    const double t_truth = next_truth < truth_grid.count() ? truth_grid.time(next_truth) : infinity;
    const double t_sensor = next_sensor < sensor_grid.count() ? sensor_grid.time(next_sensor) : infinity;
    const double t_event = std::min(t_truth, t_sensor);

    // Integrate from t to t_event in the fewest equal steps of at most max_step (up to a relative
    // 1e-12, so that round-off in span / max_step never adds a step); the step ends are
    // t + j (t_event − t)/n, the last one exactly t_event.
    const double span = t_event - t;
    if (span > 0.0) {
      const double ratio = span / config.max_step;
      const double n_real = std::max(1.0, std::ceil(ratio - 1e-12 * ratio));
      const auto n = static_cast<std::size_t>(n_real);
      double t_start = t;
      for (std::size_t j = 1; j <= n; ++j) {
        const double t_end = j == n ? t_event : t + static_cast<double>(j) * (span / n_real);
        const double h = t_end - t_start;
        // Process noise w ~ N(0, Q_d/h) held over the step; bias walk b ← b + σ_u √h ξ.
        const Eigen::Vector3d w = (noise_density / std::sqrt(h)) * process_rng.normal3();
        x = rk4_step(dynamics, x, h, model.torque(t_start), model.torque(t_start + 0.5 * h),
                     model.torque(t_end), w);
        bias += (bias_walk * std::sqrt(h)) * bias_rng.normal3();
        t_start = t_end;
      }
      t = t_event;
    }

    const bool record_truth = t_truth <= t_event + merge_tolerance;
    const bool record_sensor = t_sensor <= t_event + merge_tolerance;
    const S3 q = S3::from_coeffs(x.q);
    if (record_truth) {
      data.truth.push_back(TruthSample{t_truth, q, x.omega, bias});
      ++next_truth;
    }
    if (record_sensor) {
      // Eq. (46a): ϖ = ω + b + n_gω.
      readings.gyro.push_back(GyroReading{t_sensor, x.omega + bias + noise.gyro_rate * gyro_rng.normal3()});
      // Eq. (43) with h = identity, C_SB = 1: y = C(q) b_I + n.
      const Eigen::Vector3d sun_i = env.sun_direction_inertial(t_sensor);
      readings.sun.push_back(BearingReading{t_sensor, q.act(sun_i) + noise.sun * sun_rng.normal3(), sun_i});
      const Eigen::Vector3d field_i = env.magnetic_field_inertial(t_sensor);
      readings.tam.push_back(BearingReading{t_sensor, q.act(field_i) + noise.tam * tam_rng.normal3(), field_i});
      ++next_sensor;
    }
  }
  return data;
}

}  // namespace ctopt::spacecraft
