/// \file
/// ctopt/imu/filter_baseline.hpp — Madgwick's gradient-descent orientation filter, the baseline the
/// batch estimator (ctopt/imu/estimator.hpp) is compared with.
///
///      const ImuRecording rec = read_imu_csv_file("walk.csv");
///      MadgwickSettings ms;            // beta = 0.041, no bias compensation, with magnetometer
///      const MadgwickEstimate f = madgwick_filter(rec, ms);
///      f.attitude[k]                   // q_SE at rec.samples[k].t, [ε; η]
///
/// Madgwick, Harrison, Vaidyanathan, "Estimation of IMU and MARG orientation using a gradient descent
/// algorithm", IEEE ICORR 2011 (and Madgwick's 2010 report), rederived here in ctopt's conventions
/// (docs/IMU.md, "Filter baseline"): q = q_SE maps East-North-Up earth coordinates to sensor
/// coordinates, C_SE = C(q) of the seed paper's Eq. (32), Hamilton product, coefficients [ε; η].
///
///      * Kinematics. Ċ_SE = −ω_S^× C_SE gives q̇ = −½ (V ω_S) ⊗ q. Over a sample interval the filter
///        steps exactly with the mean corrected rate: q⁻ = exp(−Δt/4 (ω_{k−1} + ω_k)) ⊗ q_{k−1} with
///        ω = ϖ − b̂ and exp of Eq. (33) (rotation angle 2|φ|).
///      * Objective. For a reference direction d_E and its measurement s_S (both unit),
///        f(q) = C(q) d_E − s_S, with C(q) d = W(q ⊗ V d ⊗ q̄) and the ambient Jacobian
///        J = ∂f/∂q = W [(V d ⊗ q̄)^R + (q ⊗ V d)^L K], K = diag(−1, −1, −1, 1) (q̄ = K q, Eq. 28).
///        Gravity: d_E = (0, 0, 1) (up), s = a/|a| (at rest the accelerometer reads +g along up).
///        Earth field: s = m/|m| and, as in Madgwick's magnetic distortion compensation, the reference
///        b_E = (0, √(h_x² + h_y²), h_z) built from h = C(q)ᵀ s, the measured field in E: its heading
///        is north (y) by definition and its dip is the measured one, so the magnetometer only corrects
///        the heading and a wrong dip does not tilt the estimate.
///      * Update. ∇ = Σ Jᵀ f over the used sensors at q⁻; q_k = (q⁻ − β Δt ∇/|∇|) / |·|, no step when
///        |∇| < 1e-12 (round-off at the minimum, which the normalization would turn into a full step). A sample whose accelerometer (magnetometer) reading is zero, or whose field is
///        parallel to gravity, gives no term for that sensor.
///      * Gyro bias (optional, ζ > 0): the rate error the step stands for, ω_ε = W(−2 ∇̂ ⊗ q̄), drives
///        b̂ ← b̂ + ζ Δt ω_ε (Madgwick's drift compensation; b̂ starts at zero).
///      * Start. Without settings.initial_attitude the filter starts at attitude_from_gravity_and_field
///        of the first sample (tilt from gravity, heading from the field), so there is no start
///        transient; attitude[0] is that attitude.
///      * Gaps. After a gap longer than kMadgwickRestartGap with no samples (a logger or a sensor bus
///        that stopped) the motion in between is unknown and one propagation step over it is
///        meaningless; the filter restarts at attitude_from_gravity_and_field of the sample after
///        the gap (if its accelerometer and, with the magnetometer, its field give an attitude;
///        otherwise it propagates). Clean recordings at ≥ 1 Hz have no such gap.
///
/// Without the magnetometer the heading is the initial one carried by the gyro (unobservable).
///
/// Units: β in 1/s (a rate of the unit quaternion; the correction turns at most 2β rad/s), ζ in
/// 1/s (bias rate in rad/s² per rad/s of ω_ε). Madgwick's rule of thumb β = √(3/4) ω̃_β with ω̃_β
/// the gyro's error, in rad/s; the default 0.041 is the value his ICORR paper found best for MARG.
#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "ctopt/imu/recording.hpp"
#include "ctopt/imu/screening.hpp"
#include "ctopt/lie/s3.hpp"

namespace ctopt::imu {

/// A gap between consecutive samples longer than this restarts madgwick_filter (see header), s.
inline constexpr double kMadgwickRestartGap = 1.0;

/// Options of madgwick_filter (see header for the units).
struct MadgwickSettings {
  double beta = 0.041;                ///< gradient-step gain β, 1/s, >= 0 (0: gyro integration only)
  double zeta = 0.0;                  ///< gyro-bias gain ζ, 1/s, >= 0 (0: no bias compensation)
  bool use_magnetometer = true;       ///< false: the IMU-only filter (gravity only; heading from the gyro)
  std::optional<S3> initial_attitude; ///< q_SE at the first sample; default: from the first sample's readings
  /// Non-finite values and repeated times: skip (a dropped sample or a zeroed triad is no
  /// correction: propagate only) or reject (ctopt/imu/screening.hpp).
  BadDataPolicy bad_samples = BadDataPolicy::kSkip;

  /// Throws ctopt::InvalidArgument naming the field and value if β or ζ is negative or not finite.
  void validate() const;
};

/// The result of madgwick_filter.
struct MadgwickEstimate {
  std::vector<S3> attitude;                ///< q_SE at each sample of the screened recording
  std::vector<Eigen::Vector3d> gyro_bias;  ///< the bias estimate b̂ at each sample, rad/s (zero for ζ = 0)
  double dip_angle = 0.0;                  ///< mean dip of the measured field in E, rad (0 without magnetometer)
  ImuDataReport data;                      ///< the bad readings skipped (settings.bad_samples = kSkip)
};

/// Runs the filter over the recording (see header) after screening it with settings.bad_samples.
/// Throws ctopt::InvalidArgument for unsorted times, bad samples under kReject, a screened recording
/// that fails validate_recording, settings that fail validate, or (without initial_attitude) a
/// first sample with a zero accelerometer reading.
MadgwickEstimate madgwick_filter(const ImuRecording& recording, const MadgwickSettings& settings);

/// The attitude q_SE whose "up" C(q)(0, 0, 1) is accel/|accel| and, with use_magnetometer and a
/// field not parallel to gravity, whose north C(q)(0, 1, 0) is the field's horizontal part; else
/// the heading of the shortest rotation taking (0, 0, 1) to the measured up. Throws
/// ctopt::InvalidArgument naming the reading if accel is zero or not finite (or mag, when used).
S3 attitude_from_gravity_and_field(const Eigen::Vector3d& accel, const Eigen::Vector3d& mag, bool use_magnetometer);

/// Jᵀ f of the header for one reference direction d_E and measured direction s_S (both unit): the
/// ambient gradient of ½|C(q) d_E − s_S|² at q (coefficients [ε; η]).
Eigen::Vector4d madgwick_gradient(const S3& q, const Eigen::Vector3d& reference_E, const Eigen::Vector3d& measured_S);

}  // namespace ctopt::imu
