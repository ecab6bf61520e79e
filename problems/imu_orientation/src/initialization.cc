// TRIAD attitude, dip and complementary gyro integration (ctopt/imu/initialization.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include <Eigen/Geometry>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/imu/initialization.hpp"
#include "ctopt/imu/residuals.hpp"

namespace ctopt::imu {

S3 triad_attitude(const Eigen::Vector3d& accel, const Eigen::Vector3d& mag, bool use_magnetometer) {
  if (!(accel.norm() > 0.0) || !accel.allFinite()) {
    throw InvalidArgument("triad_attitude: accelerometer vector " + format_values(accel) +
                          ", expected a finite non-zero vector");
  }
  const Eigen::Vector3d up = accel.normalized();
  if (!use_magnetometer) {
    // Smallest rotation taking u_E to up: C u_E = up.
    return S3::from_rotation_matrix(Eigen::Quaterniond::FromTwoVectors(earth_up(), up).toRotationMatrix());
  }
  const Eigen::Vector3d east_raw = mag.cross(up);
  if (!(east_raw.norm() > 1e-9 * std::max(mag.norm(), 1e-300)) || !mag.allFinite()) {
    throw InvalidArgument("triad_attitude: magnetometer vector " + format_values(mag) +
                          " is zero or parallel to the accelerometer vector " + format_values(accel) +
                          ", expected a field with a horizontal component");
  }
  const Eigen::Vector3d east = east_raw.normalized();
  const Eigen::Vector3d north = up.cross(east);
  Eigen::Matrix3d c;
  c.col(0) = east;
  c.col(1) = north;
  c.col(2) = up;
  return S3::from_rotation_matrix(c);
}

double dip_angle(const Eigen::Vector3d& accel, const Eigen::Vector3d& mag) {
  if (!(accel.norm() > 0.0) || !(mag.norm() > 0.0)) return 0.0;
  const double s = -accel.normalized().dot(mag.normalized());
  return std::asin(std::clamp(s, -1.0, 1.0));
}

std::vector<S3> integrate_attitude(std::span<const ImuSample> samples, const S3& q0, const Eigen::Vector3d& bias,
                                   double dip, bool use_magnetometer, double gain) {
  std::vector<S3> out;
  out.reserve(samples.size());
  if (samples.empty()) return out;
  const Eigen::Vector3d field = earth_field_direction(dip);
  const auto correction = [&](const ImuSample& x, const S3& q) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    if (gain <= 0.0) return c;
    const Eigen::Matrix3d r = q.rotation_matrix();
    if (x.accel.norm() > 0.0) c += x.accel.normalized().cross(r * earth_up());
    if (use_magnetometer && x.mag.norm() > 0.0) c += x.mag.normalized().cross(r * field);
    return Eigen::Vector3d(gain * c);
  };
  S3 q = q0;
  out.push_back(q);
  for (std::size_t k = 0; k + 1 < samples.size(); ++k) {
    const double h = samples[k + 1].t - samples[k].t;
    const Eigen::Vector3d w = 0.5 * (samples[k].gyro + samples[k + 1].gyro) - bias + correction(samples[k], q);
    q = S3::project((S3::exp(-0.5 * h * w) * q).coeffs());
    out.push_back(q);
  }
  return out;
}

namespace {

/// Zero-phase second-order Butterworth low-pass (forward and backward pass) of time constant tau
/// (cut-off √2/(2π tau), the convention of VQF's tau_acc) at the sample period ts, applied to each
/// component of x in place. Each pass starts in the steady state of its first value (no transient).
template <int N>
void butterworth_filtfilt(std::vector<Eigen::Matrix<double, N, 1>>& x, double tau, double ts) {
  if (x.size() < 2) return;
  const double fc = std::numbers::sqrt2 / (2.0 * std::numbers::pi * tau);
  const double k = std::tan(std::numbers::pi * std::min(fc * ts, 0.49));
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k * k);
  const double b0 = k * k * norm, b1 = 2.0 * b0, b2 = b0;
  const double a1 = 2.0 * (k * k - 1.0) * norm, a2 = (1.0 - std::numbers::sqrt2 * k + k * k) * norm;
  const auto pass = [&](auto begin, auto end) {
    using V = Eigen::Matrix<double, N, 1>;
    V z1 = (1.0 - b0) * *begin, z2 = (b2 - a2) * *begin;  // steady state at the first value
    for (auto it = begin; it != end; ++it) {
      const V in = *it;
      const V y = b0 * in + z1;
      z1 = b1 * in - a1 * y + z2;
      z2 = b2 * in - a2 * y;
      *it = y;
    }
  };
  pass(x.begin(), x.end());
  pass(x.rbegin(), x.rend());
}

/// Zero-phase first-order low-pass (exponential smoothing forward and backward, time constant tau),
/// started at the first (last) value.
template <int N>
void exponential_filtfilt(std::vector<Eigen::Matrix<double, N, 1>>& x, double tau, double ts) {
  if (x.size() < 2) return;
  const double k = 1.0 - std::exp(-ts / tau);
  const auto pass = [&](auto begin, auto end) {
    Eigen::Matrix<double, N, 1> y = *begin;
    for (auto it = begin; it != end; ++it) {
      y += k * (*it - y);
      *it = y;
    }
  };
  pass(x.begin(), x.end());
  pass(x.rbegin(), x.rend());
}

double mean_period(std::span<const ImuSample> x) {
  return (x.back().t - x.front().t) / static_cast<double>(x.size() - 1);
}

bool has_reading(const Eigen::Vector3d& v) { return v.squaredNorm() > 0.0; }

/// Widens the true flags of `flags` by `radius` samples on either side.
void dilate(std::vector<bool>& flags, std::size_t radius) {
  if (radius == 0) return;
  const std::vector<bool> in = flags;
  std::size_t last_true = SIZE_MAX;  // distance bookkeeping: forward pass then backward pass
  for (std::size_t k = 0; k < in.size(); ++k) {
    if (in[k]) last_true = k;
    if (last_true != SIZE_MAX && k - last_true <= radius) flags[k] = true;
  }
  last_true = SIZE_MAX;
  for (std::size_t k = in.size(); k-- > 0;) {
    if (in[k]) last_true = k;
    if (last_true != SIZE_MAX && last_true - k <= radius) flags[k] = true;
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

std::vector<bool> detect_rest(std::span<const ImuSample> samples) {
  const std::size_t n = samples.size();
  std::vector<bool> rest(n, false);
  if (n < 2) return rest;
  const double ts = mean_period(samples);
  std::vector<Eigen::Vector3d> g(n), a(n);
  for (std::size_t k = 0; k < n; ++k) {
    g[k] = samples[k].gyro;
    a[k] = samples[k].accel;
  }
  std::vector<Eigen::Vector3d> gl = g, al = a;
  butterworth_filtfilt<3>(gl, kRestFilterTau, ts);
  butterworth_filtfilt<3>(al, kRestFilterTau, ts);
  std::vector<bool> quiet(n);
  for (std::size_t k = 0; k < n; ++k) {
    quiet[k] = has_reading(a[k]) && (g[k] - gl[k]).norm() < kRestGyroThreshold &&
               (a[k] - al[k]).norm() < kRestAccelThreshold && gl[k].cwiseAbs().maxCoeff() < kRestMaxRate;
  }
  for (std::size_t k = 0; k < n;) {  // keep the quiet stretches of at least kRestMinDuration
    if (!quiet[k]) {
      ++k;
      continue;
    }
    std::size_t j = k;
    while (j < n && quiet[j]) ++j;
    if (samples[j - 1].t - samples[k].t >= kRestMinDuration)
      for (std::size_t i = k; i < j; ++i) rest[i] = true;
    k = j;
  }
  return rest;
}

std::vector<Eigen::Vector3d> rest_bias(std::span<const ImuSample> samples, const std::vector<bool>& rest) {
  const std::size_t n = samples.size();
  if (rest.size() != n) {
    throw InvalidArgument("rest_bias: " + std::to_string(rest.size()) + " rest flags for " + std::to_string(n) +
                          " samples, expected one per sample");
  }
  std::vector<double> times;
  std::vector<Eigen::Vector3d> means;
  for (std::size_t k = 0; k < n;) {
    if (!rest[k]) {
      ++k;
      continue;
    }
    std::size_t j = k;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    while (j < n && rest[j]) sum += samples[j++].gyro;
    times.push_back(0.5 * (samples[k].t + samples[j - 1].t));
    means.push_back(sum / static_cast<double>(j - k));
    k = j;
  }
  std::vector<Eigen::Vector3d> out(n, Eigen::Vector3d::Zero());
  if (times.empty()) return out;
  std::size_t s = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = samples[k].t;
    while (s + 1 < times.size() && times[s + 1] <= t) ++s;
    if (t <= times.front()) {
      out[k] = means.front();
    } else if (s + 1 >= times.size()) {
      out[k] = means.back();
    } else {
      const double w = (t - times[s]) / (times[s + 1] - times[s]);
      out[k] = (1.0 - w) * means[s] + w * means[s + 1];
    }
  }
  return out;
}

MagneticDisturbance detect_magnetic_disturbance(std::span<const ImuSample> samples, std::span<const S3> attitude,
                                                double norm_tolerance, double dip_tolerance) {
  const std::size_t n = samples.size();
  if (attitude.size() != n) {
    throw InvalidArgument("detect_magnetic_disturbance: " + std::to_string(attitude.size()) + " attitudes for " +
                          std::to_string(n) + " samples, expected one per sample");
  }
  MagneticDisturbance out;
  out.disturbed.assign(n, true);
  if (n < 2) return out;
  std::vector<Eigen::Vector3d> field(n);
  for (std::size_t k = 0; k < n; ++k) field[k] = attitude[k].rotation_matrix().transpose() * samples[k].mag;
  butterworth_filtfilt<3>(field, 0.05, mean_period(samples));
  std::vector<double> norms, dips;
  std::vector<double> norm_k(n, 0.0), dip_k(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    if (!has_reading(samples[k].mag)) continue;
    norm_k[k] = field[k].norm();
    dip_k[k] = std::atan2(-field[k](2), field[k].head<2>().norm());
    norms.push_back(norm_k[k]);
    dips.push_back(dip_k[k]);
  }
  if (norms.empty()) return out;
  out.reference_norm = median(norms);
  out.reference_dip = median(dips);
  for (std::size_t k = 0; k < n; ++k) {
    out.disturbed[k] = !has_reading(samples[k].mag) ||
                       std::abs(norm_k[k] / out.reference_norm - 1.0) > norm_tolerance ||
                       std::abs(dip_k[k] - out.reference_dip) > dip_tolerance;
  }
  dilate(out.disturbed, static_cast<std::size_t>(std::lround(0.5 / mean_period(samples))));
  return out;
}

int estimate_magnetometer_delay(std::span<const ImuSample> samples, GyroTiming timing, int max_samples) {
  const std::size_t n = samples.size();
  if (n < 2 || max_samples <= 0) return 0;
  const double ts = mean_period(samples);
  const auto horizon = static_cast<std::size_t>(std::max(3L, std::lround(0.1 / ts)));
  const auto d_max = static_cast<std::size_t>(max_samples);
  std::vector<S3> steps(n - 1);
  for (std::size_t j = 0; j + 1 < n; ++j) {
    steps[j] = S3::exp(-0.5 * (samples[j + 1].t - samples[j].t) * step_rate(samples, j, timing));
  }
  std::vector<std::size_t> starts;
  for (std::size_t k = d_max; k + horizon < n; k += 7) {
    if (samples[k].gyro.norm() > 0.5 && has_reading(samples[k].mag) && has_reading(samples[k + horizon].mag))
      starts.push_back(k);
  }
  if (starts.size() < 200) return 0;
  int best = 0;
  double best_error = 0.0;
  for (std::size_t d = 0; d <= d_max; ++d) {
    std::vector<double> errors;
    errors.reserve(starts.size());
    for (const std::size_t k : starts) {
      S3 p;
      for (std::size_t j = k - d; j < k + horizon - d; ++j) p = steps[j] * p;
      const Eigen::Vector3d predicted = p.rotation_matrix() * samples[k].mag.normalized();
      const Eigen::Vector3d measured = samples[k + horizon].mag.normalized();
      errors.push_back(std::atan2(predicted.cross(measured).norm(), predicted.dot(measured)));
    }
    const double e = median(std::move(errors));
    if (d == 0 || e < best_error) {
      best = static_cast<int>(d);
      best_error = e;
    }
  }
  return best;
}

OrientationFilterResult orientation_filter(std::span<const ImuSample> samples, const OrientationFilterSettings& s) {
  const std::size_t n = samples.size();
  if (n < 2) throw InvalidArgument("orientation_filter: " + std::to_string(n) + " samples, expected at least two");
  if (!(s.tau_accel > 0.0) || !(s.tau_mag > 0.0)) {
    throw InvalidArgument("orientation_filter: tau_accel = " + format_double(s.tau_accel) + " s, tau_mag = " +
                          format_double(s.tau_mag) + " s, expected time constants > 0");
  }
  const double ts = mean_period(samples);
  OrientationFilterResult out;
  out.rest = detect_rest(samples);
  out.bias = rest_bias(samples, out.rest);

  // Strapdown q_SI and the specific force in I.
  std::vector<S3> q_si(n);
  std::vector<Eigen::Vector3d> f(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      const double h = samples[k].t - samples[k - 1].t;
      q_si[k] = S3::project((S3::exp(-0.5 * h * (step_rate(samples, k - 1, s.timing) - out.bias[k])) * q_si[k - 1]).coeffs());
    }
    f[k] = q_si[k].rotation_matrix().transpose() * samples[k].accel;  // zero stays zero
  }
  // Missing readings: hold the previous specific force (a zero would pull the low-pass to zero).
  for (std::size_t k = 1; k < n; ++k)
    if (!has_reading(f[k])) f[k] = f[k - 1];
  for (std::size_t k = n - 1; k-- > 0;)
    if (!has_reading(f[k])) f[k] = f[k + 1];
  butterworth_filtfilt<3>(f, s.tau_accel, ts);

  // Tilt: C_SE = C_SI C_IE with C_IE u_E = the low-passed up direction in I.
  std::vector<S3> tilt(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d up = has_reading(f[k]) ? Eigen::Vector3d(f[k].normalized()) : earth_up();
    const S3 q_ie = S3::from_rotation_matrix(Eigen::Quaterniond::FromTwoVectors(earth_up(), up).toRotationMatrix());
    tilt[k] = q_si[k] * q_ie;
  }
  std::vector<ImuSample> compensated;  // the field at the gyro's time (estimate_magnetometer_delay)
  compensated.assign(samples.begin(), samples.end());
  for (std::size_t k = 0; k < n; ++k) compensated[k].mag = delay_compensated_field(samples, k, s.mag_delay_samples, s.timing);
  out.field = detect_magnetic_disturbance(compensated, tilt, s.mag_norm_tolerance, s.mag_dip_tolerance);
  if (!s.use_magnetometer) {
    // I is the sensor frame at the start, so the first tilt is the smallest rotation taking up onto the
    // low-passed specific force: zero heading at the start, as triad_attitude without the magnetometer.
    out.attitude = std::move(tilt);
    return out;
  }
  // Heading: the field's horizontal direction in the tilt frame, weighted by the disturbance flags.
  std::vector<Eigen::Vector2d> u(n, Eigen::Vector2d::Zero());
  std::size_t used = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (out.field.disturbed[k]) continue;
    const Eigen::Vector3d m = tilt[k].rotation_matrix().transpose() * compensated[k].mag;
    if (m.head<2>().norm() > 0.0) {
      u[k] = m.head<2>().normalized();
      ++used;
    }
  }
  if (used == 0) {  // every sample disturbed: use them all rather than none
    for (std::size_t k = 0; k < n; ++k) {
      const Eigen::Vector3d m = tilt[k].rotation_matrix().transpose() * compensated[k].mag;
      if (m.head<2>().norm() > 0.0) u[k] = m.head<2>().normalized();
    }
  }
  exponential_filtfilt<2>(u, s.tau_mag, ts);
  out.attitude.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double psi = u[k].norm() > 0.0 ? std::atan2(u[k](0), u[k](1)) : 0.0;  // field heading in the tilt frame
    out.attitude[k] = tilt[k] * S3::exp(Eigen::Vector3d(0.0, 0.0, -0.5 * psi));   // C_SE = C_SE6 R_z(−ψ)
  }
  return out;
}

}  // namespace ctopt::imu
