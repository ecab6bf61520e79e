// Fuzz target: ctopt::imu::read_imu_csv (ctopt/imu/csv.hpp). Property: the text either is a valid
// recording — and then write_imu_csv followed by read_imu_csv gives the same samples bit for bit —
// or the reader throws ctopt::ParseError naming the source. Anything else is a finding.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <string>
#include <string_view>

#include "ctopt/core/error.hpp"
#include "ctopt/imu/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
  ctopt::imu::ImuRecording rec;
  try {
    rec = ctopt::imu::read_imu_csv(in, "fuzz.csv");
  } catch (const ctopt::ParseError& e) {
    if (std::string_view(e.what()).find("fuzz.csv") == std::string_view::npos) std::abort();
    return 0;
  }
  std::ostringstream out;
  ctopt::imu::write_imu_csv(out, rec);
  std::istringstream back(out.str());
  const ctopt::imu::ImuRecording again = ctopt::imu::read_imu_csv(back, "written.csv");  // must not throw
  if (again.size() != rec.size()) std::abort();
  for (std::size_t k = 0; k < rec.size(); ++k) {
    const auto& a = rec.samples[k];
    const auto& b = again.samples[k];
    if (a.t != b.t || a.gyro != b.gyro || a.accel != b.accel || a.mag != b.mag) std::abort();
  }
  return 0;
}
