// Tests of the IMU CSV reader and writers (ctopt/imu/csv.hpp): exact round trips, tolerated
// layouts (CRLF, spaces, blank lines, a byte-order mark) and every error with its line numbers.
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/cli_test_support.hpp"
#include "common/expect_error.hpp"
#include "ctopt/imu/csv.hpp"

namespace ctopt::imu {
namespace {

using ctopt::test_support::expect_throw_with;

ImuRecording parse(const std::string& text, const std::string& name = "rec.csv") {
  std::istringstream in(text);
  return read_imu_csv(in, name);
}

void expect_parse_error(const std::string& text, std::initializer_list<std::string> parts) {
  expect_throw_with<ParseError>([&] { parse(text); }, parts);
}

const std::string kHeader = "t,gx,gy,gz,ax,ay,az,mx,my,mz\n";
const std::string kRow0 = "0,0.1,0.2,0.3,0,0,9.81,0,20,-40\n";
const std::string kRow1 = "0.01,0.1,0.2,0.3,0,0,9.81,0,20,-40\n";

ImuRecording awkward_recording() {
  ImuRecording rec;
  for (int k = 0; k < 5; ++k) {
    ImuSample s;
    s.t = 1e9 + k / 3.0;
    s.gyro = Eigen::Vector3d(1.0 / 3.0, -2e-300, std::nextafter(1.0, 2.0));
    s.accel = Eigen::Vector3d(0.1 * k, -9.80665, 1e300);
    s.mag = Eigen::Vector3d(-0.0, 123456789.123456789, std::numeric_limits<double>::denorm_min());
    rec.samples.push_back(s);
  }
  return rec;
}

TEST(ImuCsv, RecordingRoundTripsExactly) {
  const ImuRecording rec = awkward_recording();
  std::ostringstream out;
  write_imu_csv(out, rec);
  EXPECT_EQ(out.str().rfind(kHeader, 0), 0u);
  const ImuRecording back = parse(out.str());
  ASSERT_EQ(back.size(), rec.size());
  for (std::size_t k = 0; k < rec.size(); ++k) {
    EXPECT_EQ(back.samples[k].t, rec.samples[k].t);
    EXPECT_EQ(back.samples[k].gyro, rec.samples[k].gyro);
    EXPECT_EQ(back.samples[k].accel, rec.samples[k].accel);
    EXPECT_EQ(back.samples[k].mag, rec.samples[k].mag);
  }
}

TEST(ImuCsv, ReadsTheColumnsInOrder) {
  const ImuRecording rec = parse(kHeader + "1.5,1,2,3,4,5,6,7,8,9\n2.5,-1,-2,-3,-4,-5,-6,-7,-8,-9\n");
  ASSERT_EQ(rec.size(), 2u);
  EXPECT_EQ(rec.samples[0].t, 1.5);
  EXPECT_EQ(rec.samples[0].gyro, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(rec.samples[0].accel, Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(rec.samples[0].mag, Eigen::Vector3d(7, 8, 9));
  EXPECT_EQ(rec.samples[1].mag, Eigen::Vector3d(-7, -8, -9));
  EXPECT_EQ(rec.duration(), 1.0);
}

TEST(ImuCsv, ToleratesCrlfSpacesBlankLinesAndAByteOrderMark) {
  const std::string text =
      "\xEF\xBB\xBF t , gx,gy ,gz,ax,ay,az,mx,my, mz \r\n"
      "\r\n"
      " 0 ,\t1, +2,3e0,4,5,6,7,8,9\r\n"
      "   \r\n"
      "1,1,2,3,4,5,6,7,8,9.5\r\n"
      "\r\n";
  const ImuRecording rec = parse(text);
  ASSERT_EQ(rec.size(), 2u);
  EXPECT_EQ(rec.samples[0].gyro, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(rec.samples[1].t, 1.0);
  EXPECT_EQ(rec.samples[1].mag.z(), 9.5);
  // No newline after the last row.
  EXPECT_EQ(parse(kHeader + kRow0 + "0.01,0.1,0.2,0.3,0,0,9.81,0,20,-40").size(), 2u);
}

TEST(ImuCsv, WrongHeaderNamesWhatWasFoundAndWhatIsExpected) {
  expect_parse_error("time,gx,gy,gz,ax,ay,az,mx,my,mz\n" + kRow0 + kRow1,
                     {"rec.csv: line 1: header 'time,gx,gy,gz,ax,ay,az,mx,my,mz' found, expected the header row "
                      "t,gx,gy,gz,ax,ay,az,mx,my,mz"});
  // Rows without a header: the first row is taken for one.
  expect_parse_error(kRow0 + kRow1, {"rec.csv: line 1: header '0,0.1,0.2,0.3,0,0,9.81,0,20,-40' found"});
  // Blank lines before the header shift its line number.
  expect_parse_error("\n\nt,gx,gy\n", {"rec.csv: line 3: header 't,gx,gy' found"});
}

TEST(ImuCsv, EmptyHeaderOnlyAndSingleSampleInputsAreErrors) {
  expect_parse_error("", {"rec.csv: empty input, expected the header row t,gx,gy,gz,ax,ay,az,mx,my,mz and at least "
                          "two sample rows"});
  expect_parse_error(" \r\n\n", {"rec.csv: empty input"});
  expect_parse_error(kHeader, {"rec.csv: header only, no sample rows, expected at least two rows of 10 finite numbers"});
  expect_parse_error(kHeader + "\n\n", {"rec.csv: header only"});
  expect_parse_error(kHeader + kRow0, {"rec.csv: 1 sample (line 2), expected at least two samples"});
}

TEST(ImuCsv, EveryBadRowIsReportedWithItsLineNumber) {
  const std::string text = kHeader +                              // line 1
                           kRow0 +                                // line 2
                           "0.01,0.1,0.2,0.3,0,0,9.81,0,20\n" +   // line 3: 9 columns
                           "0.02,0.1,abc,0.3,0,0,9.81,0,20,-40\n" +  // line 4: not a number
                           "0.03,0.1,0.2,0.3,,0,9.81,0,20,-40\n" +   // line 5: empty
                           "0.04,0.1,0.2,0.3,0,nan,9.81,0,20,-40\n" +  // line 6: NaN
                           "\n" +                                  // line 7: blank, skipped
                           "0.05,0.1,0.2,0.3,0,0,-inf,0,20,-40\n" +  // line 8: infinite
                           "0.05,0.1,0.2,0.3,0,0,9.81,0,20,-40\n" +  // line 9: time not increasing
                           "0.06,0.1,0.2,0.3,0,0,9.81,1e999,20,-40\n" +  // line 10: overflows
                           "0.07,0x10,1.5abc,0.3,0,0,9.81,0,20,-40\n" +  // line 11: two bad columns
                           "0.01,0.1,0.2,0.3,0,0,9.81,0,20,-40\n" +  // line 12: time goes back
                           "0.08,0.1,0.2,0.3,0,0,9.81,0,20,-40,\n" +  // line 13: trailing comma
                           "0.09,0.1,0.2,0.3,0,0,9.81,0,20,-40\n";    // line 14: fine
  expect_parse_error(
      text,
      {"rec.csv: 10 bad lines of 12 rows, expected rows of 10 finite numbers t,gx,gy,gz,ax,ay,az,mx,my,mz "
       "(s, rad/s, m/s^2, any unit) with strictly increasing t:",
       "\n  line 3: 9 columns '0.01,0.1,0.2,0.3,0,0,9.81,0,20', expected 10 (t,gx,gy,gz,ax,ay,az,mx,my,mz)",
       "\n  line 4: column gy 'abc' is not a number, expected a finite decimal number",
       "\n  line 5: column ax is empty, expected a finite number",
       "\n  line 6: column ay 'nan' is not finite, expected a finite number",
       "\n  line 8: column az '-inf' is not finite",
       "\n  line 9: time t = 0.05 s is not after t = 0.05 s of line 8, expected strictly increasing times",
       "\n  line 10: column mx '1e999' is not finite",
       "\n  line 11: column gx '0x10' is not a number, expected a finite decimal number; column gy '1.5abc' is not a "
       "number",
       "\n  line 12: time t = 0.01 s is not after t = 0.07 s of line 11",
       "\n  line 13: 11 columns"});
  // Lines 2 and 14 are fine; line 7 is blank.
  try {
    parse(text);
  } catch (const ParseError& e) {
    const std::string msg = e.what();
    for (const char* absent : {"line 2:", "line 7:", "line 14:", "more"}) EXPECT_EQ(msg.find(absent), std::string::npos) << absent;
  }
}

TEST(ImuCsv, OneBadLineAndSignedNumbers) {
  expect_parse_error(kHeader + kRow0 + kRow1 + "0.02,+-1,0,0,0,0,9.81,0,20,-40\n",
                     {"rec.csv: 1 bad line of 3 rows", "\n  line 4: column gx '+-1' is not a number"});
  expect_parse_error(kHeader + kRow0 + "0.02,++1,0,0,0,0,9.81,0,20,-40\n", {"line 3: column gx '++1' is not a number"});
  expect_parse_error(kHeader + kRow0 + "0.02,1,2,3,4,5,6,7,8\n", {"line 3: 9 columns"});
  expect_parse_error(kHeader + kRow0 + "0.02\n", {"line 3: 1 column '0.02', expected 10"});
  EXPECT_EQ(parse(kHeader + "-1,+1,-0,.5,5.,1E3,-2e-3,0,0,0\n0,0,0,0,0,0,0,0,0,0\n").samples[0].gyro,
            Eigen::Vector3d(1, 0, 0.5));
}

TEST(ImuCsv, ManyBadLinesAreCappedWithACount) {
  std::string text = kHeader + kRow0;
  for (int k = 0; k < 30; ++k) text += "bad row\n";  // lines 3 ... 32
  try {
    parse(text);
    FAIL() << "no error";
  } catch (const ParseError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("rec.csv: 30 bad lines of 31 rows"), std::string::npos) << msg;
    EXPECT_NE(msg.find("\n  line 3: 1 column 'bad row'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("\n  line 22: "), std::string::npos) << msg;
    EXPECT_EQ(msg.find("\n  line 23: "), std::string::npos) << msg;
    EXPECT_NE(msg.find("\n  ... and 10 more bad lines"), std::string::npos) << msg;
    std::size_t listed = 0;
    for (std::size_t p = msg.find("\n  line "); p != std::string::npos; p = msg.find("\n  line ", p + 1)) ++listed;
    EXPECT_EQ(listed, kMaxReportedLines);
  }
  // A long line is quoted shortened.
  expect_parse_error(kHeader + kRow0 + std::string(200, 'x') + "\n", {"line 3: 1 column '" + std::string(60, 'x') + "...'"});
}

TEST(ImuCsv, FilesAreNamedInTheirErrors) {
  const std::string path = ctopt::test_support::temp_path("ctopt_imu_csv_", "bad.csv");
  {
    std::ofstream f(path);
    f << kHeader << kRow0 << "0.01,1,2\n";
  }
  expect_throw_with<ParseError>([&] { read_imu_csv_file(path); }, {path + ": 1 bad line of 2 rows", "line 3: 3 columns"});
  {
    std::ofstream f(path);
    f << kHeader << kRow0 << kRow1;
  }
  EXPECT_EQ(read_imu_csv_file(path).size(), 2u);
  std::remove(path.c_str());
  expect_throw_with<ParseError>([&] { read_imu_csv_file(path); },
                                {"cannot open the IMU recording '" + path + "' for reading"});
}

TEST(ImuCsv, OrientationOutputHasOneRowPerSampleAtFullPrecision) {
  const ImuRecording rec = awkward_recording();
  std::vector<S3> q;
  for (std::size_t k = 0; k < rec.size(); ++k) q.push_back(S3::exp(Eigen::Vector3d(0.1 * k, -1.0 / 3.0, 0.7)));
  std::ostringstream out;
  write_orientation_csv(out, rec, q);
  std::istringstream in(out.str());
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "t,qx,qy,qz,qw");
  for (std::size_t k = 0; k < rec.size(); ++k) {
    ASSERT_TRUE(std::getline(in, line));
    std::istringstream row(line);
    std::vector<double> v;
    for (std::string field; std::getline(row, field, ',');) v.push_back(std::stod(field));
    ASSERT_EQ(v.size(), 5u) << line;
    EXPECT_EQ(v[0], rec.samples[k].t);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(v[1 + i], q[k].coeffs()(i)) << line;  // [x, y, z, w]
  }
  EXPECT_FALSE(std::getline(in, line));
  q.pop_back();
  ctopt::test_support::expect_invalid([&] { write_orientation_csv(out, rec, q); },
                                      "write_orientation_csv: 4 attitudes for 5 samples, expected one attitude per sample");
}

}  // namespace
}  // namespace ctopt::imu
