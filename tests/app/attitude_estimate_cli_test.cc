// Tests of `ctopt attitude estimate` (app/attitude_estimate_command.cc): the round trip from a
// simulated run's --dump to the same estimate bit for bit, the outputs (CSV, spline files read by
// ctopt eval, JSON), and the error paths with their messages and exit codes.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "command.hpp"
#include "command_settings.hpp"
#include "common/cli_test_support.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/core/json.hpp"
#include "ctopt/experiments/spacecraft/experiment.hpp"
#include "ctopt/spacecraft/simulation.hpp"

namespace ctopt {
namespace {

using Result = test_support::CommandResult;

Result attitude(const std::vector<std::string>& args) { return test_support::run_command(app::run_attitude, args); }
Result eval(const std::vector<std::string>& args) { return test_support::run_command(app::run_eval, args); }

std::string temp_path(const std::string& name) { return test_support::temp_path("ctopt_estimate_", name); }

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

/// The rows of a CSV file (header dropped), each as numbers (an empty field is NaN).
std::vector<std::vector<double>> csv_rows(const std::string& path) {
  std::istringstream in(read_file(path));
  std::vector<std::vector<double>> rows;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      const std::string field = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      row.push_back(field.empty() ? std::nan("") : std::stod(field));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    rows.push_back(row);
  }
  return rows;
}

/// The prior mean the simulated run of `args` gave its estimators (seed = first seed), as x,y,z,w
/// at full precision.
std::string simulated_prior(const std::vector<std::string>& args) {
  const spacecraft::ExperimentConfig config = app::attitude_config_from_arguments(args);
  const spacecraft::SimulatedData data =
      spacecraft::simulate(spacecraft::simulation_config(config), config.first_seed);
  const Eigen::Vector4d q = data.prior_attitude_mean.coeffs();
  return format_double(q(0)) + "," + format_double(q(1)) + "," + format_double(q(2)) + "," + format_double(q(3));
}

/// The t column of a CSV file as a times file.
std::string times_of(const std::string& csv_path, const std::string& times_path) {
  std::string text;
  for (const std::vector<double>& row : csv_rows(csv_path)) text += format_double(row[0]) + "\n";
  write_file(times_path, text);
  return times_path;
}

/// Every row of `estimate` (t,qx,qy,qz,qw,...) equals the dump's row (t,qx,qy,qz,qw) bit for bit,
/// up to the sign of q (the dump writes the truth's hemisphere).
void expect_same_attitudes(const std::string& dump_csv, const std::string& estimate_csv) {
  const auto expected = csv_rows(dump_csv), actual = csv_rows(estimate_csv);
  ASSERT_EQ(actual.size(), expected.size());
  ASSERT_GT(actual.size(), 10u);
  for (std::size_t k = 0; k < actual.size(); ++k) {
    ASSERT_EQ(actual[k][0], expected[k][0]) << "row " << k;
    double dot = 0.0;
    for (int i = 1; i <= 4; ++i) dot += actual[k][i] * expected[k][i];
    const double sign = dot < 0.0 ? -1.0 : 1.0;
    for (int i = 1; i <= 4; ++i) ASSERT_EQ(sign * actual[k][i], expected[k][i]) << "row " << k << ", column " << i;
  }
}

const std::vector<std::string> kGyroRun{"--duration", "0.05", "--made-window", "60", "--seeds", "1", "--estimators",
                                        "spl6,MEKF"};

class GyroRoundTrip : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = temp_path("gyro_dump");
    std::filesystem::remove_all(dir_);
    std::vector<std::string> args = kGyroRun;
    args.insert(args.end(), {"--dump", dir_});
    const Result r = attitude(args);
    ASSERT_EQ(r.code, 0) << r.err;
    prior_ = simulated_prior(kGyroRun);
    // The dump's prior_attitude.txt is that prior at full precision.
    ASSERT_EQ(read_file(dir_ + "/prior_attitude.txt"), prior_ + "\n");
  }
  std::vector<std::string> files() const {
    return {"estimate", "--gyro", dir_ + "/gyro.csv", "--sun", dir_ + "/sun.csv", "--tam", dir_ + "/tam.csv"};
  }
  static std::string dir_, prior_;
};
std::string GyroRoundTrip::dir_, GyroRoundTrip::prior_;

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

TEST_F(GyroRoundTrip, SplineEstimateIsTheInProcessOneBitForBit) {
  const std::string out = temp_path("spl6.csv");
  const Result r = attitude(with(files(), {"--estimator", "spl6", "--prior-attitude", prior_, "--times",
                                           times_of(dir_ + "/estimate_spl6.csv", temp_path("spl6_times.txt")),
                                           "--output", out}));
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_attitudes(dir_ + "/estimate_spl6.csv", out);
  EXPECT_NE(r.out.find("spl6, gyro-based (gyro, sun, tam)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("prior attitude    given (--prior-attitude)"), std::string::npos) << r.out;
}

TEST_F(GyroRoundTrip, MekfEstimateIsTheInProcessOneBitForBit) {
  const std::string out = temp_path("mekf.csv");
  const Result r = attitude(with(files(), {"--estimator", "MEKF", "--prior-attitude", prior_, "--output", out}));
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_attitudes(dir_ + "/estimate_MEKF.csv", out);
  EXPECT_NE(r.out.find("iterations        1 (filter)"), std::string::npos) << r.out;
}

TEST_F(GyroRoundTrip, SplineFilesAreWhatEvalReadsAndMatchTheCsv) {
  const std::string out = temp_path("q.csv"), spline = temp_path("q.json"), bias = temp_path("b.json"),
                    json = temp_path("summary.json"), times = temp_path("q_times.txt");
  write_file(times, "0\n10.25\n100\n180\n");
  const Result r = attitude(with(files(), {"--output", out, "--times", times, "--spline", spline, "--bias-spline", bias,
                                           "--json", json}));
  ASSERT_EQ(r.code, 0) << r.err;
  const Result e = eval({"--spline", spline, "--times", times, "--what", "value,omega_body"});
  ASSERT_EQ(e.code, 0) << e.err;
  const std::string eval_csv = temp_path("eval.csv");
  write_file(eval_csv, e.out);
  const auto a = csv_rows(out), b = csv_rows(eval_csv);
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k)
    for (int i = 0; i < 8; ++i) EXPECT_EQ(a[k][i], b[k][i]) << "row " << k << " column " << i;
  // The bias spline: an R3 spline whose values are bias-sized (the truth is 0 here; < 1 deg/h).
  const Result eb = eval({"--spline", bias, "--times", times});
  ASSERT_EQ(eb.code, 0) << eb.err;
  const std::string bias_csv = temp_path("bias.csv");
  write_file(bias_csv, eb.out);
  for (const auto& row : csv_rows(bias_csv))
    for (int i = 1; i <= 3; ++i) EXPECT_LT(std::abs(row[i]), 1.0 * 3.14159265358979 / 180.0 / 3600.0);
  // The σ columns: finite, positive, from one of the samples.
  for (const auto& row : a) {
    EXPECT_GT(row[8], 0.0);
    EXPECT_LT(row[8], 1.0);
    EXPECT_GE(row[9], 0.0);
  }
  const JsonValue doc = load_json_file(json);
  EXPECT_EQ(doc.find("estimator")->as_string(), "spl6");
  EXPECT_TRUE(doc.find("converged")->as_bool());
  EXPECT_EQ(doc.find("duration_s")->as_number(), 180.0);
  EXPECT_EQ(doc.find("files")->find("sun")->find("readings")->as_number(), 181.0);
  EXPECT_NE(doc.find("posterior_sigma")->find("max_deg"), nullptr);
  EXPECT_NE(doc.find("prior_attitude_source")->as_string().find("q-method"), std::string::npos);
}

TEST_F(GyroRoundTrip, RateAndSensorTimes) {
  const std::string out = temp_path("rate.csv");
  ASSERT_EQ(attitude(with(files(), {"--output", out, "--rate", "0.5"})).code, 0);
  const auto rows = csv_rows(out);
  ASSERT_EQ(rows.size(), 91u);  // t = 0, 2, ..., 180
  EXPECT_EQ(rows.back()[0], 180.0);
  ASSERT_EQ(attitude(with(files(), {"--output", out})).code, 0);
  EXPECT_EQ(csv_rows(out).size(), 181u);  // the sensor times
}

TEST_F(GyroRoundTrip, ShiftedClockGivesTheSameEstimateInFileTime) {
  // The same readings on a clock starting at t0 = 1000 s: the estimate at t0 + t is the one at t
  // (up to the rounding of the shifted times).
  const std::string shifted = temp_path("shifted");
  std::filesystem::create_directories(shifted);
  for (const char* name : {"gyro.csv", "sun.csv", "tam.csv"}) {
    std::istringstream in(read_file(dir_ + "/" + name));
    std::string line, text;
    std::getline(in, line);
    text = line + "\n";
    while (std::getline(in, line)) {
      const std::size_t comma = line.find(',');
      text += format_double(std::stod(line.substr(0, comma)) + 1000.0) + line.substr(comma) + "\n";
    }
    write_file(shifted + "/" + name, text);
  }
  const std::string a = temp_path("unshifted.csv"), b = temp_path("shifted.csv");
  ASSERT_EQ(attitude(with(files(), {"--output", a, "--estimator", "spl4"})).code, 0);
  const Result r = attitude({"estimate", "--gyro", shifted + "/gyro.csv", "--sun", shifted + "/sun.csv", "--tam",
                             shifted + "/tam.csv", "--output", b, "--estimator", "spl4"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("t = 1000 ... 1180 s (T = 180 s)"), std::string::npos) << r.out;
  const auto ra = csv_rows(a), rb = csv_rows(b);
  ASSERT_EQ(ra.size(), rb.size());
  for (std::size_t k = 0; k < ra.size(); ++k) {
    EXPECT_EQ(rb[k][0], ra[k][0] + 1000.0);
    double dot = 0.0;
    for (int i = 1; i <= 4; ++i) dot += ra[k][i] * rb[k][i];
    EXPECT_GT(std::abs(dot), std::cos(1e-6));  // within 2e-6 rad
  }
}

TEST_F(GyroRoundTrip, NonConvergenceExitsOneAndWritesNothing) {
  const std::string out = temp_path("never.csv");
  std::filesystem::remove(out);
  const Result r = attitude(with(files(), {"--max-iterations", "1", "--initial-guess", "constant-at-prior",
                                           "--prior-attitude", "1,0,0,0", "--output", out}));
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("error: spl6 did not converge: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("(no output written;"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST_F(GyroRoundTrip, BadTelemetryIsSkippedOrNamed) {
  // A sun file with an eclipse, a NaN row, a repeated row and a zero reference: skipped, reported.
  std::istringstream in(read_file(dir_ + "/sun.csv"));
  std::string line, text;
  std::getline(in, line);
  text = line + "\n";
  int k = 0;
  while (std::getline(in, line)) {
    if (k >= 60 && k < 120) {
      ++k;
      continue;  // eclipse
    }
    if (k == 10) text += "10,nan,0,0,1,0,0\n";
    text += line + "\n";
    if (k == 20) text += line + "\n";
    if (k == 30) text += "30.5,1,0,0,0,0,0\n";
    ++k;
  }
  const std::string sun = temp_path("bad_sun.csv");
  write_file(sun, text);
  const Result r = attitude({"estimate", "--gyro", dir_ + "/gyro.csv", "--sun", sun, "--tam", dir_ + "/tam.csv"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find(sun + ": skipped 3 of 124 rows (1 non-finite, 1 repeated time, 1 zero-length vector; lines 12, "
                             "24, 35)"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(sun + ": 1 gap longer than 5 periods (5 s), the longest 61 s from t = 59 s"), std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("sun 121 every 1 s (3 skipped) (1 gaps)"), std::string::npos) << r.out;
  // Reject: the same rows are errors naming file, line and column.
  const Result rej = attitude({"estimate", "--gyro", dir_ + "/gyro.csv", "--sun", sun, "--bad-readings", "reject"});
  EXPECT_EQ(rej.code, 1);
  EXPECT_NE(rej.err.find(sun + ":12:4: column 'x': 'nan' is not finite"), std::string::npos) << rej.err;
  // A wrong column count and an unsorted time.
  write_file(sun, "t,x,y,z,sx,sy,sz\n0,1,0,0,1,0,0\n2,1,0,0,1,0,0\n1,1,0,0,1,0,0\n3,1,0,0,1,0\n");
  const Result bad = attitude({"estimate", "--sun", sun, "--tam", dir_ + "/tam.csv"});
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find(sun + ":5:12: 6 fields, expected 7 (t,x,y,z,sx,sy,sz)"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find(sun + ":4:1: t = 1 s is before the previous reading's t = 2 s (line 3)"), std::string::npos) << bad.err;
  // No overlap.
  write_file(sun, "t,x,y,z,sx,sy,sz\n5000,1,0,0,1,0,0\n5001,1,0,0,1,0,0\n");
  const Result apart = attitude({"estimate", "--sun", sun, "--tam", dir_ + "/tam.csv"});
  EXPECT_EQ(apart.code, 1);
  EXPECT_NE(apart.err.find(sun + ": readings from t = 5000 s to 5001 s do not overlap those of the other files"),
            std::string::npos)
      << apart.err;
  // A times file outside the estimate.
  const std::string times = temp_path("outside.txt");
  write_file(times, "5\n\n900\n");
  const Result outside = attitude(with(files(), {"--output", temp_path("o.csv"), "--times", times}));
  EXPECT_EQ(outside.code, 1);
  EXPECT_NE(outside.err.find(times + ":3: time 900 is outside the estimate's range [0, 180]"), std::string::npos)
      << outside.err;
}

TEST_F(GyroRoundTrip, WarningsForBiasedSensorsAndUnobservableAxes) {
  // 300 nT on the TAM's x: the residuals say the data disagree with the assumed sigma.
  std::istringstream in(read_file(dir_ + "/tam.csv"));
  std::string line, text;
  std::getline(in, line);
  text = line + "\n";
  while (std::getline(in, line)) {
    const std::size_t a = line.find(','), b = line.find(',', a + 1);
    text += line.substr(0, a + 1) + format_double(std::stod(line.substr(a + 1, b - a - 1)) + 300.0) + line.substr(b) +
            "\n";
  }
  const std::string tam = temp_path("biased_tam.csv");
  write_file(tam, text);
  const Result biased = attitude({"estimate", "--gyro", dir_ + "/gyro.csv", "--sun", dir_ + "/sun.csv", "--tam", tam});
  ASSERT_EQ(biased.code, 0) << biased.err;
  EXPECT_NE(biased.err.find("warning: tam residuals are "), std::string::npos) << biased.err;
  EXPECT_NE(biased.err.find("sigma RMS: its assumed sigma is too small or the data disagree"), std::string::npos);
  const Result clean = attitude(files());
  EXPECT_EQ(clean.err.find("warning"), std::string::npos) << clean.err;
  EXPECT_NE(clean.out.find("  warnings          none"), std::string::npos) << clean.out;
  // Gyro and sun alone over 180 s: the rotation about the sun line is not determined; no q-method.
  const Result sun_only = attitude({"estimate", "--gyro", dir_ + "/gyro.csv", "--sun", dir_ + "/sun.csv"});
  ASSERT_EQ(sun_only.code, 0) << sun_only.err;
  EXPECT_NE(sun_only.err.find("prior attitude: identity (one bearing sensor: no q-method;"), std::string::npos)
      << sun_only.err;
  EXPECT_NE(sun_only.err.find("is poorly determined: posterior sigma "), std::string::npos) << sun_only.err;
}

TEST(AttitudeEstimateCommand, DynamicsEstimateIsTheInProcessOneBitForBit) {
  const std::vector<std::string> run{"--duration", "0.05", "--made-window", "60", "--seeds", "1", "--estimators",
                                     "spl4", "--sensors", "sun,tam", "--thruster-factor", "0.5"};
  const std::string dir = temp_path("dyn_dump");
  std::filesystem::remove_all(dir);
  ASSERT_EQ(attitude(with(run, {"--dump", dir})).code, 0);
  const std::string model = temp_path("model.json");
  write_file(model, R"({"inertia": [27, 17, 25], "thruster_factor": 0.5})");
  const std::string out = temp_path("dyn.csv");
  const Result r = attitude({"estimate", "--sun", dir + "/sun.csv", "--tam", dir + "/tam.csv", "--estimator", "spl4",
                             "--model", model, "--prior-attitude", simulated_prior(run), "--times",
                             times_of(dir + "/estimate_spl4.csv", temp_path("dyn_times.txt")), "--output", out});
  ASSERT_EQ(r.code, 0) << r.err;
  expect_same_attitudes(dir + "/estimate_spl4.csv", out);
  EXPECT_NE(r.out.find("spl4, dynamics-based (sun, tam)"), std::string::npos) << r.out;
  // Without the model's thruster torque the estimate differs (the model is used).
  const std::string plain = temp_path("dyn_plain.csv");
  ASSERT_EQ(attitude({"estimate", "--sun", dir + "/sun.csv", "--tam", dir + "/tam.csv", "--estimator", "spl4",
                      "--prior-attitude", simulated_prior(run), "--output", plain})
                .code,
            0);
  EXPECT_NE(read_file(plain), read_file(out));
  // A bad model file names the position.
  write_file(model, R"({"inertia": [27, -17, 25]})");
  const Result bad = attitude({"estimate", "--sun", dir + "/sun.csv", "--tam", dir + "/tam.csv", "--model", model});
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find(model + ":1:13: inertia: "), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("expected a symmetric positive-definite matrix"), std::string::npos) << bad.err;
  write_file(model, R"({"mass": 3})");
  const Result unknown = attitude({"estimate", "--sun", dir + "/sun.csv", "--tam", dir + "/tam.csv", "--model", model});
  EXPECT_NE(unknown.err.find(model + ":1:10: unknown member 'mass'"), std::string::npos) << unknown.err;
}

TEST(AttitudeEstimateCommand, UsageErrorsExitTwo) {
  const auto usage = [](const std::vector<std::string>& args, const std::string& message) {
    std::vector<std::string> a{"estimate"};
    a.insert(a.end(), args.begin(), args.end());
    const Result r = attitude(a);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("ctopt attitude estimate: " + message), std::string::npos) << r.err;
  };
  usage({"--gyro", "g.csv"}, "no --sun or --tam given, expected at least one bearing sensor");
  usage({"--sun", "s.csv", "--estimator", "MEKF", "--rate", "1", "--output", "o.csv"},
        "--rate cannot be used with --estimator MEKF: it estimates only at its filter times");
  usage({"--sun", "s.csv", "--estimator", "MEKF", "--spline", "s.json"}, "--spline cannot be used with --estimator MEKF");
  usage({"--sun", "s.csv", "--rate", "1", "--times", "t.txt", "--output", "o"}, "--rate and --times both given");
  usage({"--sun", "s.csv", "--rate", "1"}, "--rate given without --output");
  usage({"--sun", "s.csv", "--bias-spline", "b.json"}, "--bias-spline needs --gyro");
  usage({"--sun", "s.csv", "--gyro", "g.csv", "--model", "m.json"}, "--model given with --gyro");
  usage({"--sun", "s.csv", "--gyro-sigma", "1e-6"}, "--gyro-sigma given without --gyro");
  usage({"--sun", "s.csv", "--tam-sigma", "10"}, "--tam-sigma given without --tam");
  usage({"--sun", "s.csv", "--estimator", "spl99"}, "--estimator 'spl99': spline order 99 is outside 2 ... 16");
  usage({"--sun", "s.csv", "--prior-attitude", "1,2,3"}, "--prior-attitude '1,2,3': expected 4 comma-separated numbers");
  usage({"--sun", "s.csv", "--prior-attitude", "0,0,0,0"}, "--prior-attitude '0,0,0,0': length 0");
  usage({"--sun", "s.csv", "--sun-sigma", "-1"}, "--sun-sigma -1: out of range");
  usage({"--sun", "s.csv", "--bad-readings", "maybe"}, "--bad-readings 'maybe': ");
  usage({"--sun", "s.csv", "--frobnicate"}, "unknown option '--frobnicate'");
}

TEST_F(GyroRoundTrip, VandersteenReportsNoRateResidual) {
  const Result r = attitude(with(files(), {"--estimator", "splVan"}));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("  residuals         sun "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  knot spacing      1 s"), std::string::npos) << r.out;
}

TEST_F(GyroRoundTrip, EstimatorConfigurationErrorsExitTwo) {
  const Result van = attitude({"estimate", "--sun", dir_ + "/sun.csv", "--tam", dir_ + "/tam.csv", "--estimator",
                               "splVan"});
  EXPECT_EQ(van.code, 2);
  EXPECT_NE(van.err.find("--estimator splVan: splVan needs the gyroscope"), std::string::npos) << van.err;
  const Result knots = attitude(with(files(), {"--estimator", "splVan", "--knot-spacing", "2"}));
  EXPECT_EQ(knots.code, 2);
  EXPECT_NE(knots.err.find("expected the sensor period 1 s"), std::string::npos) << knots.err;
}

TEST(AttitudeEstimateCommand, HelpListsEveryOptionWithUnits) {
  const Result r = attitude({"estimate", "--help"});
  ASSERT_EQ(r.code, 0);
  for (const char* text : {"--gyro FILE", "--sun FILE", "--tam FILE", "--estimator NAME", "--knot-spacing S",
                           "--gyro-sigma RAD_PER_S", "--sun-sigma RAD", "--tam-sigma NT", "--prior-attitude X,Y,Z,W",
                           "--prior-attitude-sigma DEG", "--prior-bias-sigma DEG_PER_H", "--model FILE", "--rate HZ",
                           "--times FILE", "--spline FILE", "--bias-spline FILE", "--json FILE", "(default: spl6)",
                           "field vector at the"})
    EXPECT_NE(r.out.find(text), std::string::npos) << text;
  const Result top = attitude({"--help"});
  EXPECT_NE(top.out.find("ctopt attitude estimate"), std::string::npos);
}

}  // namespace
}  // namespace ctopt
