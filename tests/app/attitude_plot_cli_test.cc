// Tests of `ctopt attitude plot` (app/attitude_plot_command.cc, scripts/plot_results.py), through the
// built `ctopt` program (path from CMake, cli_paths.hpp) and in-process. matplotlib (Debian
// python3-matplotlib) must be installed: a missing one is a failure that says to run
// scripts/install-deps.sh.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/cli_paths.hpp"
#include "command.hpp"
#include "common/cli_test_support.hpp"
#include "ctopt/core/json.hpp"


namespace ctopt {
namespace {

using Result = test_support::CommandResult;

std::string temp_path(const std::string& name) { return test_support::temp_path("ctopt_plot_", name); }

Result cli(const std::string& args, const std::string& environment = "") {
  return test_support::run_program(environment + test_support::cli_path(), args, temp_path("stderr.txt"));
}

Result attitude(const std::vector<std::string>& args) { return test_support::run_command(app::run_attitude, args); }

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = temp_path(name);
  std::ofstream(path) << text;
  return path;
}

/// Fails (does not skip) when matplotlib is missing, then checks the PNG.
void expect_png(const Result& r, const std::string& png) {
  if (r.err.find("matplotlib is not available") != std::string::npos)
    FAIL() << "matplotlib is missing: run scripts/install-deps.sh (Debian package python3-matplotlib). " << r.err;
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("wrote " + png), std::string::npos) << r.out;
  std::ifstream in(png, std::ios::binary);
  ASSERT_TRUE(in) << png << " was not written";
  std::string head(8, '\0');
  in.read(head.data(), 8);
  EXPECT_EQ(head, std::string("\x89PNG\r\n\x1a\n", 8)) << png << " is not a PNG";
  EXPECT_GT(std::filesystem::file_size(png), 10000u) << png << " is suspiciously small";
}

constexpr const char* kSweep = R"({"preset": "sun-tam",
 "parameter": {"name": "knot_spacing", "label": "time between knots", "unit": "s", "log_scale": true,
               "values": [1, 2, 4]},
 "config": {"sensors": ["sun", "tam"], "duration_h": 0.2, "estimators": ["spl2", "spl4"]},
 "results": [
  {"value": 1, "estimator": "spl2", "mean_deg": 0.01, "std_deg": 0.002, "made_deg": [0.01, 0.012, null], "failed": [2]},
  {"value": 2, "estimator": "spl2", "mean_deg": 0.02, "std_deg": 0.003, "made_deg": [0.02, 0.023, 0.018], "failed": []},
  {"value": 4, "estimator": "spl2", "mean_deg": null, "std_deg": null, "made_deg": [null, null, null], "failed": [0, 1, 2]},
  {"value": 1, "estimator": "spl4", "mean_deg": 0.005, "std_deg": 0.001, "made_deg": [0.004, 0.006, 0.005], "failed": []},
  {"value": 2, "estimator": "spl4", "mean_deg": 0.006, "std_deg": null, "made_deg": [0.006, null, null], "failed": [1, 2]},
  {"value": 4, "estimator": "spl4", "mean_deg": 0.009, "std_deg": 0.001, "made_deg": [0.009, 0.01, 0.008], "failed": []}]})";

constexpr const char* kRun = R"({"preset": "default", "parameter": null,
 "config": {"sensors": ["gyro", "sun", "tam"], "duration_h": 0.2, "estimators": ["spl2", "spl4", "spl6", "MEKF"]},
 "results": [
  {"value": null, "estimator": "spl2", "mean_deg": 0.0031, "std_deg": 0.0004, "made_deg": [0.003, 0.0035], "failed": []},
  {"value": null, "estimator": "spl4", "mean_deg": 0.0021, "std_deg": 0.0003, "made_deg": [0.002, 0.0025], "failed": []},
  {"value": null, "estimator": "spl6", "mean_deg": null, "std_deg": null, "made_deg": [null, null], "failed": [0, 1]},
  {"value": null, "estimator": "MEKF", "mean_deg": 0.05, "std_deg": null, "made_deg": [0.05, null], "failed": [1]}]})";

constexpr const char* kTiming = R"({"preset": "sun-tam",
 "parameter": {"name": "knot_spacing", "label": "time between knots", "unit": "s", "log_scale": true, "values": [1, 2]},
 "config": {"sensors": ["sun", "tam"], "estimators": ["spl4"]},
 "results": [
  {"value": 1, "estimator": "spl4", "mean_deg": 0.01, "std_deg": 0.002, "made_deg": [0.01, 0.012], "failed": [],
   "seconds_per_iteration": [0.011, 0.012]},
  {"value": 2, "estimator": "spl4", "mean_deg": 0.01, "std_deg": 0.002, "made_deg": [0.01, null], "failed": [1],
   "seconds_per_iteration": [0.010, null]}]})";

constexpr const char* kIterations = R"({"preset": "gyro-tam", "parameter": null,
 "config": {"sensors": ["gyro", "tam"], "estimators": ["spl2", "spl10"]},
 "results": [
  {"value": null, "estimator": "spl2", "mean_deg": 0.01, "std_deg": 0.001, "made_deg": [0.01, 0.011], "failed": [],
   "made_per_iteration_deg": [[120, 40, 5, 0.5, 0.02], [119, 38, 6, 0.4]]},
  {"value": null, "estimator": "spl10", "mean_deg": null, "std_deg": null, "made_deg": [null, null], "failed": [0, 1],
   "made_per_iteration_deg": [[120, 150, 170], null]}]})";

TEST(AttitudePlotCli, DrawsASweep) {
  const std::string json = write_file("sweep.json", kSweep), png = temp_path("sweep.png");
  std::filesystem::remove(png);
  expect_png(cli("attitude plot " + json + " --output " + png), png);
}

TEST(AttitudePlotCli, DrawsTimePerIterationAndMadeOverIterations) {
  const std::string timing = write_file("timing.json", kTiming), png1 = temp_path("timing.png");
  const std::string iterations = write_file("iterations.json", kIterations), png2 = temp_path("iterations.png");
  std::filesystem::remove(png1);
  std::filesystem::remove(png2);
  expect_png(cli("attitude plot " + timing + " --output " + png1), png1);
  expect_png(cli("attitude plot " + iterations + " --output " + png2), png2);
}

/// In-process through run_attitude (the subcommand dispatch), with the short option.
TEST(AttitudePlotCli, DrawsOneRunAsBarsThroughTheAttitudeCommand) {
  const std::string json = write_file("run.json", kRun), png = temp_path("run.png");
  std::filesystem::remove(png);
  expect_png(attitude({"plot", json, "-o", png}), png);
}

TEST(AttitudePlotCli, ApproximationStudyToHeatMaps) {
  const std::string json = temp_path("study.json"), png = temp_path("study.png");
  std::filesystem::remove(png);
  const Result study = cli("attitude approximation --orders 2..4 --s-over-n 4,8,16 --amplitudes 10,90 --durations none "
                           "--json " + json);
  ASSERT_EQ(study.code, 0) << study.err;
  EXPECT_NE(study.out.find("sinusoid A=90deg (T = 5 s, N = 5)"), std::string::npos) << study.out;
  EXPECT_NE(study.out.find("O=4"), std::string::npos) << study.out;
  EXPECT_NE(study.err.find("9/18 fits done"), std::string::npos) << study.err;  // progress on stderr
  const JsonValue doc = load_json_file(json);
  EXPECT_EQ(doc.find("kind")->as_string(), "approximation-study");
  EXPECT_EQ(doc.find("preset")->as_string(), "fig16");
  EXPECT_EQ(doc.find("trajectories")->as_array().size(), 2u);
  expect_png(cli("attitude plot " + json + " --output " + png), png);
}

TEST(AttitudePlotCli, MalformedInputIsExitOneNamingTheFileAndTheMember) {
  const std::string png = temp_path("bad.png");
  const std::string broken = write_file("broken.json", R"({"preset": null, "parameter": null)");
  Result r = cli("attitude plot " + broken + " --output " + png);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("ctopt attitude plot: error: " + broken + ": not valid JSON: line 1"), std::string::npos) << r.err;

  const std::string missing = write_file("missing.json", R"({"preset": null, "parameter": null,
    "config": {"estimators": ["spl4"]}, "results": [{"value": null, "mean_deg": 1, "std_deg": null,
    "made_deg": [1], "failed": []}]})");
  r = cli("attitude plot " + missing + " --output " + png);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find(missing + ": member 'results[0].estimator' is missing"), std::string::npos) << r.err;

  const std::string wrong = write_file("wrong.json", R"({"preset": null, "parameter": {"name": "x"},
    "config": {"estimators": []}, "results": []})");
  r = cli("attitude plot " + wrong + " --output " + png);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("member 'parameter.label' is missing"), std::string::npos) << r.err;

  const std::string study = write_file("study_bad.json", R"({"kind": "approximation-study", "orders": [2],
    "s_over_n": [1, 2], "trajectories": [{"name": "x", "error_deg": [[1]]}]})");
  r = cli("attitude plot " + study + " --output " + png);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("member 'trajectories[0].error_deg[0]' has 1 values, expected one per S/N (2)"),
            std::string::npos)
      << r.err;

  r = cli("attitude plot " + temp_path("does_not_exist.json") + " --output " + png);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("does_not_exist.json': no such file"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(png));
}

TEST(AttitudePlotCli, BadCommandLinesAreUsageErrors) {
  const std::string json = write_file("usage.json", kRun);
  Result r = cli("attitude plot " + json + " --output " + temp_path("fig.jpg"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("fig.jpg': expected a file name ending in .png"), std::string::npos) << r.err;
  r = cli("attitude plot " + json);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing option --output FIG.png"), std::string::npos) << r.err;
  r = cli("attitude plot --output x.png");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing the results file RESULTS.json"), std::string::npos) << r.err;
  r = cli("attitude plot " + json + " --output x.png --dpi 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown option '--dpi'"), std::string::npos) << r.err;
  // A directory that does not exist is not a usage error: exit 1 like an unreadable input.
  r = cli("attitude plot " + json + " --output /nonexistent_dir_ctopt/fig.png");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("directory '/nonexistent_dir_ctopt' does not exist"), std::string::npos) << r.err;
}

TEST(AttitudePlotCli, MissingToolsNameWhatToInstall) {
  const std::string json = write_file("tools.json", kRun), png = temp_path("tools.png");
  Result r = cli("attitude plot " + json + " --output " + png, "CTOPT_PYTHON=/nonexistent/python3 ");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("python3 cannot be started (tried: /nonexistent/python3); install the Debian packages python3 "
                       "and python3-matplotlib"),
            std::string::npos)
      << r.err;
  // A python3 that does not see the system's packages (-S: no site directories) has no matplotlib.
  const std::string bare = write_file("bare_python.sh", "#!/bin/sh\nexec /usr/bin/python3 -S \"$@\"\n");
  std::filesystem::permissions(bare, std::filesystem::perms::owner_all);
  r = cli("attitude plot " + json + " --output " + png, "CTOPT_PYTHON=" + bare + " ");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("matplotlib is not available to python3 (tried: " + bare +
                       "); install the Debian package python3-matplotlib"),
            std::string::npos)
      << r.err;
  r = cli("attitude plot " + json + " --output " + png, "CTOPT_PLOT_SCRIPT=/nonexistent/plot_results.py ");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("cannot find the plot script plot_results.py (tried: /nonexistent/plot_results.py)"),
            std::string::npos)
      << r.err;
}

TEST(AttitudePlotCli, HelpListsEveryOption) {
  const Result plot = attitude({"plot", "--help"});
  EXPECT_EQ(plot.code, 0);
  for (const char* part : {"usage: ctopt attitude plot RESULTS.json --output FIG.png", "-o, --output FIG.png",
                           "CTOPT_PYTHON", "python3-matplotlib", "exit status"})
    EXPECT_NE(plot.out.find(part), std::string::npos) << part << "\n" << plot.out;
  const Result approx = attitude({"approximation", "--help"});
  EXPECT_EQ(approx.code, 0);
  for (const char* part : {"usage: ctopt attitude approximation [options]", "--orders LIST", "(default: 2..9)",
                           "--s-over-n LIST", "--amplitudes LIST", "deg", "--durations LIST", "hours", "--seed K",
                           "--samples-per-segment N", "--threads N", "--quick", "--json FILE", "exit status"})
    EXPECT_NE(approx.out.find(part), std::string::npos) << part << "\n" << approx.out;
}

}  // namespace
}  // namespace ctopt
