// Madgwick's gradient-descent orientation filter in ctopt's conventions (ctopt/imu/filter_baseline.hpp).
#include "ctopt/imu/filter_baseline.hpp"

#include <cmath>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"

namespace ctopt::imu {

namespace {

/// Conjugate q̄ = K q of an ambient quaternion.
Eigen::Vector4d conjugate(const Eigen::Vector4d& q) { return Eigen::Vector4d(-q(0), -q(1), -q(2), q(3)); }

/// Accumulates Jᵀ f for one direction (see header).
Eigen::Vector4d gradient(const Eigen::Vector4d& q, const Eigen::Vector3d& d, const Eigen::Vector3d& s) {
  const Eigen::Vector4d p(d(0), d(1), d(2), 0.0);
  const Eigen::Vector4d qbar = conjugate(q);
  // C(q) d = W (q ⊗ p ⊗ q̄), f = C(q) d − s.
  const Eigen::Vector3d f = S3::algebra_product(S3::algebra_product(q, p), qbar).head<3>() - s;
  // J = W [(p ⊗ q̄)^R + (q ⊗ p)^L K].
  Eigen::Matrix4d k = Eigen::Matrix4d::Identity();
  k.topLeftCorner<3, 3>() *= -1.0;
  const Eigen::Matrix4d jq = S3::right_matrix(S3::algebra_product(p, qbar)) +
                             S3::left_matrix(S3::algebra_product(q, p)) * k;
  return jq.topRows<3>().transpose() * f;
}

/// The shortest rotation q with C(q)(0, 0, 1) = up (unit): [e_z × up; 1 + e_z·up] normalized; a
/// half turn about x when up points down.
S3 shortest_tilt(const Eigen::Vector3d& up) {
  const double c = 1.0 + up.z();
  if (c < 1e-12) return S3::from_coeffs(Eigen::Vector4d(1.0, 0.0, 0.0, 0.0));
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ().cross(up);
  return S3::project(Eigen::Vector4d(axis(0), axis(1), axis(2), c));
}

/// The horizontal part of `mag` (unit) relative to `up` (unit), if it has one.
bool horizontal_north(const Eigen::Vector3d& mag, const Eigen::Vector3d& up, Eigen::Vector3d& north) {
  const double norm = mag.norm();
  if (!(norm > 0.0)) return false;
  north = mag / norm - (mag.dot(up) / norm) * up;
  const double h = north.norm();
  if (h < 1e-9) return false;
  north /= h;
  return true;
}

}  // namespace

void MadgwickSettings::validate() const {
  if (!(std::isfinite(beta) && beta >= 0.0))
    throw InvalidArgument("MadgwickSettings: beta = " + format_double(beta) + ", expected a finite gain >= 0 (1/s)");
  if (!(std::isfinite(zeta) && zeta >= 0.0))
    throw InvalidArgument("MadgwickSettings: zeta = " + format_double(zeta) + ", expected a finite gain >= 0 (1/s)");
}

Eigen::Vector4d madgwick_gradient(const S3& q, const Eigen::Vector3d& reference_E, const Eigen::Vector3d& measured_S) {
  return gradient(q.coeffs(), reference_E, measured_S);
}

S3 attitude_from_gravity_and_field(const Eigen::Vector3d& accel, const Eigen::Vector3d& mag, bool use_magnetometer) {
  if (!all_finite(accel) || !(accel.norm() > 0.0))
    throw InvalidArgument("attitude_from_gravity_and_field: accelerometer reading " + format_values(accel) +
                          " has no direction, expected a finite non-zero specific force");
  if (use_magnetometer && !all_finite(mag))
    throw InvalidArgument("attitude_from_gravity_and_field: magnetometer reading " + format_values(mag) +
                          " is not finite, expected a finite field");
  const Eigen::Vector3d up = accel.normalized();
  Eigen::Vector3d north;
  if (!use_magnetometer || !horizontal_north(mag, up, north)) return shortest_tilt(up);
  // C(q) maps E to S, so its columns are east, north and up in sensor coordinates (ENU: e = n × u).
  Eigen::Matrix3d c;
  c.col(0) = north.cross(up);
  c.col(1) = north;
  c.col(2) = up;
  return S3::from_rotation_matrix(c, 1e-9);
}

MadgwickEstimate madgwick_filter(const ImuRecording& input, const MadgwickSettings& settings) {
  const ScreenedRecording screened(input, settings.bad_samples);  // bad samples skipped or rejected
  const ImuRecording& recording = screened.recording();
  validate_recording(recording);
  settings.validate();
  const std::vector<ImuSample>& samples = recording.samples;
  const bool use_mag = settings.use_magnetometer;
  MadgwickEstimate est;
  est.data = screened.report;
  est.attitude.reserve(samples.size());
  est.gyro_bias.reserve(samples.size());

  S3 q;
  if (settings.initial_attitude) {
    q = *settings.initial_attitude;
  } else {
    try {
      q = attitude_from_gravity_and_field(samples[0].accel, samples[0].mag, use_mag);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(std::string("madgwick_filter: cannot start at sample 0 (t = ") + format_double(samples[0].t) +
                            " s): " + e.what());
    }
  }
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  double dip_sum = 0.0;
  int dip_count = 0;
  const auto record = [&](const S3& qk, const ImuSample& s) {
    est.attitude.push_back(qk);
    est.gyro_bias.push_back(bias);
    if (!use_mag) return;
    const double norm = s.mag.norm();
    if (!(norm > 0.0)) return;
    const Eigen::Vector3d h = qk.inverse().act(s.mag / norm);  // the measured field in E
    dip_sum += std::atan2(-h.z(), std::hypot(h.x(), h.y()));
    ++dip_count;
  };
  record(q, samples[0]);

  for (std::size_t k = 1; k < samples.size(); ++k) {
    const ImuSample& s = samples[k];
    const double dt = s.t - samples[k - 1].t;
    if (dt > kMadgwickRestartGap) {  // a gap: restart from this sample's gravity and field (see header)
      try {
        q = attitude_from_gravity_and_field(s.accel, s.mag, use_mag);
        record(q, s);
        continue;
      } catch (const InvalidArgument&) {
        // no attitude from this sample's readings: propagate as usual
      }
    }
    const Eigen::Vector3d omega = 0.5 * (samples[k - 1].gyro + s.gyro) - bias;
    const Eigen::Vector4d qp = (S3::exp(-0.5 * dt * omega) * q).coeffs();

    Eigen::Vector4d grad = Eigen::Vector4d::Zero();
    const double a_norm = s.accel.norm();
    if (a_norm > 0.0) grad += gradient(qp, Eigen::Vector3d::UnitZ(), s.accel / a_norm);
    const double m_norm = s.mag.norm();
    if (use_mag && m_norm > 0.0) {
      const Eigen::Vector3d m = s.mag / m_norm;
      const Eigen::Vector3d h = S3::algebra_product(S3::algebra_product(conjugate(qp), Eigen::Vector4d(m(0), m(1), m(2), 0.0)), qp).head<3>();
      const double horizontal = std::hypot(h.x(), h.y());
      if (horizontal > 1e-9) grad += gradient(qp, Eigen::Vector3d(0.0, horizontal, h.z()), m);
    }
    Eigen::Vector4d next = qp;
    // At the minimum the gradient is round-off, which the normalization would blow up to a full
    // step of β Δt: below kRoundOff there is no step.
    constexpr double kRoundOff = 1e-12;
    const double g_norm = grad.norm();
    if (g_norm > kRoundOff) {
      const Eigen::Vector4d step = grad / g_norm;
      next -= settings.beta * dt * step;
      if (settings.zeta > 0.0) {
        const Eigen::Vector3d omega_error = -2.0 * S3::algebra_product(step, conjugate(qp)).head<3>();
        bias += settings.zeta * dt * omega_error;
      }
    }
    q = S3::project(next);
    record(q, s);
  }
  est.dip_angle = dip_count > 0 ? dip_sum / dip_count : 0.0;
  return est;
}

}  // namespace ctopt::imu
