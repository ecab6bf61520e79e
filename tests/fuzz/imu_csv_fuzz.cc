// Fuzz target: ctopt::imu::read_imu_csv (ctopt/imu/csv.hpp) and the screening of what it reads
// (ctopt/imu/screening.hpp), under both bad-sample policies. Properties:
//   - kReject (the reader's default): the text is a recording whose times increase strictly and
//     whose numbers are all finite — write_imu_csv then read_imu_csv gives the same samples bit for
//     bit, and screening it finds nothing — or read_imu_csv throws ctopt::ParseError naming the source.
//   - kSkip (ctopt imu's default): read_imu_csv gives a recording (non-finite numbers and repeated
//     times let through) or throws ParseError naming the source; screening it then gives a recording
//     with strictly increasing times and only finite numbers, a report whose dropped indices count
//     the dropped samples, or throws ctopt::InvalidArgument.
// Anything else (another exception, a NaN left in a screened recording, ...) is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <string_view>

#include "ctopt/core/error.hpp"
#include "ctopt/imu/csv.hpp"
#include "ctopt/imu/screening.hpp"

namespace {

using ctopt::imu::BadDataPolicy;
using ctopt::imu::ImuRecording;

bool all_finite(const ImuRecording& rec) {
  for (const auto& s : rec.samples)
    if (!std::isfinite(s.t) || !s.gyro.allFinite() || !s.accel.allFinite() || !s.mag.allFinite()) return false;
  return true;
}

bool strictly_increasing(const ImuRecording& rec) {
  for (std::size_t k = 1; k < rec.size(); ++k)
    if (!(rec.samples[k].t > rec.samples[k - 1].t)) return false;
  return true;
}

/// read_imu_csv, or false after checking that a ParseError names the source.
bool read(const std::string& text, BadDataPolicy policy, ImuRecording& rec) {
  std::istringstream in(text);
  try {
    rec = ctopt::imu::read_imu_csv(in, "fuzz.csv", policy);
    return true;
  } catch (const ctopt::ParseError& e) {
    if (std::string_view(e.what()).find("fuzz.csv") == std::string_view::npos) std::abort();
    return false;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);

  ImuRecording rec;
  if (read(text, BadDataPolicy::kReject, rec)) {
    if (!all_finite(rec) || !strictly_increasing(rec)) std::abort();
    std::ostringstream out;
    ctopt::imu::write_imu_csv(out, rec);
    std::istringstream back(out.str());
    const ImuRecording again = ctopt::imu::read_imu_csv(back, "written.csv");  // must not throw
    if (again.size() != rec.size()) std::abort();
    for (std::size_t k = 0; k < rec.size(); ++k) {
      const auto& a = rec.samples[k];
      const auto& b = again.samples[k];
      if (a.t != b.t || a.gyro != b.gyro || a.accel != b.accel || a.mag != b.mag) std::abort();
    }
    const ctopt::imu::ScreenedRecording screened(rec, BadDataPolicy::kReject);  // nothing to find
    if (screened.report.total() != 0) std::abort();
  }

  ImuRecording loose;
  if (!read(text, BadDataPolicy::kSkip, loose)) return 0;
  try {
    const ctopt::imu::ScreenedRecording screened(loose, BadDataPolicy::kSkip);
    const ImuRecording& clean = screened.recording();
    if (!all_finite(clean) || !strictly_increasing(clean)) std::abort();
    if (clean.size() + screened.report.dropped.size() != loose.size()) std::abort();
  } catch (const ctopt::InvalidArgument& e) {
    if (std::string_view(e.what()).empty()) std::abort();
  }
  return 0;
}
