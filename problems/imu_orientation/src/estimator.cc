// estimate_orientation (ctopt/imu/estimator.hpp): windows, initialization, blending (docs/IMU.md).
#include <algorithm>
#include <cmath>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/imu/estimator.hpp"
#include "ctopt/imu/initialization.hpp"
#include "ctopt/imu/residuals.hpp"
#include "window_problem.hpp"

namespace ctopt::imu {

namespace detail {

double accel_sigma(const ImuSettings& s, double accel_norm, double gravity) {
  if (!(s.accel_norm_tolerance > 0.0) || !(gravity > 0.0)) return s.accel_noise;
  return s.accel_noise * (1.0 + std::abs(accel_norm - gravity) / (s.accel_norm_tolerance * gravity));
}

WindowSolution solve_window(int order, const WindowInput& input, const ImuSettings& settings) {
  switch (order) {
    case 3: return solve_window_order<3>(input, settings);
    case 4: return solve_window_order<4>(input, settings);
    case 5: return solve_window_order<5>(input, settings);
    case 6: return solve_window_order<6>(input, settings);
    default: break;
  }
  throw InvalidArgument("IMU window problem: order " + std::to_string(order) + ", expected an order in " +
                        std::to_string(ImuSettings::kMinOrder) + " ... " + std::to_string(ImuSettings::kMaxOrder));
}

}  // namespace detail

namespace {

/// Sample-index ranges [first, last] of the windows (see docs/IMU.md, "Windows").
struct WindowRange {
  std::size_t first = 0, last = 0;
};

std::vector<WindowRange> plan_windows(const ImuRecording& rec, const ImuSettings& s) {
  const std::vector<ImuSample>& x = rec.samples;
  const double t0 = x.front().t, total = rec.duration();
  if (total <= s.window_length) return {WindowRange{0, x.size() - 1}};
  const double advance = s.window_length - s.window_overlap;
  const int n = static_cast<int>(std::ceil((total - s.window_length) / advance - 1e-9)) + 1;
  const double step = (total - s.window_length) / (n - 1);
  std::vector<WindowRange> out;
  const auto by_time = [](const ImuSample& a, double t) { return a.t < t; };
  for (int i = 0; i < n; ++i) {
    const double a = t0 + i * step, b = i + 1 == n ? x.back().t : a + s.window_length;
    auto first = static_cast<std::size_t>(std::lower_bound(x.begin(), x.end(), a - 1e-9, by_time) - x.begin());
    auto last = static_cast<std::size_t>(std::lower_bound(x.begin(), x.end(), b + 1e-9, by_time) - x.begin());
    last = last == 0 ? 0 : last - 1;
    if (i + 1 == n) last = x.size() - 1;
    first = std::min(first, x.size() - 2);
    out.push_back({first, std::max(last, first + 1)});
  }
  return out;
}

/// Median ‖a‖ over the non-zero accelerometer samples (0 if none).
double median_accel_norm(std::span<const ImuSample> samples) {
  std::vector<double> v;
  v.reserve(samples.size());
  for (const ImuSample& x : samples) {
    const double a = x.accel.norm();
    if (a > 0.0) v.push_back(a);
  }
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

/// Mean accelerometer and magnetometer vectors over the first 0.1 s (at least one sample).
std::pair<Eigen::Vector3d, Eigen::Vector3d> initial_vectors(std::span<const ImuSample> samples) {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), m = Eigen::Vector3d::Zero();
  std::size_t k = 0;
  for (; k < samples.size() && (k == 0 || samples[k].t - samples.front().t <= 0.1); ++k) {
    a += samples[k].accel;
    m += samples[k].mag;
  }
  return {a / static_cast<double>(k), m / static_cast<double>(k)};
}

/// The smoothstep weight 3u² − 2u³ of the blend, u ∈ [0, 1].
double smoothstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * (3.0 - 2.0 * u);
}

/// Blend of q_old towards q_new by weight w in the tangent space: exp(w log(q_new q_old⁻¹)) q_old.
S3 blend(const S3& q_old, const S3& q_new, double w) {
  S3 d = q_new * q_old.inverse();
  if (d.w() < 0.0) d = S3::project(-d.coeffs());
  return S3::project((S3::exp(w * d.log()) * q_old).coeffs());
}

/// Gain of the complementary correction of the initial attitude sequence, rad/s.
constexpr double kInitialGain = 1.0;
/// σ of the carried-over priors at the start of a window after the first (docs/IMU.md).
constexpr double kCarryAttitudeSigma = 0.02;  // rad
constexpr double kCarryBiasFraction = 0.1;    // × initial_bias_sigma
constexpr double kCarryDipSigma = 0.02;       // rad
/// σ of the first window's attitude prior on the TRIAD solution (weak: it only fixes the gauge of
/// the heading, which is unobservable without the magnetometer).
constexpr double kFirstAttitudeSigma = 1.0;  // rad

}  // namespace

OrientationEstimate estimate_orientation(const ImuRecording& input, const ImuSettings& settings,
                                         const ProgressCallback& progress) {
  const ScreenedRecording screened(input, settings.bad_samples);  // bad samples skipped or rejected
  const ImuRecording& recording = screened.recording();
  validate_recording(recording);
  settings.validate();
  const ImuSettings& s = settings;
  const std::vector<ImuSample>& x = recording.samples;
  const std::size_t n = x.size();
  const double rate = static_cast<double>(n - 1) / recording.duration();
  const int bearing_step = std::max(1, static_cast<int>(std::lround(rate / s.bearing_rate)));
  const std::vector<WindowRange> windows = plan_windows(recording, s);

  OrientationEstimate out;
  out.data = screened.report;
  out.attitude.resize(n);
  out.gyro_bias.resize(n);
  out.converged = true;
  double dip_sum = 0.0, dip = 0.0;
  std::size_t filled = 0;  // samples [0, filled) hold an estimate
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const WindowRange w = windows[i];
    detail::WindowInput in;
    in.samples = std::span<const ImuSample>(x.data() + w.first, w.last - w.first + 1);
    in.first_index = w.first;
    in.bearing_step = bearing_step;
    in.gyro_sigma = s.gyro_noise_density * std::sqrt(rate);
    in.gravity = median_accel_norm(in.samples);
    S3 q0;
    Eigen::Vector3d b0 = Eigen::Vector3d::Zero();
    if (i == 0) {
      const auto [a, m] = initial_vectors(in.samples);
      q0 = triad_attitude(a, m, s.use_magnetometer);
      dip = s.use_magnetometer ? dip_angle(a, m) : 0.0;
      in.prior_attitude_sigma = kFirstAttitudeSigma;
      in.prior_bias_sigma = s.initial_bias_sigma;
      in.dip_prior = false;
    } else {
      q0 = out.attitude[w.first];
      b0 = out.gyro_bias[w.first];
      in.prior_attitude_sigma = kCarryAttitudeSigma;
      in.prior_bias_sigma = kCarryBiasFraction * s.initial_bias_sigma;
      in.dip_prior = true;
      in.prior_dip_sigma = kCarryDipSigma;
    }
    in.initial_attitude = integrate_attitude(in.samples, q0, b0, dip, s.use_magnetometer, kInitialGain);
    in.initial_bias = b0;
    in.initial_dip = dip;
    in.prior_attitude = q0;
    in.prior_bias = b0;
    const detail::WindowSolution sol = detail::solve_window(s.order, in, s);
    out.iterations += sol.iterations;
    out.converged = out.converged && sol.converged;
    dip = sol.dip;
    dip_sum += sol.dip;

    // Join: smooth blend over the overlap [w.first, filled − 1], then the new window alone.
    const std::size_t overlap_end = filled;  // one past the last sample of the previous estimate
    const double ta = x[w.first].t, tb = overlap_end > w.first ? x[overlap_end - 1].t : ta;
    for (std::size_t k = w.first; k <= w.last; ++k) {
      const std::size_t j = k - w.first;
      if (k < overlap_end) {
        const double wgt = tb > ta ? smoothstep((x[k].t - ta) / (tb - ta)) : 1.0;
        out.attitude[k] = blend(out.attitude[k], sol.attitude[j], wgt);
        out.gyro_bias[k] = (1.0 - wgt) * out.gyro_bias[k] + wgt * sol.bias[j];
      } else {
        out.attitude[k] = sol.attitude[j];
        out.gyro_bias[k] = sol.bias[j];
      }
    }
    filled = std::max(filled, w.last + 1);
    ++out.windows;
    if (progress) progress(out.windows, static_cast<int>(windows.size()));
  }
  out.dip_angle = s.use_magnetometer ? dip_sum / static_cast<double>(windows.size()) : 0.0;

  // Downweighted bearings at the joined solution: whitened residual beyond the robust scale. Each
  // sample is counted once (by the last window that starts at or before it).
  const Eigen::Vector3d field = earth_field_direction(out.dip_angle);
  for (std::size_t i = 0; i < windows.size(); ++i) {
    const std::size_t from = i == 0 ? 0 : windows[i].first, to = windows[i].last;
    const double g = median_accel_norm(std::span<const ImuSample>(x.data() + from, to - from + 1));
    for (std::size_t k = from; k <= to; ++k) {
      if (i + 1 < windows.size() && k >= windows[i + 1].first) break;  // counted by the next window
      if (k % static_cast<std::size_t>(bearing_step) != 0) continue;
      const Eigen::Matrix3d c = out.attitude[k].rotation_matrix();
      const double a = x[k].accel.norm();
      if (a > 0.0 && (x[k].accel / a - c * earth_up()).norm() / detail::accel_sigma(s, a, g) > s.accel_loss_scale) {
        ++out.downweighted_accel;
      }
      const double m = x[k].mag.norm();
      if (s.use_magnetometer && m > 0.0 && (x[k].mag / m - c * field).norm() / s.mag_noise > s.mag_loss_scale) {
        ++out.downweighted_mag;
      }
    }
  }
  return out;
}

}  // namespace ctopt::imu
