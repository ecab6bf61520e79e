// Tests of `ctopt eval` (app/eval_command.cc): called directly with string streams, and through
// the built `ctopt` program (path from CMake, cli_paths.hpp).
#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "app/cli_paths.hpp"
#include "command.hpp"
#include "common/cli_test_support.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/lie/rn.hpp"
#include "ctopt/spline/spline_file.hpp"


namespace ctopt {
namespace {

using Result = test_support::CommandResult;

Result eval(const std::vector<std::string>& args) { return test_support::run_command(app::run_eval, args); }

std::string temp_path(const std::string& name) { return test_support::temp_path("ctopt_eval_", name); }

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

LieSpline<S3, 4> s3_spline() {
  std::vector<S3> q;
  for (int k = 0; k < 8; ++k)
    q.push_back(S3::exp(Eigen::Vector3d(0.1 * k, 0.05 * k * k / 4.0, -0.2 + 0.03 * k)));
  return LieSpline<S3, 4>(KnotSequence::uniform_count(0.0, 5.0, 5, 4), q);
}

std::vector<std::vector<double>> parse_csv(const std::string& text, std::string& header) {
  std::istringstream in(text);
  std::getline(in, header);
  std::vector<std::vector<double>> rows;
  std::string line;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = line.find(',', start);
      const std::string cell = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      double v = 0.0;
      const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), v);
      EXPECT_TRUE(r.ec == std::errc() && r.ptr == cell.data() + cell.size()) << cell;
      row.push_back(v);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    rows.push_back(row);
  }
  return rows;
}

const char* kTimes = "# times for the test\n0\n  1.25  \n\n2.5 # middle\n4.999999\n5\n";
const std::vector<double> kTimeValues{0.0, 1.25, 2.5, 4.999999, 5.0};

TEST(EvalCommand, ReproducesTheLibraryValuesBitForBit) {
  const LieSpline<S3, 4> spline = s3_spline();
  const std::string spline_path = temp_path("s3.json"), times_path = temp_path("times.txt");
  save_spline_file(spline_path, spline_file_from(spline));
  write_file(times_path, kTimes);
  const Result r = eval({"--spline", spline_path, "--times", times_path, "--what",
                         "value,omega_body,omega_inertial,alpha_body"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  std::string header;
  const auto rows = parse_csv(r.out, header);
  EXPECT_EQ(header,
            "t,qx,qy,qz,qw,omega_body_x,omega_body_y,omega_body_z,omega_inertial_x,"
            "omega_inertial_y,omega_inertial_z,alpha_body_x,alpha_body_y,alpha_body_z");
  ASSERT_EQ(rows.size(), kTimeValues.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double t = kTimeValues[i];
    ASSERT_EQ(rows[i].size(), 14u);
    EXPECT_EQ(rows[i][0], t);
    const Eigen::Vector4d q = spline.value(t).coeffs();
    const Eigen::Vector3d wb = spline.angular_velocity_body(t), wi = spline.angular_velocity_inertial(t),
                          ab = spline.angular_acceleration_body(t);
    for (int c = 0; c < 4; ++c) EXPECT_EQ(rows[i][1 + c], q(c)) << i;
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(rows[i][5 + c], wb(c)) << i;
      EXPECT_EQ(rows[i][8 + c], wi(c)) << i;
      EXPECT_EQ(rows[i][11 + c], ab(c)) << i;
    }
  }
  // Default --what is value; --opt=value syntax is accepted.
  const Result v = eval({"--spline=" + spline_path, "--times=" + times_path});
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_EQ(v.out.substr(0, v.out.find('\n')), "t,qx,qy,qz,qw");
  // Order of --what items is kept.
  const Result w = eval({"--what", "omega_body,value", "--spline", spline_path, "--times", times_path});
  ASSERT_EQ(w.code, 0) << w.err;
  EXPECT_EQ(w.out.substr(0, w.out.find('\n')), "t,omega_body_x,omega_body_y,omega_body_z,qx,qy,qz,qw");
}

TEST(EvalCommand, R3SplineValues) {
  std::vector<R3> x;
  for (int k = 0; k < 6; ++k) x.push_back(R3(Eigen::Vector3d(k, k * k, -1.0 / (k + 1))));
  const LieSpline<R3, 3> spline(KnotSequence::uniform_count(0.0, 5.0, 4, 3), x);
  const std::string spline_path = temp_path("r3.json"), times_path = temp_path("times_r3.txt");
  save_spline_file(spline_path, spline_file_from(spline));
  write_file(times_path, kTimes);
  const Result r = eval({"--spline", spline_path, "--times", times_path});
  ASSERT_EQ(r.code, 0) << r.err;
  std::string header;
  const auto rows = parse_csv(r.out, header);
  EXPECT_EQ(header, "t,x1,x2,x3");
  ASSERT_EQ(rows.size(), kTimeValues.size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(rows[i][1 + c], spline.value(kTimeValues[i]).coeffs()(c));
  // Angular quantities need S3.
  const Result bad = eval({"--spline", spline_path, "--times", times_path, "--what", "value,omega_body"});
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("--what omega_body needs a unit-quaternion spline (group S3), but '" +
                         spline_path + "' has group R3"),
            std::string::npos)
      << bad.err;
  EXPECT_EQ(bad.out, "");
}

TEST(EvalCommand, FileRoundTripThroughTheSplineFileIsExact) {
  const LieSpline<S3, 4> spline = s3_spline();
  const SplineFile file = spline_file_from(spline);
  const AnySpline<S3> back = spline_from_file<S3>(parse_spline_json(write_json(spline_file_to_json(file)), "x"));
  EXPECT_EQ(back.order(), 4);
  for (double t : kTimeValues) EXPECT_EQ(back.value(t).coeffs(), spline.value(t).coeffs());
  EXPECT_EQ(spline_file_from(back), file);
  try {
    spline_from_file<R3>(file);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("spline file: group \"S3\", expected \"R3\""), std::string::npos);
  }
}

void expect_error(const Result& r, int code, const std::string& what) {
  EXPECT_EQ(r.code, code);
  EXPECT_NE(r.err.find(what), std::string::npos) << "stderr: " << r.err << "\nexpected: " << what;
  EXPECT_EQ(r.out, "");
}

TEST(EvalCommand, ErrorPaths) {
  const std::string spline_path = temp_path("err.json"), times_path = temp_path("err_times.txt");
  save_spline_file(spline_path, spline_file_from(s3_spline()));
  write_file(times_path, "1\n2\n");
  // Usage errors: exit code 2.
  expect_error(eval({"--spline", spline_path, "--times", times_path, "--colour", "red"}), 2,
               "ctopt eval: unknown option '--colour'");
  expect_error(eval({"--spline", spline_path, "--times", times_path, "--what", "value,speed"}), 2,
               "unknown --what item 'speed', expected a comma-separated list of value, omega_body");
  expect_error(eval({"--spline", spline_path, "--times", times_path, "--what", ""}), 2,
               "option --what needs a non-empty value");
  expect_error(eval({"--spline", spline_path}), 2, "missing option --times FILE");
  expect_error(eval({"--times", times_path}), 2, "missing option --spline FILE");
  expect_error(eval({"--spline", spline_path, "--times"}), 2, "option --times needs a value");
  expect_error(eval({"--spline", spline_path, "--spline", spline_path, "--times", times_path}), 2,
               "option --spline given twice");
  // Bad spline files: exit code 1, the message names the file and the position.
  const std::string missing = temp_path("does-not-exist.json");
  expect_error(eval({"--spline", missing, "--times", times_path}), 1, "cannot open '" + missing + "'");
  const std::string broken = temp_path("broken.json");
  write_file(broken, "{\"group\": \"S3\", \"order\": 4,\n \"knots\": [0, 1, 2,]}");
  expect_error(eval({"--spline", broken, "--times", times_path}), 1,
               broken + ":2:20: ']' after ',', expected a value");
  write_file(broken, "{\"group\": \"S3\", \"order\": 2, \"knots\": [0, 1, 2, 3],\n"
                     " \"control_vertices\": [[0, 0, 0, 1], [0, 0, 0, 2]]}");
  expect_error(eval({"--spline", broken, "--times", times_path}), 1,
               broken + ":2:37: control_vertices[1]: quaternion [0, 0, 0, 2] has norm 2");
  write_file(broken, "{\"group\": \"R5\", \"order\": 2, \"knots\": [0, 1, 2, 3],\n"
                     " \"control_vertices\": [[0, 0, 0, 0, 1], [0, 0, 0, 0, 2]]}");
  expect_error(eval({"--spline", broken, "--times", times_path}), 1,
               "has group R5, which ctopt eval does not evaluate (supported: S3, R3, SO3, SE3)");
  // Bad times files.
  expect_error(eval({"--spline", spline_path, "--times", missing}), 1, "cannot open '" + missing + "'");
  write_file(times_path, "1\n# ok\n  abc  \n");
  expect_error(eval({"--spline", spline_path, "--times", times_path}), 1,
               times_path + ":3: 'abc' is not a number, expected one time per line");
  write_file(times_path, "1.5x\n");
  expect_error(eval({"--spline", spline_path, "--times", times_path}), 1, times_path + ":1: '1.5x' is not a number");
  write_file(times_path, "+1\n");
  expect_error(eval({"--spline", spline_path, "--times", times_path}), 1, times_path + ":1: '+1' is not a number");
  write_file(times_path, "1\nnan\n");
  expect_error(eval({"--spline", spline_path, "--times", times_path}), 1,
               times_path + ":2: time 'nan' is not finite, expected a finite number");
  write_file(times_path, "-inf\n");
  expect_error(eval({"--spline", spline_path, "--times", times_path}), 1, times_path + ":1: time '-inf' is not finite");
  write_file(times_path, "1e999\n");
  expect_error(eval({"--spline", spline_path, "--times", times_path}), 1,
               times_path + ":1: time '1e999' is out of the range of double");
  write_file(times_path, "1\n2\n\n5.5\n");
  expect_error(eval({"--spline", spline_path, "--times", times_path}), 1,
               times_path + ":4: time 5.5 is outside the valid range [0, 5] of the spline in '" +
                   spline_path + "'");
  write_file(times_path, "-0.25\n");
  expect_error(eval({"--spline", spline_path, "--times", times_path}), 1,
               times_path + ":1: time -0.25 is outside the valid range [0, 5]");
}

TEST(EvalCommand, HelpDescribesOptionsAndFormats) {
  const Result r = eval({"--help"});
  EXPECT_EQ(r.code, 0);
  for (const char* s : {"--spline FILE", "--times FILE", "--what LIST", "omega_inertial", "alpha_body",
                        "spline file (JSON)", "times file (text)", "'#' starts a comment", "exit status"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
}

// Runs the built program.
Result run_program(const std::string& args) {
  return test_support::run_program(test_support::cli_path(), args, temp_path("stderr.txt"));
}

TEST(EvalProgram, TheBuiltProgramGivesTheSameOutputAndExitCodes) {
  const std::string spline_path = temp_path("prog.json"), times_path = temp_path("prog_times.txt");
  save_spline_file(spline_path, spline_file_from(s3_spline()));
  write_file(times_path, kTimes);
  const Result direct = eval({"--spline", spline_path, "--times", times_path, "--what", "value,omega_body"});
  ASSERT_EQ(direct.code, 0);
  const Result program =
      run_program("eval --spline '" + spline_path + "' --times '" + times_path + "' --what value,omega_body");
  EXPECT_EQ(program.code, 0) << program.err;
  EXPECT_EQ(program.out, direct.out);
  const Result unknown = run_program("eval --bogus");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_NE(unknown.err.find("unknown option '--bogus'"), std::string::npos) << unknown.err;
  write_file(times_path, "99\n");
  const Result range = run_program("eval --spline '" + spline_path + "' --times '" + times_path + "'");
  EXPECT_EQ(range.code, 1);
  EXPECT_NE(range.err.find("time 99 is outside the valid range [0, 5]"), std::string::npos) << range.err;
  EXPECT_EQ(range.out, "");
  const Result help = run_program("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("eval"), std::string::npos);
}

}  // namespace
}  // namespace ctopt
