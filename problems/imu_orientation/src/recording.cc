// validate_recording (ctopt/imu/recording.hpp).
#include <cmath>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/imu/recording.hpp"

namespace ctopt::imu {

namespace {
std::string where(std::size_t k, double t) {
  return "IMU recording: sample " + std::to_string(k) + " (t = " + format_double(t) + " s)";
}
void check_finite(const Eigen::Vector3d& v, const char* triad, std::size_t k, double t) {
  if (!v.allFinite()) {
    throw InvalidArgument(where(k, t) + " has " + triad + " = " + format_values(v) + ", expected finite values");
  }
}
}  // namespace

void validate_recording(const ImuRecording& recording) {
  const std::vector<ImuSample>& s = recording.samples;
  if (s.size() < 2) {
    throw InvalidArgument("IMU recording: " + std::to_string(s.size()) + " sample(s), expected at least two");
  }
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double t = s[k].t;
    if (!std::isfinite(t)) {
      throw InvalidArgument("IMU recording: sample " + std::to_string(k) + " has t = " + format_double(t) +
                            ", expected a finite time");
    }
    check_finite(s[k].gyro, "gyro", k, t);
    check_finite(s[k].accel, "accel", k, t);
    check_finite(s[k].mag, "mag", k, t);
    if (k > 0 && !(t > s[k - 1].t)) {
      throw InvalidArgument(where(k, t) + " follows t = " + format_double(s[k - 1].t) +
                            " s, expected strictly increasing times");
    }
  }
}

}  // namespace ctopt::imu
