/// \file
/// ctopt/imu/csv.hpp — reading an IMU recording from CSV and writing an orientation estimate as CSV.
///
///      const ImuRecording rec = read_imu_csv_file("walk.csv");           // throws ctopt::ParseError
///      const OrientationEstimate est = estimate_orientation(rec, ImuSettings::consumer_mems());
///      std::ofstream out("attitude.csv");
///      write_orientation_csv(out, rec, est.attitude);
///
/// Input layout (docs/IMU.md, "Command line"): a header row, exactly
///
///        t,gx,gy,gz,ax,ay,az,mx,my,mz
///
/// then one row per sample: the time t in s, the gyro ϖ in rad/s, the accelerometer's specific force
/// a in m/s², the magnetic field m in any unit, all in the sensor frame S (ctopt/imu/recording.hpp).
///
///      * Lines may end in CRLF; spaces and tabs around a field (or the header's names) are ignored;
///        blank lines (only spaces) are skipped anywhere.
///      * Numbers are decimal or exponent form ("1.5", "-2e-3", a leading '+' accepted), read with
///        std::from_chars: the whole field must be the number ("1,5", "0x10", "1.5abc" are rejected).
///      * Every row needs exactly 10 finite numbers, and t must increase strictly from row to row
///        (with BadDataPolicy::kSkip: non-finite numbers and repeated times pass, see read_imu_csv).
///
/// A wrong header, an empty input, a header without rows, fewer than two samples, or any bad row
/// raise one ctopt::ParseError. For bad rows the message names the source and lists EVERY bad line
/// (up to kMaxReportedLines of them, then "... and N more bad lines") with its line number (1 = the
/// header) and what was found and expected, so that a file can be fixed in one pass.
///
/// Output layout: a header row `t,qx,qy,qz,qw`, then one row per sample with q = q_SE, the orientation
/// mapping East-North-Up earth coordinates to sensor coordinates, in the paper's order [ε; η] =
/// [x, y, z, w] (ctopt/lie/s3.hpp); every number printed with %.17g (round-trip precision).
/// write_imu_csv writes a recording in the input layout (same precision), so that
/// read_imu_csv(write_imu_csv(rec)) == rec exactly.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <string>
#include <vector>

#include "ctopt/imu/recording.hpp"
#include "ctopt/imu/screening.hpp"
#include "ctopt/lie/s3.hpp"

namespace ctopt::imu {

/// The header row of the input CSV.
inline constexpr const char* kImuCsvHeader = "t,gx,gy,gz,ax,ay,az,mx,my,mz";
/// The header row of the orientation CSV.
inline constexpr const char* kOrientationCsvHeader = "t,qx,qy,qz,qw";
/// At most this many bad lines are listed in one ParseError message (the rest are counted).
inline constexpr std::size_t kMaxReportedLines = 20;

/// Reads a recording in the layout of the header from `in`; `source_name` (e.g. the file name)
/// starts every error message. Throws ctopt::ParseError naming the source, every bad line (number,
/// content, expectation), or a wrong header (found and expected), an empty input, no rows or a
/// single sample. With bad_samples = kReject (the default) the result passes validate_recording.
/// With kSkip a field that is a non-finite number ("nan", "inf", "1e999") is read as NaN/inf and a
/// row may repeat the previous row's time: these are bad readings for the estimators' screening
/// (ctopt/imu/screening.hpp), not malformed text; a time before the previous row's is still a bad
/// line ("expected non-decreasing times"), and so is everything else above.
ImuRecording read_imu_csv(std::istream& in, const std::string& source_name,
                          BadDataPolicy bad_samples = BadDataPolicy::kReject);

/// Opens `path` and reads it with read_imu_csv (errors name the path); throws ctopt::ParseError if
/// the file cannot be opened.
ImuRecording read_imu_csv_file(const std::string& path, BadDataPolicy bad_samples = BadDataPolicy::kReject);

/// Writes `recording` in the input layout (header, %.17g numbers): the inverse of read_imu_csv.
void write_imu_csv(std::ostream& out, const ImuRecording& recording);

/// Writes the header `t,qx,qy,qz,qw` and one row per sample: rec.samples[k].t and attitude[k] =
/// q_SE as [x, y, z, w], at %.17g. Throws ctopt::InvalidArgument if attitude.size() differs from
/// the number of samples (naming both).
void write_orientation_csv(std::ostream& out, const ImuRecording& rec, const std::vector<S3>& attitude);

}  // namespace ctopt::imu
