// Tests of the readings-file reader (ctopt/spacecraft/readings_file.hpp) and of joining the files
// of one recording (ctopt/spacecraft/telemetry.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/spacecraft/readings_file.hpp"
#include "ctopt/spacecraft/telemetry.hpp"

namespace ctopt::spacecraft {
namespace {

/// The message of the ParseError `f` throws ("" if it throws nothing).
template <class F>
std::string parse_error(F f) {
  try {
    f();
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

template <class F>
std::string invalid_argument(F f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

TEST(ReadingsFile, ReadsTheDumpLayoutBitForBit) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::string text = "t,x,y,z,sx,sy,sz\n";
  std::vector<BearingReading> written;
  for (int k = 0; k < 50; ++k) {
    BearingReading r{0.1 * k, Eigen::Vector3d(n(rng), n(rng), n(rng)), Eigen::Vector3d(n(rng), n(rng), n(rng))};
    written.push_back(r);
    text += format_double(r.t);
    for (int i = 0; i < 3; ++i) text += "," + format_double(r.measured(i));
    for (int i = 0; i < 3; ++i) text += "," + format_double(r.reference(i));
    text += "\n";
  }
  const BearingFile f = parse_bearing_file(text, ReadingsFileKind::kSun, "sun.csv");
  ASSERT_EQ(f.readings.size(), written.size());
  for (std::size_t k = 0; k < written.size(); ++k) {
    EXPECT_EQ(f.readings[k].t, written[k].t);
    EXPECT_EQ(f.readings[k].measured, written[k].measured);
    EXPECT_EQ(f.readings[k].reference, written[k].reference);
  }
  EXPECT_EQ(f.report.rows, 50);
  EXPECT_EQ(f.report.skipped(), 0);
  EXPECT_NEAR(f.report.period, 0.1, 1e-12);
  EXPECT_EQ(f.report.gaps, 0);
  EXPECT_TRUE(f.report.notes().empty());
}

TEST(ReadingsFile, AcceptsCrlfSpacesBlankLinesAndPlusSigns) {
  const GyroFile f = parse_gyro_file(" t , x,y ,z\r\n\r\n0, +1e-3 ,\t2,3\r\n  \n1,4,5,6\r\n", "gyro.csv");
  ASSERT_EQ(f.readings.size(), 2u);
  EXPECT_EQ(f.readings[0].rate, Eigen::Vector3d(1e-3, 2, 3));
  EXPECT_EQ(f.readings[1].t, 1.0);
  EXPECT_EQ(f.report.period, 1.0);
}

TEST(ReadingsFile, WrongHeaderNamesFoundAndExpected) {
  const std::string m = parse_error([] { parse_gyro_file("t,gx,gy,gz\n0,1,2,3\n", "gyro.csv"); });
  EXPECT_NE(m.find("gyro.csv:1:1: header 't,gx,gy,gz', expected 't,x,y,z'"), std::string::npos) << m;
  const std::string m2 =
      parse_error([] { parse_bearing_file("t,x,y,z,sx,sy,sz\n0,1,2,3,1,0,0\n", ReadingsFileKind::kTam, "tam.csv"); });
  EXPECT_NE(m2.find("expected 't,x,y,z,bx,by,bz'"), std::string::npos) << m2;
}

TEST(ReadingsFile, EmptyFileAndNoRows) {
  EXPECT_NE(parse_error([] { parse_gyro_file("\n \n", "g.csv"); }).find("g.csv: empty file, expected the header"),
            std::string::npos);
  EXPECT_NE(parse_error([] { parse_gyro_file("t,x,y,z\n", "g.csv"); }).find("g.csv: no readings after the header"),
            std::string::npos);
}

TEST(ReadingsFile, EveryBadLineWithLineAndColumn) {
  const std::string text =
      "t,x,y,z\n"
      "0,1,2,3\n"
      "1,1,2\n"          // line 3: 3 fields
      "2,1,abc,3\n"      // line 4: column 5
      "3,1,2,3,4\n"      // line 5: 5 fields, the extra one at column 9
      "4,0x10,2,3\n"     // line 6: hex
      "1.5,1,2,3\n";     // line 7: fine (bad lines 3-6 set no previous time)
  const std::string m = parse_error([&] { parse_gyro_file(text, "gyro.csv"); });
  EXPECT_NE(m.find("gyro.csv: 4 bad lines in the gyro file (t,x,y,z):"), std::string::npos) << m;
  EXPECT_NE(m.find("gyro.csv:3:6: 3 fields, expected 4 (t,x,y,z)"), std::string::npos) << m;
  EXPECT_NE(m.find("gyro.csv:4:5: column 'y': 'abc' is not a number, expected a decimal number"), std::string::npos) << m;
  EXPECT_NE(m.find("gyro.csv:5:9: 5 fields, expected 4"), std::string::npos) << m;
  EXPECT_NE(m.find("gyro.csv:6:3: column 'x': '0x10' is not a number"), std::string::npos) << m;
}

TEST(ReadingsFile, UnsortedTimesAreBadLinesNamingBothLines) {
  const std::string m = parse_error([] { parse_gyro_file("t,x,y,z\n0,1,2,3\n2,1,2,3\n1,1,2,3\n", "gyro.csv"); });
  EXPECT_NE(m.find("gyro.csv:4:1: t = 1 s is before the previous reading's t = 2 s (line 3), expected times in "
                   "increasing order"),
            std::string::npos)
      << m;
}

TEST(ReadingsFile, ManyBadLinesAreCounted) {
  std::string text = "t,x,y,z\n";
  for (int k = 0; k < 30; ++k) text += std::to_string(k) + ",1,2\n";
  const std::string m = parse_error([&] { parse_gyro_file(text, "g.csv"); });
  EXPECT_NE(m.find("g.csv: 30 bad lines"), std::string::npos) << m;
  EXPECT_NE(m.find("... and 10 more bad lines"), std::string::npos) << m;
}

TEST(ReadingsFile, SkipsNonFiniteRepeatedAndZeroVectorsWithTheirLines) {
  const std::string text =
      "t,x,y,z,bx,by,bz\n"
      "0,1,2,3,4,5,6\n"
      "1,nan,2,3,4,5,6\n"    // line 3: non-finite
      "1,1,2,3,4,5,6\n"      // line 4: kept (t = 1 is new: line 3 was skipped)
      "1,1,2,3,4,5,6\n"      // line 5: repeated
      "2,1,2,3,0,0,0\n"      // line 6: zero reference
      "3,0,0,0,1,1,1\n"      // line 7: zero measurement
      "4,1,2,3,1e999,5,6\n"  // line 8: out of range = inf
      "5,1,2,3,4,5,6\n";
  const BearingFile f = parse_bearing_file(text, ReadingsFileKind::kTam, "tam.csv");
  ASSERT_EQ(f.readings.size(), 3u);
  EXPECT_EQ(f.readings[1].t, 1.0);
  EXPECT_EQ(f.readings[2].t, 5.0);
  EXPECT_EQ(f.report.rows, 8);
  EXPECT_EQ(f.report.non_finite, 2);
  EXPECT_EQ(f.report.repeated, 1);
  EXPECT_EQ(f.report.zero_vector, 2);
  EXPECT_EQ(f.report.skipped_lines, (std::vector<int>{3, 5, 6, 7, 8}));
  ASSERT_FALSE(f.report.notes().empty());
  EXPECT_EQ(f.report.notes()[0],
            "tam.csv: skipped 5 of 8 rows (2 non-finite, 1 repeated time, 2 zero-length vectors; lines 3, 5, 6, 7, 8)");
}

TEST(ReadingsFile, RejectPolicyMakesSkippedRowsBadLines) {
  const std::string m = parse_error([] {
    parse_bearing_file("t,x,y,z,sx,sy,sz\n0,1,0,0,1,0,0\n0,1,0,0,1,0,0\n1,inf,0,0,1,0,0\n2,1,0,0,0,0,0\n",
                       ReadingsFileKind::kSun, "sun.csv", BadDataPolicy::kReject);
  });
  EXPECT_NE(m.find("sun.csv:3:1: t = 0 s repeats the time of line 2"), std::string::npos) << m;
  EXPECT_NE(m.find("sun.csv:4:3: column 'x': 'inf' is not finite"), std::string::npos) << m;
  EXPECT_NE(m.find("sun.csv:5:1: the reference vector (sx,sy,sz) has length 0"), std::string::npos) << m;
}

TEST(ReadingsFile, NoUsableReading) {
  const std::string m = parse_error([] { parse_gyro_file("t,x,y,z\n0,nan,0,0\n", "g.csv"); });
  EXPECT_NE(m.find("g.csv: no usable reading (1 of 1 rows skipped)"), std::string::npos) << m;
}

TEST(ReadingsFile, EclipseGapsAreReported) {
  std::string text = "t,x,y,z,sx,sy,sz\n";
  for (int k = 0; k <= 100; ++k)
    if (k < 30 || k >= 70) text += std::to_string(k) + ",1,0,0,1,0,0\n";
  const BearingFile f = parse_bearing_file(text, ReadingsFileKind::kSun, "sun.csv");
  EXPECT_EQ(f.report.period, 1.0);
  EXPECT_EQ(f.report.gaps, 1);
  EXPECT_EQ(f.report.longest_gap, 41.0);
  EXPECT_EQ(f.report.longest_gap_start, 29.0);
  ASSERT_EQ(f.report.notes().size(), 1u);
  EXPECT_EQ(f.report.notes()[0], "sun.csv: 1 gap longer than 5 periods (5 s), the longest 41 s from t = 29 s");
}

TEST(ReadingsFile, GyroKindIsNotABearingFile) {
  EXPECT_NE(invalid_argument([] { parse_bearing_file("t,x,y,z\n0,1,2,3\n", ReadingsFileKind::kGyro, "g"); })
                .find("kind gyro, expected sun or tam"),
            std::string::npos);
}

TEST(ReadingsFile, MissingFileNamesThePath) {
  EXPECT_NE(parse_error([] { read_gyro_file("/nonexistent/gyro.csv"); }).find("/nonexistent/gyro.csv"),
            std::string::npos);
}

GyroFile gyro_at(double t0, double period, int n) {
  std::string text = "t,x,y,z\n";
  for (int k = 0; k < n; ++k) text += format_double(t0 + k * period) + ",0,0,0\n";
  return parse_gyro_file(text, "gyro.csv");
}

BearingFile bearing_at(ReadingsFileKind kind, double t0, double period, int n) {
  std::string text = std::string(readings_file_header(kind)) + "\n";
  for (int k = 0; k < n; ++k) text += format_double(t0 + k * period) + ",1,0,0,0,1,0\n";
  return parse_bearing_file(text, kind, std::string(to_string(kind)) + ".csv");
}

TEST(Telemetry, ShiftsToTheEarliestReadingAndKeepsEachPeriod) {
  const GyroFile g = gyro_at(1000.0, 0.1, 101);                            // 1000 ... 1010
  const BearingFile s = bearing_at(ReadingsFileKind::kSun, 1002.0, 1.0, 9);  // 1002 ... 1010
  const BearingFile m = bearing_at(ReadingsFileKind::kTam, 1000.0, 0.5, 21); // 1000 ... 1010
  const Telemetry t = assemble_telemetry(&g, &s, &m);
  EXPECT_EQ(t.t0, 1000.0);
  EXPECT_NEAR(t.readings.duration, 10.0, 1e-9);
  EXPECT_EQ(t.readings.sun.front().t, 2.0);
  EXPECT_NEAR(t.readings.gyro_period, 0.1, 1e-9);
  EXPECT_EQ(t.readings.sun_period, 1.0);
  EXPECT_EQ(t.readings.tam_period, 0.5);
  EXPECT_EQ(t.readings.sensor_period, t.readings.gyro_period);  // the gyro's is the reference
  EXPECT_TRUE(t.sensors.gyro && t.sensors.sun && t.sensors.tam);
  const Telemetry dyn = assemble_telemetry(nullptr, &s, &m);
  EXPECT_EQ(dyn.readings.sensor_period, 0.5);  // without the gyro: the shortest bearing period
  EXPECT_FALSE(dyn.sensors.gyro);
  EXPECT_EQ(dyn.t0, 1000.0);
}

TEST(Telemetry, TimesFromZeroAreUnchanged) {
  const GyroFile g = gyro_at(0.0, 1.0, 11);
  const BearingFile s = bearing_at(ReadingsFileKind::kSun, 0.0, 1.0, 11);
  const Telemetry t = assemble_telemetry(&g, &s, nullptr);
  EXPECT_EQ(t.t0, 0.0);
  EXPECT_EQ(t.readings.duration, 10.0);
  EXPECT_EQ(t.readings.sensor_period, 1.0);
  for (std::size_t k = 0; k < g.readings.size(); ++k) EXPECT_EQ(t.readings.gyro[k].t, g.readings[k].t);
}

TEST(Telemetry, NeedsABearingSensor) {
  const GyroFile g = gyro_at(0.0, 1.0, 11);
  EXPECT_NE(invalid_argument([&] { assemble_telemetry(&g, nullptr, nullptr); })
                .find("no sun or TAM readings, expected a sun-sensor or a magnetometer file"),
            std::string::npos);
}

TEST(Telemetry, AFileWithoutOverlapIsNamed) {
  const GyroFile g = gyro_at(0.0, 1.0, 11);
  const BearingFile s = bearing_at(ReadingsFileKind::kSun, 0.0, 1.0, 11);
  const BearingFile m = bearing_at(ReadingsFileKind::kTam, 5000.0, 1.0, 11);
  const std::string e = invalid_argument([&] { assemble_telemetry(&g, &s, &m); });
  EXPECT_NE(e.find("tam.csv: readings from t = 5000 s to 5010 s do not overlap those of the other files (t = 0 s "
                   "to 10 s)"),
            std::string::npos)
      << e;
}

TEST(Telemetry, ZeroLength) {
  const BearingFile one = bearing_at(ReadingsFileKind::kSun, 3.0, 1.0, 1);
  EXPECT_NE(invalid_argument([&] { assemble_telemetry(nullptr, &one, nullptr); })
                .find("the readings span 0 s (all at t = 3 s), expected a recording of positive length"),
            std::string::npos);
}

}  // namespace
}  // namespace ctopt::spacecraft
