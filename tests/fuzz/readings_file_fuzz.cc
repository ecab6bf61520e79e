// Fuzz target: the readings-file reader of `ctopt attitude estimate` (ctopt/spacecraft/readings_file.hpp)
// and the join of one file into SensorReadings (ctopt/spacecraft/telemetry.hpp). The first byte
// picks the kind (gyro, sun, tam) and the policy (skip, reject); the rest is the file. Properties:
//   - the text parses, or parse_*_file throws ctopt::ParseError whose message starts with the source;
//   - a parsed file has finite readings with strictly increasing times (more than 1e-9 s apart),
//     sun/TAM vectors of non-zero length, and rows = kept + skipped + 0 (no other row is lost);
//     with kReject nothing is skipped;
//   - written back at full precision it parses again (kReject) to the same readings bit for bit;
//   - screening the readings (ctopt/spacecraft/screening.hpp, kReject) finds nothing, and joining
//     the file as the only bearing sensor gives SensorReadings or ctopt::InvalidArgument.
// Anything else (another exception, a NaN that got through, a lost row) is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/spacecraft/readings_file.hpp"
#include "ctopt/spacecraft/screening.hpp"
#include "ctopt/spacecraft/telemetry.hpp"

namespace {

namespace sc = ctopt::spacecraft;

void check_source(const ctopt::ParseError& e) {
  if (std::string_view(e.what()).substr(0, 8) != "fuzz.csv") std::abort();
}

void check_report(const sc::ReadingsFileReport& r, std::size_t kept, sc::BadDataPolicy policy) {
  if (static_cast<std::size_t>(r.rows) != kept + static_cast<std::size_t>(r.skipped())) std::abort();
  if (policy == sc::BadDataPolicy::kReject && r.skipped() != 0) std::abort();
  if (kept >= 2 && !(r.period > 0.0)) std::abort();
}

template <class Reading>
void check_times(const std::vector<Reading>& readings) {
  for (std::size_t k = 0; k < readings.size(); ++k) {
    if (!std::isfinite(readings[k].t)) std::abort();
    if (k > 0 && !(readings[k].t - readings[k - 1].t > 1e-9)) std::abort();
  }
}

/// Appends ",a0,a1,a2" at full precision.
void append(std::string& s, const Eigen::Vector3d& a) {
  for (int i = 0; i < 3; ++i) {
    s.push_back(',');
    s.append(ctopt::format_double(a(i)));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto kind = static_cast<sc::ReadingsFileKind>(data[0] % 3);
  const auto policy = (data[0] / 3) % 2 == 0 ? sc::BadDataPolicy::kSkip : sc::BadDataPolicy::kReject;
  const std::string_view text(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (kind == sc::ReadingsFileKind::kGyro) {
    sc::GyroFile f;
    try {
      f = sc::parse_gyro_file(text, "fuzz.csv", policy);
    } catch (const ctopt::ParseError& e) {
      check_source(e);
      return 0;
    }
    check_report(f.report, f.readings.size(), policy);
    check_times(f.readings);
    std::string written(sc::readings_file_header(kind));
    written.push_back('\n');
    for (const sc::GyroReading& g : f.readings) {
      if (!g.rate.allFinite()) std::abort();
      written.append(ctopt::format_double(g.t));
      append(written, g.rate);
      written.push_back('\n');
    }
    const sc::GyroFile again = sc::parse_gyro_file(written, "written.csv", sc::BadDataPolicy::kReject);
    if (again.readings.size() != f.readings.size()) std::abort();
    for (std::size_t k = 0; k < f.readings.size(); ++k)
      if (again.readings[k].t != f.readings[k].t || again.readings[k].rate != f.readings[k].rate) std::abort();
    return 0;
  }
  sc::BearingFile f;
  try {
    f = sc::parse_bearing_file(text, kind, "fuzz.csv", policy);
  } catch (const ctopt::ParseError& e) {
    check_source(e);
    return 0;
  }
  check_report(f.report, f.readings.size(), policy);
  check_times(f.readings);
  std::string written(sc::readings_file_header(kind));
  written.push_back('\n');
  for (const sc::BearingReading& b : f.readings) {
    if (!b.measured.allFinite() || !b.reference.allFinite()) std::abort();
    if (b.measured.isZero(0.0) || b.reference.isZero(0.0)) std::abort();
    written.append(ctopt::format_double(b.t));
    append(written, b.measured);
    append(written, b.reference);
    written.push_back('\n');
  }
  const sc::BearingFile again = sc::parse_bearing_file(written, kind, "written.csv", sc::BadDataPolicy::kReject);
  if (again.readings.size() != f.readings.size()) std::abort();
  for (std::size_t k = 0; k < f.readings.size(); ++k)
    if (again.readings[k].t != f.readings[k].t || again.readings[k].measured != f.readings[k].measured ||
        again.readings[k].reference != f.readings[k].reference)
      std::abort();
  try {
    const bool sun = kind == sc::ReadingsFileKind::kSun;
    const sc::Telemetry t = sc::assemble_telemetry(nullptr, sun ? &f : nullptr, sun ? nullptr : &f);
    if (!(t.readings.duration > 0.0) || !(t.readings.sensor_period > 0.0)) std::abort();
    const sc::ScreenedReadings screened(t.readings, t.sensors, sc::BadDataPolicy::kReject, "fuzz");
    if (screened.report.total() != 0) std::abort();
  } catch (const ctopt::InvalidArgument& e) {
    if (std::string_view(e.what()).empty()) std::abort();
  }
  return 0;
}
