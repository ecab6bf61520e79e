// ImuSettings::consumer_mems / validate (ctopt/imu/settings.hpp).
#include <cmath>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/imu/settings.hpp"

namespace ctopt::imu {

ImuSettings ImuSettings::consumer_mems() {
  // Every value is justified in docs/IMU.md ("Defaults").
  ImuSettings s;
  s.gyro_noise_density = 2e-4;   // rad/s/√Hz ≈ 0.011 °/s/√Hz
  s.gyro_bias_walk = 1e-4;       // rad/s/√s, includes slow thermal drift
  s.accel_noise = 0.01;          // rad
  s.mag_noise = 0.02;            // rad
  s.initial_bias_sigma = 0.05;   // rad/s ≈ 3 °/s zero-rate offset
  s.order = 4;
  s.knot_spacing = 0.05;         // s
  s.bias_knot_spacing = 2.0;     // s
  s.use_magnetometer = true;
  s.loss = RobustLoss::kCauchy;
  s.accel_loss_scale = 3.0;
  s.mag_loss_scale = 3.0;
  s.accel_norm_tolerance = 0.05;
  s.bearing_rate = 25.0;         // Hz
  s.window_length = 60.0;        // s
  s.window_overlap = 5.0;        // s
  s.max_iterations = 20;
  s.threads = 1;
  return s;
}

namespace {
[[noreturn]] void reject(const char* field, const std::string& value, const std::string& expected) {
  throw InvalidArgument(std::string("ImuSettings: ") + field + " = " + value + ", expected " + expected);
}
void check_positive(const char* field, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) reject(field, format_double(v), "a finite value > 0");
}
void check_non_negative(const char* field, double v) {
  if (!std::isfinite(v) || v < 0.0) reject(field, format_double(v), "a finite value >= 0");
}
}  // namespace

void ImuSettings::validate() const {
  check_positive("gyro_noise_density", gyro_noise_density);
  check_positive("gyro_bias_walk", gyro_bias_walk);
  check_positive("accel_noise", accel_noise);
  check_positive("mag_noise", mag_noise);
  check_positive("initial_bias_sigma", initial_bias_sigma);
  if (order < kMinOrder || order > kMaxOrder) {
    reject("order", std::to_string(order),
           "a spline order in " + std::to_string(kMinOrder) + " ... " + std::to_string(kMaxOrder) +
               " (the orders instantiated by the IMU module)");
  }
  check_positive("knot_spacing", knot_spacing);
  check_positive("bias_knot_spacing", bias_knot_spacing);
  if (loss != RobustLoss::kNone && loss != RobustLoss::kHuber && loss != RobustLoss::kCauchy) {
    reject("loss", std::to_string(static_cast<int>(loss)), "none, huber or cauchy");
  }
  check_positive("accel_loss_scale", accel_loss_scale);
  check_positive("mag_loss_scale", mag_loss_scale);
  check_non_negative("accel_norm_tolerance", accel_norm_tolerance);
  check_positive("bearing_rate", bearing_rate);
  check_positive("window_length", window_length);
  if (!std::isfinite(window_overlap) || window_overlap < 0.0 || !(window_overlap < window_length)) {
    reject("window_overlap", format_double(window_overlap),
           "a finite value in [0, window_length = " + format_double(window_length) + ") s");
  }
  if (!(knot_spacing < window_length)) {
    reject("knot_spacing", format_double(knot_spacing),
           "a spacing below window_length = " + format_double(window_length) + " s");
  }
  if (!(bias_knot_spacing <= window_length)) {
    reject("bias_knot_spacing", format_double(bias_knot_spacing),
           "a spacing of at most window_length = " + format_double(window_length) + " s");
  }
  if (max_iterations < 1) reject("max_iterations", std::to_string(max_iterations), "at least 1");
  if (threads < 1) reject("threads", std::to_string(threads), "at least 1");
}

}  // namespace ctopt::imu
