// The multiplicative extended Kalman filter (ctopt/spacecraft/mekf.hpp).
#include "ctopt/spacecraft/mekf.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/spacecraft/mekf_model.hpp"
#include "ctopt/spacecraft/sampled_trajectory.hpp"

namespace ctopt::spacecraft {

namespace {

using mekf::Matrix36d;
using mekf::Matrix6d;
using mekf::Vector6d;

/// Readings closer than this are at the same filter time, s.
constexpr double kTimeMatch = 1e-9;

bool in_interval(double t, double t_end) { return t >= 0.0 && t <= t_end + kTimeMatch; }

void check_positive(double value, const std::string& name) {
  if (!std::isfinite(value) || !(value > 0.0)) {
    throw InvalidArgument("MEKF: " + name + " = " + format_double(value) + ", expected a finite value > 0");
  }
}

template <class Reading>
bool any_reading_in(const std::vector<Reading>& list, double t_end) {
  return std::any_of(list.begin(), list.end(), [&](const Reading& r) { return in_interval(r.t, t_end); });
}

void check_settings(const SensorReadings& readings, const EstimatorSettings& s) {
  const double T = readings.duration;
  if (!std::isfinite(T) || !(T > 0.0)) {
    throw InvalidArgument("MEKF: duration = " + format_double(T) + " s, expected a finite value > 0");
  }
  if (s.sensors.num_bearing() == 0) {
    throw InvalidArgument(
        "MEKF: no bearing sensor, expected sun or tam among the sensors (the gyro alone cannot observe "
        "the attitude)");
  }
  const auto need = [&](bool used, bool present, const char* name) {
    if (used && !present) {
      throw InvalidArgument(std::string("MEKF: sensor ") + name + " is used but has no reading in [0, " +
                            format_double(T) + "] s");
    }
  };
  need(s.sensors.gyro, any_reading_in(readings.gyro, T), "gyro");
  need(s.sensors.sun, any_reading_in(readings.sun, T), "sun");
  need(s.sensors.tam, any_reading_in(readings.tam, T), "tam");
  if (s.sensors.sun) check_positive(s.noise.sun, "noise.sun");
  if (s.sensors.tam) check_positive(s.noise.tam, "noise.tam");
  check_positive(s.prior_attitude_sigma, "prior_attitude_sigma");
  if (s.sensors.gyro) {
    check_positive(readings.gyro_period_or_common(), readings.gyro_period > 0.0 ? "gyro_period" : "sensor_period");
    check_positive(s.noise.gyro_rate, "noise.gyro_rate");
    check_positive(s.noise.gyro_bias_walk, "noise.gyro_bias_walk");
    check_positive(s.prior_bias_sigma, "prior_bias_sigma");
    if (!all_finite(s.prior_bias_mean)) {
      throw InvalidArgument("MEKF: prior_bias_mean = " + format_values(s.prior_bias_mean) +
                            " rad/s, expected finite values");
    }
  } else {
    check_positive(s.model.torque_noise_density, "model.torque_noise_density");
    check_positive(s.prior_rate_sigma, "prior_rate_sigma");
    const Eigen::Matrix3d& inertia = s.model.inertia;
    const bool symmetric =
        (inertia - inertia.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * inertia.cwiseAbs().maxCoeff();
    if (!all_finite(inertia) || !symmetric || inertia.llt().info() != Eigen::Success) {
      throw InvalidArgument("MEKF: model.inertia = " + format_values(inertia) +
                            ", expected a finite symmetric positive-definite matrix (kg m^2)");
    }
    if (!std::isfinite(s.model.thruster_factor)) {
      throw InvalidArgument("MEKF: model.thruster_factor = " + format_double(s.model.thruster_factor) +
                            ", expected a finite value");
    }
  }
}

/// The filter times: every time of a used reading in [0, T], sorted, readings within kTimeMatch merged.
std::vector<double> filter_times(const SensorReadings& readings, const SensorSet& sensors) {
  std::vector<double> times;
  const auto add = [&](const auto& list) {
    for (const auto& r : list)
      if (in_interval(r.t, readings.duration)) times.push_back(r.t);
  };
  if (sensors.gyro) add(readings.gyro);
  if (sensors.sun) add(readings.sun);
  if (sensors.tam) add(readings.tam);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end(), [](double a, double b) { return b - a <= kTimeMatch; }),
              times.end());
  return times;
}

/// The filter's estimate: reference attitude, the additive part (b̂ or ω̂) and the covariance of
/// the error state.
struct FilterState {
  S3 attitude;
  Eigen::Vector3d additive = Eigen::Vector3d::Zero();
  Matrix6d covariance = Matrix6d::Zero();
};

/// One bearing update with reset (see mekf.hpp); "" on success, else why it failed.
std::string update(FilterState& x, const BearingReading& reading, double sigma) {
  const Matrix36d h = mekf::bearing_jacobian(x.attitude, reading.reference);
  const Eigen::Vector3d residual = reading.measured - x.attitude.act(reading.reference);
  const Matrix6d& p = x.covariance;
  const Eigen::Matrix<double, 6, 3> pht = p * h.transpose();
  const Eigen::Matrix3d r = (sigma * sigma) * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d s = h * pht + r;
  const Eigen::LLT<Eigen::Matrix3d> llt(s);
  if (!all_finite(s) || llt.info() != Eigen::Success)
    return "the innovation covariance H P H^T + R is not positive definite";
  const Eigen::Matrix<double, 6, 3> k = llt.solve(pht.transpose()).transpose();  // P Hᵀ S⁻¹ (S symmetric)
  const Vector6d dx = k * residual;
  if (!all_finite(dx)) return "the update is not finite";
  const Matrix6d a = Matrix6d::Identity() - k * h;
  const Matrix6d joseph = a * p * a.transpose() + k * r * k.transpose();
  x.covariance = 0.5 * (joseph + joseph.transpose());
  x.attitude = (mekf::rotation_exp(dx.head<3>()) * x.attitude).normalized();
  x.additive += dx.tail<3>();
  return "";
}

/// "" if the state is finite and the covariance positive definite, else why not.
std::string health(const FilterState& x) {
  if (!all_finite(x.attitude.coeffs()) || !all_finite(x.additive)) return "the state is not finite";
  if (!all_finite(x.covariance)) return "the covariance is not finite";
  if (Eigen::LLT<Matrix6d>(x.covariance).info() != Eigen::Success) return "the covariance is not positive definite";
  return "";
}

}  // namespace

EstimateResult MekfEstimator::estimate(const SensorReadings& input, const EstimatorSettings& settings) const {
  const auto start = std::chrono::steady_clock::now();
  // Non-finite readings and repeated times left out (or rejected), unsorted ones rejected: a
  // left-out bearing is no update, a left-out gyro reading holds the previous rate (propagate only).
  const ScreenedReadings screened(input, settings.sensors, settings.bad_readings, "MEKF");
  const SensorReadings& readings = screened.readings();
  check_settings(readings, settings);  // after screening: a used sensor must keep a reading
  if (!std::isfinite(settings.uncertainty_window) || settings.uncertainty_window < 0.0 ||
      settings.uncertainty_samples < 1) {
    throw InvalidArgument("MEKF: uncertainty_window = " + format_double(settings.uncertainty_window) +
                          " s, uncertainty_samples = " + std::to_string(settings.uncertainty_samples) +
                          ", expected a finite window >= 0 (0 = no covariance) and at least 1 sample");
  }
  const SensorSet& used = settings.sensors;
  const bool gyro_form = used.gyro;
  const std::vector<double> times = filter_times(readings, used);
  // The filter times where P_δθ is kept (ctopt/spacecraft/attitude_covariance.hpp).
  const std::vector<double> covariance_times =
      settings.uncertainty_window > 0.0
          ? uncertainty_sample_times(readings, used, readings.duration, settings.uncertainty_window,
                                     settings.uncertainty_samples)
          : std::vector<double>{};
  std::vector<AttitudeCovarianceSample> covariance;
  std::size_t next_covariance = 0;

  FilterState x;
  x.attitude = settings.prior_attitude_mean;
  const double sa = settings.prior_attitude_sigma;
  x.covariance.topLeftCorner<3, 3>() = (sa * sa) * Eigen::Matrix3d::Identity();
  if (gyro_form) {
    x.additive = settings.prior_bias_mean;
    const double sb = settings.prior_bias_sigma;
    x.covariance.bottomRightCorner<3, 3>() = (sb * sb) * Eigen::Matrix3d::Identity();
  } else {
    x.additive.setZero();  // ω̂(0) = 0
    const double sr = settings.prior_rate_sigma;
    x.covariance.bottomRightCorner<3, 3>() = (sr * sr) * Eigen::Matrix3d::Identity();
  }
  // σ_v² = σ_g² · period: the per-reading σ at the gyro's period as a rate-noise density.
  const double sigma_v = gyro_form ? settings.noise.gyro_rate * std::sqrt(readings.gyro_period_or_common()) : 0.0;
  const double sigma_u = settings.noise.gyro_bias_walk;
  const mekf::DynamicsPropagation dynamics(settings.model);

  std::vector<double> out_times;
  std::vector<S3> out_attitudes;
  std::vector<Eigen::Vector3d> out_rates;
  out_times.reserve(times.size());
  out_attitudes.reserve(times.size());
  out_rates.reserve(times.size());
  std::size_t next_gyro = 0, next_sun = 0, next_tam = 0;
  std::size_t rate_gyro = 0;  // the latest gyro reading at or before the current filter time
  while (next_gyro < readings.gyro.size() && readings.gyro[next_gyro].t < 0.0) ++next_gyro;
  double t = 0.0;
  std::string failure;
  try {
    for (const double tk : times) {
      // Propagate from t to tk.
      if (tk > t) {
        mekf::Propagation p;
        if (gyro_form) {
          // The gyro reading at the start of the step: the latest at or before t (the first one if none).
          const std::vector<GyroReading>& gyro = readings.gyro;
          while (next_gyro + 1 < gyro.size() && gyro[next_gyro + 1].t <= t + kTimeMatch) ++next_gyro;
          Eigen::Vector3d rate = gyro[next_gyro].rate;
          if (hold_ == GyroHold::kMeanReading && next_gyro + 1 < gyro.size() &&
              std::abs(gyro[next_gyro + 1].t - tk) <= kTimeMatch)
            rate = 0.5 * (rate + gyro[next_gyro + 1].rate);
          p = mekf::propagate_gyro(x.attitude, rate - x.additive, tk - t, sigma_v, sigma_u);
        } else {
          p = dynamics.step(x.attitude, x.additive, t, tk - t);
          x.additive = p.omega;
        }
        x.attitude = p.attitude;
        x.covariance = p.transition * x.covariance * p.transition.transpose() + p.process_noise;
        x.covariance = 0.5 * (x.covariance + x.covariance.transpose());
        t = tk;
      }
      // Update with every used bearing reading at tk, sun before TAM.
      const auto process = [&](const std::vector<BearingReading>& list, std::size_t& next, double sigma) {
        while (next < list.size() && list[next].t < tk - kTimeMatch) ++next;
        for (; failure.empty() && next < list.size() && list[next].t <= tk + kTimeMatch; ++next)
          failure = update(x, list[next], sigma);
      };
      if (used.sun) process(readings.sun, next_sun, settings.noise.sun);
      if (used.tam) process(readings.tam, next_tam, settings.noise.tam);
      if (failure.empty()) failure = health(x);
      if (!failure.empty()) {
        failure += " at t = " + format_double(tk) + " s";
        break;
      }
      out_times.push_back(tk);
      out_attitudes.push_back(x.attitude);
      if (gyro_form) {
        const std::vector<GyroReading>& gyro = readings.gyro;
        while (rate_gyro + 1 < gyro.size() && gyro[rate_gyro + 1].t <= tk + kTimeMatch) ++rate_gyro;
        out_rates.push_back(gyro[rate_gyro].rate - x.additive);
      } else {
        out_rates.push_back(x.additive);
      }
      while (next_covariance < covariance_times.size() && covariance_times[next_covariance] < tk - kTimeMatch)
        ++next_covariance;
      if (next_covariance < covariance_times.size() && std::abs(covariance_times[next_covariance] - tk) <= kTimeMatch)
        covariance.push_back({tk, x.covariance.topLeftCorner<3, 3>()});
    }
  } catch (const InvalidArgument& e) {  // a non-finite state reached S3 (exp, project)
    failure = std::string("numerical failure after t = ") + format_double(t) + " s: " + e.what();
  } catch (const DomainError& e) {
    failure = std::string("numerical failure after t = ") + format_double(t) + " s: " + e.what();
  }

  EstimateResult result;
  if (!out_times.empty())
    result.trajectory = std::make_shared<SampledTrajectory>(std::move(out_times), std::move(out_attitudes));
  result.sample_rates = std::move(out_rates);
  result.converged = failure.empty();
  if (result.converged) result.attitude_covariance = std::move(covariance);
  if (settings.uncertainty_window > 0.0 && result.attitude_covariance.empty())
    result.covariance_message = failure.empty() ? "no filter time in the uncertainty window" : "the filter failed";
  result.message = failure.empty() ? "filtered " + std::to_string(times.size()) + " times (" +
                                         (gyro_form ? "gyro" : "dynamics") + " form)"
                                   : "MEKF failed: " + failure;
  result.data = screened.report;
  if (result.data.total() > 0) result.message += "; " + result.data.summary();
  result.iterations = 1;
  result.final_cost = 0.0;
  result.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace ctopt::spacecraft
