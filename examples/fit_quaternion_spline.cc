// examples/fit_quaternion_spline.cc — fit a unit-quaternion (S3) B-spline to noisy orientation
// samples and query the attitude and the body angular velocity ω_b at a few times.
//
// The fit is the initialization fit of the seed paper's Section III.G (ctopt/spline/fit.hpp): sign
// association of the quaternions, a linear least-squares fit of an ordinary B-spline in the four
// quaternion coordinates with an acceleration penalty, projection of every control point onto the
// unit sphere. No solver is involved; the result is a LieSpline<S3, 4> whose ω_b(t) is Eq. (36).
//
// Conventions (docs/CONVENTIONS.md): q = q_BI maps inertial coordinates to body coordinates, stored
// [x, y, z, w] (scalar last); S3::exp(φ) rotates by the angle 2|φ|. Units: s, rad, rad/s.
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include <ctopt/lie/s3.hpp>
#include <ctopt/spline/fit.hpp>
#include <ctopt/spline/knot_sequence.hpp>
#include <ctopt/spline/lie_spline.hpp>

using ctopt::S3;

namespace {

// The true motion: the body spins about the inertial z axis at 0.3 rad/s while nodding about its
// own x axis, R_IB(t) = Rz(ψ(t)) Rx(φ(t)) with ψ = 0.3 t and φ = 0.4 sin(0.5 t). The attitude is
// q_BI with C(q_BI) = R_IBᵀ, and Ṙ_IB = R_IB ω_b^× gives ω_b = Rx(φ)ᵀ ψ̇ e_z + φ̇ e_x.
struct Truth {
  S3 q;                     // q_BI(t)
  Eigen::Vector3d omega_b;  // body angular velocity, rad/s
};
Truth truth(double t) {
  const double psi_dot = 0.3, phi = 0.4 * std::sin(0.5 * t), phi_dot = 0.2 * std::cos(0.5 * t);
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d R_IB = Eigen::AngleAxisd(psi_dot * t, Eigen::Vector3d::UnitZ()).toRotationMatrix() * Rx;
  return {S3::from_rotation_matrix(R_IB.transpose()),
          Rx.transpose() * (psi_dot * Eigen::Vector3d::UnitZ()) + phi_dot * Eigen::Vector3d::UnitX()};
}

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

void print_vector(const char* label, const Eigen::VectorXd& v) {
  std::printf("%s", label);
  for (Eigen::Index i = 0; i < v.size(); ++i) std::printf(" %+.5f", v(i));
  std::printf("\n");
}

}  // namespace

int main() {
  // 1. Noisy orientation samples at 10 Hz over 20 s: q̃ = exp(½ n) q_true with a rotation-vector
  //    error n ~ N(0, σ² 1), σ = 0.01 rad (S3::exp rotates by 2|φ|, hence the ½). Every third sample
  //    has its sign flipped: q and −q are the same rotation, and the fit must cope with that.
  const double sigma = 0.01;
  std::mt19937 rng(42);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<double> times;
  std::vector<S3> samples;
  for (int k = 0; k <= 200; ++k) {
    const double t = 0.1 * k;
    const Eigen::Vector3d n(noise(rng), noise(rng), noise(rng));
    S3 q = S3::exp(0.5 * n) * truth(t).q;
    if (k % 3 == 0) q = S3::from_coeffs(-q.coeffs());
    times.push_back(t);
    samples.push_back(q);
  }
  double sample_error_sq = 0.0;  // how far the samples are from the truth, for comparison below
  for (std::size_t k = 0; k < samples.size(); ++k)
    sample_error_sq += std::pow(ctopt::rotation_angle_between(samples[k], truth(times[k]).q), 2);
  const double sample_rms = std::sqrt(sample_error_sq / static_cast<double>(samples.size()));
  std::printf("input: %zu orientation samples on [0, 20] s, noise %.3f rad per axis (RMS error %.3f deg), "
              "every third sign-flipped\n", samples.size(), sigma, deg(sample_rms));

  // 2. The knots: order 4 (cubic), uniform spacing 0.5 s, valid range starting at 0 and covering 20 s.
  const ctopt::KnotSequence knots = ctopt::KnotSequence::uniform(0.0, 20.0, 0.5, 4);
  std::printf("spline: order %d, %d knots, %d control vertices, valid on [%g, %g] s\n", knots.order(),
              knots.num_knots(), knots.num_control_vertices(), knots.t_min(), knots.t_max());

  // 3. The fit. The acceleration penalty λ weighs ∫‖g̈‖² dt against the squared sample errors; its
  //    scale depends on the units of time, the sampling rate and the noise (the default 1e4 is the
  //    paper's, used by the spacecraft module for 1 Hz, hours-long data). Here λ = 0.3 smooths the
  //    noise without flattening the motion: RMS errors 0.27° and 0.009 rad/s, against 0.43° and
  //    0.032 rad/s for λ = 0 (the spline follows the noise) and 1.8° and 0.034 rad/s for λ = 10
  //    (the nodding is flattened).
  ctopt::FitOptions options;
  options.acceleration_penalty = 0.3;
  const ctopt::LieSpline<S3, 4> spline = ctopt::fit_spline<S3, 4>(knots, times, samples, options);

  // 4. Query the spline: the attitude value(t) and ω_b(t) (Eq. 36), against the truth.
  std::printf("\nq_BI [x y z w] and omega_b [rad/s], fitted and true:\n");
  for (const double t : {1.0, 4.25, 9.5, 13.7, 19.0}) {
    const S3 q = spline.value(t);
    const Eigen::Vector3d w = spline.angular_velocity_body(t);
    const Truth tr = truth(t);
    // q and −q are the same rotation: show the true quaternion with the fitted one's sign.
    const Eigen::Vector4d q_true = tr.q.coeffs().dot(q.coeffs()) < 0 ? Eigen::Vector4d(-tr.q.coeffs()) : tr.q.coeffs();
    const double angle_error = ctopt::rotation_angle_between(q, tr.q);  // rad, sign-invariant
    const double omega_error = (w - tr.omega_b).norm();
    std::printf("t = %5.2f s\n", t);
    print_vector("  fitted q:", q.coeffs());
    print_vector("  true q:  ", q_true);
    print_vector("  fitted w:", w);
    print_vector("  true w:  ", tr.omega_b);
    std::printf("  attitude error %.4f deg, omega error %.5f rad/s\n", deg(angle_error), omega_error);
  }

  // 5. The check, over the whole valid range (every 0.05 s): the fitted attitude must be much closer
  //    to the truth than the samples are (it averages them), and ω_b, which no sample measures, must
  //    be right to within 0.02 rad/s RMS (about 5% of the rates).
  double angle_sq = 0.0, omega_sq = 0.0;
  int n = 0;
  for (double t = knots.t_min(); t <= knots.t_max(); t += 0.05, ++n) {
    angle_sq += std::pow(ctopt::rotation_angle_between(spline.value(t), truth(t).q), 2);
    omega_sq += (spline.angular_velocity_body(t) - truth(t).omega_b).squaredNorm();
  }
  const double angle_rms = std::sqrt(angle_sq / n), omega_rms = std::sqrt(omega_sq / n);
  const bool ok = angle_rms < 0.5 * sample_rms && omega_rms < 0.02;
  std::printf("\nRMS over [0, 20] s: attitude error %.3f deg (limit: half the samples' %.3f deg), "
              "omega error %.4f rad/s (limit 0.02): %s\n",
              deg(angle_rms), deg(sample_rms), omega_rms, ok ? "OK" : "FAILED");
  return ok ? 0 : 1;
}
