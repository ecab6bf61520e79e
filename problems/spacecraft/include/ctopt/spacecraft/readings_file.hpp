/// \file
/// ctopt/spacecraft/readings_file.hpp — reading one sensor's telemetry from CSV: the gyro.csv,
/// sun.csv and tam.csv files that `ctopt attitude --dump DIR` writes, or a user's own telemetry in
/// the same layout (docs/SPACECRAFT.md, "Your own telemetry").
///
///     const BearingFile sun = read_bearing_file("sun.csv", ReadingsFileKind::kSun);   // ParseError
///     for (const std::string& line : sun.report.notes()) std::cerr << line << "\n";
///
/// Layout: a header row, exactly (names as written, spaces around a name ignored)
///
///     gyro.csv   t,x,y,z              ϖ, the measured body rate, rad/s, body frame
///     sun.csv    t,x,y,z,sx,sy,sz     measured sun direction (body frame, unit vector or any
///                                     length: the residual is on the vector as given, Eq. 43),
///                                     then s_I, the sun direction in the inertial frame
///     tam.csv    t,x,y,z,bx,by,bz     measured field, nT, body frame, then B_I, the field vector at
///                                     the spacecraft in the inertial frame, nT
///
/// then one row per reading; t in seconds on any origin (shared by the files of one recording).
///
///  * Lines may end in CRLF; spaces and tabs around a field are ignored; blank lines are skipped.
///  * Numbers: decimal or exponent form ("1.5", "-2e-3", a leading '+' accepted), read with
///    std::from_chars; the whole field must be the number ("1,5", "0x10", "1.5abc" are bad).
///  * Bad lines (a ctopt::ParseError lists every one, up to kMaxReportedReadingLines, as
///    "<source>:<line>:<column>: <what was found>, expected <what>", column = the 1-based character
///    position of the field): a wrong number of fields, a field that is not a number, a time before
///    the previous reading's (unsorted), and with BadDataPolicy::kReject also the readings
///    skipped below. A wrong header, an empty file or a file without readings is one ParseError.
///  * Skipped and counted in the report (BadDataPolicy::kSkip, the default), each with its line:
///    a non-finite value ("nan", "inf", "1e999"), a time repeating the previous kept reading's
///    (within 1e-9 s: the first is kept), and for sun and TAM a measured or reference vector of
///    zero length (a sensor that saw nothing, an ephemeris gap: no direction to compare).
///  * Gaps (an eclipse in the sun sensor, a dropped downlink) are not errors: the report gives the
///    sensor's period (the median interval between kept readings) and the intervals longer than
///    kGapPeriods periods; every estimator uses whatever readings there are.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "ctopt/spacecraft/readings.hpp"
#include "ctopt/spacecraft/screening.hpp"

namespace ctopt::spacecraft {

/// Which sensor a readings file holds.
enum class ReadingsFileKind { kGyro, kSun, kTam };

/// "gyro", "sun", "tam".
const char* to_string(ReadingsFileKind kind);
/// The header row of the kind's file ("t,x,y,z", "t,x,y,z,sx,sy,sz", "t,x,y,z,bx,by,bz").
const char* readings_file_header(ReadingsFileKind kind);

/// At most this many bad lines are listed in one ParseError (the rest are counted).
inline constexpr std::size_t kMaxReportedReadingLines = 20;
/// An interval between consecutive kept readings longer than this many periods is a gap.
inline constexpr double kGapPeriods = 5.0;

/// What reading one file found and left out.
struct ReadingsFileReport {
  std::string source;       ///< the file name given to the reader
  int rows = 0;             ///< data rows (lines after the header that are not blank)
  int non_finite = 0;       ///< rows skipped for a non-finite value
  int repeated = 0;         ///< rows skipped for repeating the previous kept time
  int zero_vector = 0;      ///< sun/TAM rows skipped for a measured or reference vector of length 0
  /// The lines (1-based, the header is line 1) of the first kMaxListed skipped rows.
  std::vector<int> skipped_lines;
  double period = 0.0;      ///< median interval between kept readings, s (0 with fewer than 2)
  int gaps = 0;             ///< intervals longer than kGapPeriods · period
  double longest_gap = 0.0; ///< the longest of them, s (0 if none)
  double longest_gap_start = 0.0;  ///< the time it starts, s (file time)
  /// Rows skipped in all.
  int skipped() const { return non_finite + repeated + zero_vector; }
  /// How many lines skipped_lines keeps.
  static constexpr std::size_t kMaxListed = 5;
  /// Human-readable lines about what was skipped and the gaps, each starting with the source
  /// ("sun.csv: skipped 3 of 720 rows (2 non-finite, 1 zero-length vector; lines 4, 9, 30)",
  /// "sun.csv: 4 gaps longer than 5 periods, the longest 2100 s from t = 3000 s"); empty if
  /// nothing was skipped and there is no gap.
  std::vector<std::string> notes() const;
};

/// A gyro file: the kept readings (file times) and the report.
struct GyroFile {
  std::vector<GyroReading> readings;  ///< in time order, strictly increasing times
  ReadingsFileReport report;          ///< what was read and left out
};

/// A sun or TAM file: the kept readings (file times) and the report.
struct BearingFile {
  std::vector<BearingReading> readings;  ///< in time order, strictly increasing times
  ReadingsFileReport report;             ///< what was read and left out
};

/// Parses the text of a gyro file (see header); `source` starts every error message. Throws
/// ctopt::ParseError.
GyroFile parse_gyro_file(std::string_view text, const std::string& source,
                         BadDataPolicy policy = BadDataPolicy::kSkip);
/// Parses the text of a sun (kind kSun) or TAM (kTam) file (see header); throws ctopt::ParseError,
/// and ctopt::InvalidArgument for kind kGyro.
BearingFile parse_bearing_file(std::string_view text, ReadingsFileKind kind, const std::string& source,
                               BadDataPolicy policy = BadDataPolicy::kSkip);

/// Reads and parses the gyro file at `path` (errors name the path; ParseError if it cannot be read).
GyroFile read_gyro_file(const std::string& path, BadDataPolicy policy = BadDataPolicy::kSkip);
/// Reads and parses the sun or TAM file at `path` (errors name the path).
BearingFile read_bearing_file(const std::string& path, ReadingsFileKind kind,
                              BadDataPolicy policy = BadDataPolicy::kSkip);

}  // namespace ctopt::spacecraft
