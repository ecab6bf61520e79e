// Tests of `ctopt attitude` (app/attitude_command.cc): called directly with string streams, and
// through the built `ctopt` program (path from CMake, cli_paths.hpp).
#include <algorithm>
#include <cstdio>
#include <filesystem>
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
#include "common/json_test_support.hpp"
#include "ctopt/core/json.hpp"
#include "ctopt/experiments/spacecraft/experiment.hpp"
#include "ctopt/experiments/spacecraft/presets.hpp"


namespace ctopt {
namespace {

using Result = test_support::CommandResult;

Result attitude(const std::vector<std::string>& args) { return test_support::run_command(app::run_attitude, args); }

std::string temp_path(const std::string& name) { return test_support::temp_path("ctopt_attitude_", name); }

std::vector<std::string> lines_of(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> keys(const JsonValue& object) {
  std::vector<std::string> out;
  for (const auto& [k, v] : object.as_object()) out.push_back(k);
  return out;
}

using test_support::without_timing;

// A short real run: T = 0.02 h = 72 s, MADE(36 s), 2 seeds, spl4.
const std::vector<std::string> kShortRun{"--duration", "0.02", "--made-window", "36", "--seeds", "2",
                                         "--estimators", "spl4"};

std::vector<std::string> with(std::vector<std::string> args, const std::vector<std::string>& more) {
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

TEST(AttitudeCommand, DryRunPrintsTheConfigurationAndRunsNothing) {
  const std::string json = temp_path("dry.json"), dump = temp_path("dry_dump");
  std::filesystem::remove(json);
  std::filesystem::remove_all(dump);
  const Result r = attitude({"--preset", "sun-tam", "--estimators", "spl6", "--seeds", "7", "--json", json, "--dump", dump,
                             "--dry-run"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // no progress: nothing ran
  const std::string first = "ctopt attitude: --dry-run: the options are valid; this configuration would run:\n";
  ASSERT_EQ(r.out.rfind(first, 0), 0u) << r.out;
  const JsonValue config = parse_json(r.out.substr(first.size()), "dry-run output");
  ASSERT_NE(config.find("seeds"), nullptr);
  EXPECT_EQ(config.find("seeds")->as_number(), 7);
  EXPECT_EQ(*config.find("estimators"), parse_json(R"(["spl6"])", "expected"));
  EXPECT_EQ(*config.find("sensors"), parse_json(R"(["sun", "tam"])", "expected"));
  EXPECT_FALSE(std::filesystem::exists(json));
  EXPECT_FALSE(std::filesystem::exists(dump));
  // A sweep says how many values it would run.
  const Result sweep = attitude({"--preset", "fig5", "--sweep-points", "3", "--dry-run"});
  ASSERT_EQ(sweep.code, 0) << sweep.err;
  EXPECT_NE(sweep.out.find("would run at 3 sweep values:"), std::string::npos) << sweep.out;
  // Invalid options are usage errors as without --dry-run; subcommands do not take it.
  const Result bad = attitude({"--noise-factor", "-1", "--dry-run"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--noise-factor -1"), std::string::npos) << bad.err;
  const Result merge = attitude({"merge", json, "--output", json, "--dry-run"});
  EXPECT_EQ(merge.code, 2);
  EXPECT_NE(merge.err.find("unknown option '--dry-run'"), std::string::npos) << merge.err;
}

TEST(AttitudeCommand, HelpListsEveryOptionWithItsDefault) {
  const Result r = attitude({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.err, "");
  for (const char* s :
       {"usage: ctopt attitude [options]", "--sensors LIST", "--sensor-period S", "--duration H", "--estimators LIST",
        "--knot-spacing S", "--noise-factor F", "--thruster-factor F", "--prior-error DEG",
        "--initial-bias DEG_PER_H", "--made-window S", "--accel-penalty X", "--max-iterations N", "--allow-failed", "--seeds N", "--first-seed K",
        "--threads N", "--preset NAME", "--list-presets", "--json FILE", "--dump DIR", "--verbose", "--dry-run", "-h, --help",
        "--sweep-points N", "--shard K/N", "--test-max-duration H", "for tests", "ctopt attitude merge",
        "(default: gyro,sun,tam)", "(default: spl2,spl4,spl6,splVan,MEKF)", "(default: 100)", "(default: 0.2)",
        "(default: 120)", "(default: 10000)", "default: 1000)", "hours", "deg/h", "exit status", "truth.csv", "\"made_deg\""})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  // -h anywhere wins over a bad value elsewhere.
  EXPECT_EQ(attitude({"--seeds", "0", "-h"}).code, 0);
}

TEST(AttitudeCommand, UsageErrorsExitTwoNamingTheFlagTheValueAndTheRange) {
  const struct {
    std::vector<std::string> args;
    const char* message;
  } cases[] = {
      {{"--sensors", "gyro,gps"}, "--sensors 'gyro,gps': unknown sensor 'gps', expected a comma-separated list of gyro, sun, tam"},
      {{"--sensors", "gyro"}, "--sensors gyro: no bearing sensor, expected at least one of sun, tam"},
      {{"--estimators", "spl1"}, "--estimators 'spl1': spline order 1 is outside 2 ... 16, expected splO with O = 2 ... 16"},
      {{"--estimators", "spl4,spl17"}, "--estimators 'spl17': spline order 17 is outside 2 ... 16"},
      {{"--estimators", "mekf"}, "--estimators 'mekf': unknown estimator 'mekf'"},
      {{"--sensors", "sun,tam", "--estimators", "splVan"}, "--estimators 'splVan': splVan needs the gyroscope"},
      {{"--sensors", "tam", "--estimators", "spl4,spl2"}, "--estimators 'spl2': spl2 cannot use the dynamics model"},
      {{"--preset", "fig8", "--estimators", "spl2"}, "--estimators 'spl2': spl2 cannot use the dynamics model"},
      {{"--knot-spacing", "2", "--estimators", "splVan"}, "--estimators 'splVan': splVan: knot spacing 2 s, expected the sensor period 1 s"},
      {{"--estimators", "spl4,spl4"}, "--estimators 'spl4,spl4': estimator 'spl4' given twice"},
      {{"--seeds", "0"}, "--seeds 0: out of range, expected an integer >= 1"},
      {{"--seeds", "2.5"}, "--seeds 2.5: not an integer, expected an integer >= 1"},
      {{"--seeds", "many"}, "--seeds 'many': not an integer"},
      {{"--threads", "0"}, "--threads 0: out of range, expected an integer >= 1"},
      {{"--max-iterations", "0"}, "--max-iterations 0: out of range, expected an integer in [1, 1000000]"},
      {{"--max-iterations", "1.5"}, "--max-iterations 1.5: not an integer"},
      {{"--noise-factor", "0"}, "--noise-factor 0: out of range, expected a number > 0"},
      {{"--sensor-period", "-1"}, "--sensor-period -1: out of range, expected a number of seconds > 0"},
      {{"--sensor-period", "1000"}, "--sensor-period 1000 s: longer than the duration T = 720 s (--duration 0.2 h)"},
      {{"--sensor-period", "1e-6"}, "--sensor-period 1e-06 s: gives 720000001 readings per sensor over the duration T = 720 s (--duration 0.2 h), expected at most 1e8"},
      {{"--duration", "nan"}, "--duration 'nan': not a finite number, expected a number of hours > 0"},
      {{"--duration", "0.02"}, "--made-window 100 s: longer than the duration T = 72 s (--duration 0.02 h), expected a window in ]0, 72 s]"},
      {{"--knot-spacing", "0"}, "--knot-spacing 0: out of range, expected a number of seconds > 0"},
      {{"--prior-error", "200"}, "--prior-error 200: out of range, expected an angle in [0, 180] deg"},
      {{"--thruster-factor", "-1"}, "--thruster-factor -1: out of range, expected a number >= 0 (1 = 100 %)"},
      {{"--first-seed", "-1"}, "--first-seed -1: out of range, expected an integer in [0, 2^53]"},
      {{"--preset", "fig99"}, "--preset 'fig99': unknown preset, expected one of default, gyro-tam, sun-tam, tam, fig3, "},
      {{"--bogus"}, "unknown option '--bogus' (see ctopt attitude --help)"},
      {{"--bogus=3"}, "unknown option '--bogus'"},
      {{"extra"}, "unexpected argument 'extra'"},
      {{"--seeds"}, "option --seeds needs a value"},
      {{"--dump", "--dry-run"}, "option --dump needs a value, not the option '--dry-run'"},
      {{"--json", "--seeds=3"}, "option --json needs a value, not the option '--seeds'"},
      {{"--seeds", "2", "--seeds", "3"}, "option --seeds given twice"},
      {{"--json", ""}, "option --json needs a non-empty value"},
      // Sweeps, shards, the test cap.
      {{"--sweep-points", "1"}, "--sweep-points 1: out of range, expected an integer >= 2"},
      {{"--preset", "fig5", "--sweep-points", "8"},
       "--sweep-points 8: out of range, expected an integer in 2 ... 7 (the sweep over noise_factor has 7 values)"},
      {{"--sweep-points", "2"},
       "--sweep-points 2: the configuration without --preset has no sweep, expected a --preset with a sweep (figN, "
       "see --list-presets)"},
      {{"--preset", "tam", "--sweep-points", "3"}, "--sweep-points 3: the preset tam has no sweep"},
      {{"--preset", "fig5", "--noise-factor", "2"},
       "--noise-factor cannot be given with --preset fig5: the preset sweeps noise_factor (--noise-factor) over 7 "
       "values, expected no --noise-factor (use --sweep-points N for fewer values)"},
      {{"--preset", "fig3", "--duration", "1"}, "--duration cannot be given with --preset fig3: the preset sweeps duration_h"},
      {{"--preset", "fig4", "--prior-error", "1"}, "--prior-error cannot be given with --preset fig4"},
      {{"--preset", "fig6", "--thruster-factor", "1"}, "--thruster-factor cannot be given with --preset fig6"},
      {{"--preset", "fig11", "--sensor-period", "2"}, "--sensor-period cannot be given with --preset fig11"},
      {{"--preset", "fig15", "--knot-spacing", "2"}, "--knot-spacing cannot be given with --preset fig15"},
      {{"--shard", "3"}, "--shard '3': not of the form K/N, expected K/N with integers 0 <= K < N, e.g. --shard 0/8"},
      {{"--shard", "a/b"}, "--shard 'a/b': not of the form K/N"},
      {{"--shard", "4/4"}, "--shard 4/4: out of range, expected K/N with integers 0 <= K < N"},
      {{"--shard", "0/101"}, "--shard 0/101: 101 shards of --seeds 100, expected at most one shard per seed (N <= 100)"},
      {{"--shard", "0/2", "--seeds", "1"}, "--shard 0/2: 2 shards of --seeds 1"},
      {{"--test-max-duration", "0"}, "--test-max-duration 0: out of range, expected a number of hours > 0"},
      {{"--preset", "fig12", "--test-max-duration", "0.01"},
       "sweep value knot_spacing_s = 45: --knot-spacing 45 s: longer than the duration T = 36 s (capped by "
       "--test-max-duration 0.01 h)"},
  };
  for (const auto& c : cases) {
    const Result r = attitude(c.args);
    EXPECT_EQ(r.code, 2) << c.message;
    EXPECT_EQ(r.err.rfind("ctopt attitude: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << "stderr: " << r.err << "\nexpected: " << c.message;
    EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
    EXPECT_EQ(r.out, "");
  }
}

TEST(AttitudeCommand, RobustLossFlags) {
  const Result help = attitude({"--help"});
  for (const char* s : {"--loss KIND", "none, huber or cauchy (the MEKF ignores it; default: none)", "--loss-scale SIGMA",
                        "noise sigma, > 0 (default: 5)"})
    EXPECT_NE(help.out.find(s), std::string::npos) << s;
  const struct {
    std::vector<std::string> args;
    const char* message;
  } cases[] = {
      {{"--loss", "tukey"}, "--loss 'tukey': robust loss 'tukey', expected none, huber or cauchy"},
      {{"--loss-scale", "0"}, "--loss-scale 0: out of range, expected a number of sigma > 0"},
      {{"--loss-scale", "x"}, "--loss-scale 'x': not a finite number, expected a number of sigma > 0"},
  };
  for (const auto& c : cases) {
    const Result r = attitude(c.args);
    EXPECT_EQ(r.code, 2) << c.message;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << "stderr: " << r.err << "\nexpected: " << c.message;
    EXPECT_EQ(r.out, "");
  }
  const Result run = attitude(with(kShortRun, {"--loss", "huber", "--loss-scale", "4"}));
  EXPECT_EQ(run.code, 0) << run.err;
  EXPECT_NE(run.out.find("spl4"), std::string::npos) << run.out;
}

TEST(AttitudeCommand, ListPresets) {
  const Result r = attitude({"--list-presets"});
  EXPECT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> lines = lines_of(r.out);
  // Every entry of the registry, experiments and approximation studies (fig16, fig16-quick) alike.
  ASSERT_EQ(lines.size(), spacecraft::experiment_presets().size() + 2);
  ASSERT_EQ(lines.size(), spacecraft::preset_entries().size());
  EXPECT_EQ(lines[lines.size() - 2].rfind("fig16 ", 0), 0u);
  EXPECT_EQ(lines.back().rfind("fig16-quick ", 0), 0u);
  for (std::size_t i = 0; i < spacecraft::preset_entries().size(); ++i) {
    const spacecraft::PresetEntry& p = spacecraft::preset_entries()[i];
    EXPECT_EQ(lines[i].rfind(p.name + " ", 0), 0u) << lines[i];
    EXPECT_NE(lines[i].find(p.caption), std::string::npos) << lines[i];
  }
  EXPECT_NE(lines[0].find("T = 0.2 h"), std::string::npos);
  // One preset per figure of Section V, each caption naming it.
  for (const char* fig : {"fig3", "fig4", "fig5", "fig6", "fig7", "fig8", "fig9", "fig10", "fig11", "fig12",
                          "fig12-gyro", "fig13", "fig14", "fig15", "fig15-gyro", "fig16"}) {
    const auto line = std::find_if(lines.begin(), lines.end(),
                                   [&](const std::string& l) { return l.rfind(std::string(fig) + " ", 0) == 0; });
    ASSERT_NE(line, lines.end()) << fig;
    EXPECT_NE(line->find("Fig. " + std::string(fig).substr(3, 2)), std::string::npos) << *line;
  }
}

std::vector<std::string> read_lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

TEST(AttitudeCommand, ShortRealRunPrintsTheTableWritesJsonAndDump) {
  const std::string json = temp_path("run.json");
  const std::filesystem::path dump = temp_path("dump");
  std::filesystem::remove_all(dump);
  const Result r = attitude(with(kShortRun, {"--json", json, "--dump", dump.string()}));
  ASSERT_EQ(r.code, 0) << r.err;
  // The table: a title, the header, one row.
  const std::vector<std::string> table = lines_of(r.out);
  ASSERT_EQ(table.size(), 3u) << r.out;
  EXPECT_EQ(table[0], "MADE(36 s) in deg over 2 seeds (0 ... 1); T = 0.02 h, sensors gyro,sun,tam every 1 s");
  EXPECT_EQ(table[1].rfind("estimator  MADE mean deg  MADE std deg  MADE max deg  failed", 0), 0u) << table[1];
  EXPECT_EQ(table[2].rfind("spl4 ", 0), 0u) << table[2];
  // Progress on stderr (not a terminal here: plain lines).
  EXPECT_NE(r.err.find("ctopt attitude: seeds 0/2 done"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ctopt attitude: seeds 2/2 done"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\r'), std::string::npos);

  // The JSON parses back with ctopt's parser and has the specified members.
  const JsonValue doc = load_json_file(json);
  EXPECT_EQ(keys(doc),
            (std::vector<std::string>{"preset", "parameter", "config", "shard", "seed_numbers", "results"}));
  EXPECT_TRUE(doc.find("preset")->is_null());  // no --preset given
  EXPECT_TRUE(doc.find("parameter")->is_null());
  EXPECT_TRUE(doc.find("shard")->is_null());
  EXPECT_EQ(write_json(*doc.find("seed_numbers"), -1), "[0,1]");
  const JsonValue& config = *doc.find("config");
  EXPECT_EQ(config.find("duration_h")->as_number(), 0.02);
  EXPECT_EQ(config.find("duration_s")->as_number(), 72.0);
  EXPECT_EQ(config.find("made_window_s")->as_number(), 36.0);
  EXPECT_EQ(config.find("seeds")->as_number(), 2.0);
  EXPECT_EQ(config.find("sensor_period_s")->as_number(), 1.0);  // the default preset's value
  EXPECT_EQ(config.find("prior_error_deg")->as_number(), 120.0);
  EXPECT_EQ(write_json(*config.find("estimators"), -1), "[\"spl4\"]");
  EXPECT_EQ(write_json(*config.find("knot_spacing_s"), -1), "[2]");
  const JsonValue::Array& results = doc.find("results")->as_array();
  ASSERT_EQ(results.size(), 1u);
  EXPECT_EQ(keys(results[0]), (std::vector<std::string>{"value", "estimator", "made_deg", "mean_deg", "std_deg",
                                                        "failed", "iterations", "solve_seconds", "sigma_deg", "nees",
                                                        "worst_axis_sigma_deg", "worst_axis_inertial"}));
  EXPECT_EQ(results[0].find("estimator")->as_string(), "spl4");
  ASSERT_EQ(results[0].find("made_deg")->as_array().size(), 2u);
  for (const JsonValue& m : results[0].find("made_deg")->as_array()) {
    ASSERT_TRUE(m.is_number());
    EXPECT_LT(m.as_number(), 1.0);
  }
  EXPECT_TRUE(results[0].find("failed")->as_array().empty());
  EXPECT_EQ(results[0].find("iterations")->as_array().size(), 2u);
  EXPECT_EQ(results[0].find("solve_seconds")->as_array().size(), 2u);

  // The dump: five kinds of CSV for seed 0, header rows, one row per truth time / reading.
  spacecraft::ExperimentConfig config72;
  config72.duration = 72.0;
  const spacecraft::SimulatedData data = spacecraft::simulate(spacecraft::simulation_config(config72), 0);
  EXPECT_EQ(data.truth.size(), 721u);  // 10 Hz over [0, 72] s
  EXPECT_EQ(data.readings.gyro.size(), 73u);
  const struct {
    const char* file;
    const char* header;
    std::size_t rows;
  } expected[] = {{"truth.csv", "t,qx,qy,qz,qw,wx,wy,wz,bx,by,bz", data.truth.size()},
                  {"gyro.csv", "t,x,y,z", data.readings.gyro.size()},
                  {"sun.csv", "t,x,y,z,sx,sy,sz", data.readings.sun.size()},
                  {"tam.csv", "t,x,y,z,bx,by,bz", data.readings.tam.size()},
                  {"estimate_spl4.csv", "t,qx,qy,qz,qw", data.truth.size()}};
  for (const auto& e : expected) {
    const std::vector<std::string> lines = read_lines(dump / e.file);
    ASSERT_FALSE(lines.empty()) << e.file;
    EXPECT_EQ(lines[0], e.header) << e.file;
    EXPECT_EQ(lines.size(), e.rows + 1) << e.file;
  }
  EXPECT_EQ(read_lines(dump / "truth.csv")[1].rfind("0,", 0), 0u);
  EXPECT_EQ(read_lines(dump / "truth.csv").back().rfind("72,", 0), 0u);
  std::filesystem::remove_all(dump);
}

TEST(AttitudeCommand, FlagsOverrideThePreset) {
  const std::string json = temp_path("preset.json");
  const Result r = attitude({"--preset", "gyro-tam", "--duration", "0.02", "--made-window", "30", "--seeds", "1",
                             "--first-seed", "5", "--estimators", "spl3", "--noise-factor", "2", "--json", json});
  ASSERT_EQ(r.code, 0) << r.err;
  const JsonValue doc = load_json_file(json);
  EXPECT_EQ(doc.find("preset")->as_string(), "gyro-tam");
  const JsonValue& config = *doc.find("config");
  EXPECT_EQ(write_json(*config.find("sensors"), -1), "[\"gyro\",\"tam\"]");  // from the preset
  EXPECT_EQ(config.find("duration_h")->as_number(), 0.02);                   // from the flags
  EXPECT_EQ(config.find("seeds")->as_number(), 1.0);
  EXPECT_EQ(config.find("first_seed")->as_number(), 5.0);
  EXPECT_EQ(config.find("noise_factor")->as_number(), 2.0);
  EXPECT_EQ(config.find("sensor_period_s")->as_number(), 1.0);
  EXPECT_NE(r.out.find("over 1 seed (5); T = 0.02 h, sensors gyro,tam every 1 s, preset gyro-tam"), std::string::npos)
      << r.out;
}

TEST(AttitudeCommand, MaxIterationsCapsEverySolveAndAShortCapIsAFailedSeed) {
  const std::string json = temp_path("cap.json");
  const Result r = attitude(with(kShortRun, {"--max-iterations", "1", "--json", json}));
  // A failed seed is no answer: the table and the JSON are written and name it, and the run exits 1.
  ASSERT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.out.find("2 (seeds 0, 1)"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("MAX_ITERATIONS"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ctopt attitude: spl4: 2 seed(s) did not converge, so the run exits 1 (--allow-failed accepts "
                       "it; try --max-iterations or another --knot-spacing)"),
            std::string::npos)
      << r.err;
  const JsonValue doc = load_json_file(json);
  EXPECT_EQ(doc.find("config")->find("max_iterations")->as_number(), 1.0);
  const JsonValue& result = doc.find("results")->as_array().at(0);
  EXPECT_EQ(write_json(*result.find("failed"), -1), "[0,1]");
  EXPECT_EQ(write_json(*result.find("iterations"), -1), "[1,1]");
  EXPECT_EQ(attitude(with(kShortRun, {"--max-iterations", "1", "--allow-failed"})).code, 0);
  // The default cap: the same run converges.
  const Result d = attitude(with(kShortRun, {"--json", json}));
  ASSERT_EQ(d.code, 0) << d.err;
  EXPECT_EQ(load_json_file(json).find("config")->find("max_iterations")->as_number(), 1000.0);
  EXPECT_TRUE(load_json_file(json).find("results")->as_array().at(0).find("failed")->as_array().empty());
}

TEST(AttitudeCommand, VerbosePrintsEverySolverLogInSeedOrder) {
  const Result v = attitude({"--duration", "0.02", "--made-window", "36", "--seeds", "3", "--threads", "3",
                             "--estimators", "spl4,spl2", "--verbose"});
  ASSERT_EQ(v.code, 0) << v.err;
  std::size_t last = 0;
  for (const char* label : {"-- solver log: seed 0, spl4 --", "-- solver log: seed 0, spl2 --",
                            "-- solver log: seed 1, spl4 --", "-- solver log: seed 1, spl2 --",
                            "-- solver log: seed 2, spl4 --", "-- solver log: seed 2, spl2 --"}) {
    const std::size_t at = v.err.find(label);
    ASSERT_NE(at, std::string::npos) << label << "\n" << v.err;
    EXPECT_GE(at, last) << label;
    last = at;
  }
  // Each block holds a log (more than the label line).
  const std::size_t first = v.err.find("-- solver log: seed 0, spl4 --");
  const std::size_t second = v.err.find("-- solver log: seed 0, spl2 --");
  EXPECT_GT(second - first, std::string("-- solver log: seed 0, spl4 --\n").size() + 20) << v.err;
}

TEST(AttitudeCommand, UnwritableOutputsExitOneBeforeTheRun) {
  const Result json = attitude(with(kShortRun, {"--json", "/nonexistent-ctopt-dir/r.json"}));
  EXPECT_EQ(json.code, 1);
  EXPECT_NE(json.err.find("ctopt attitude: error: cannot write --json '/nonexistent-ctopt-dir/r.json': directory "
                          "'/nonexistent-ctopt-dir' does not exist"),
            std::string::npos)
      << json.err;
  EXPECT_EQ(json.err.find("seeds 0/2"), std::string::npos);  // checked before the run
  EXPECT_EQ(json.out, "");
  const std::string file = temp_path("a-file");
  std::ofstream(file) << "x";
  const Result dump = attitude(with(kShortRun, {"--dump", file + "/sub"}));
  EXPECT_EQ(dump.code, 1);
  EXPECT_NE(dump.err.find("cannot create the --dump directory '" + file + "/sub'"), std::string::npos) << dump.err;
}

// Runs the built program.
Result run_program(const std::string& args) {
  return test_support::run_program(test_support::cli_path(), args, temp_path("stderr.txt"));
}

Result merge(const std::vector<std::string>& args) {
  std::vector<std::string> all{"merge"};
  all.insert(all.end(), args.begin(), args.end());
  return attitude(all);
}

// A short sweep with the spline estimator only: Fig. 4 (prior error), 2 values, T = 36 s.
const std::vector<std::string> kShortSweep{"--preset", "fig4", "--estimators", "spl4", "--sweep-points", "2",
                                           "--test-max-duration", "0.01"};

TEST(AttitudeSweep, APresetRunsItsSweepTableAndJson) {
  const std::string json = temp_path("sweep.json");
  const Result r = attitude(with(kShortSweep, {"--seeds", "2", "--json", json}));
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> table = lines_of(r.out);
  ASSERT_EQ(table.size(), 4u) << r.out;
  EXPECT_EQ(table[0],
            "MADE(18 s) in deg over 2 seeds (0 ... 1); T = 0.01 h, sensors gyro,tam every 1 s, preset fig4; sweep "
            "over angle of the prior mean from the true attitude [deg], 2 values; T capped at 0.01 h and the MADE "
            "window at T/2 (--test-max-duration)");
  EXPECT_EQ(table[1].rfind("prior error deg  estimator  MADE mean deg", 0), 0u) << table[1];
  EXPECT_EQ(table[2].rfind("              0  spl4 ", 0), 0u) << table[2];
  EXPECT_EQ(table[3].rfind("            180  spl4 ", 0), 0u) << table[3];
  EXPECT_NE(r.err.find("ctopt attitude: runs 0/4 done"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("ctopt attitude: runs 4/4 done"), std::string::npos) << r.err;
  const JsonValue doc = load_json_file(json);
  EXPECT_EQ(doc.find("preset")->as_string(), "fig4");
  EXPECT_EQ(write_json(*doc.find("parameter"), -1),
            "{\"name\":\"prior_error_deg\",\"label\":\"angle of the prior mean from the true attitude [deg]\","
            "\"unit\":\"deg\",\"log_scale\":false,\"values\":[0,180]}");
  const JsonValue& config = *doc.find("config");
  EXPECT_TRUE(config.find("prior_error_deg")->is_null());
  EXPECT_EQ(config.find("duration_s")->as_number(), 36.0);
  EXPECT_EQ(config.find("test_max_duration_h")->as_number(), 0.01);
  const JsonValue::Array& results = doc.find("results")->as_array();
  ASSERT_EQ(results.size(), 2u);
  EXPECT_EQ(results[0].find("value")->as_number(), 0.0);
  EXPECT_EQ(results[1].find("value")->as_number(), 180.0);
  for (const JsonValue& e : results) {
    EXPECT_EQ(e.find("estimator")->as_string(), "spl4");
    EXPECT_EQ(e.find("made_deg")->as_array().size(), 2u);
  }
  // --verbose labels each log with the value.
  const Result v = attitude(with(kShortSweep, {"--seeds", "1", "--verbose"}));
  ASSERT_EQ(v.code, 0) << v.err;
  EXPECT_NE(v.err.find("-- solver log: prior_error_deg = 180, seed 0, spl4 --"), std::string::npos) << v.err;
  // Flags that are not the swept parameter still override the preset.
  const Result n = attitude(with(kShortSweep, {"--seeds", "1", "--noise-factor", "2", "--json", json}));
  ASSERT_EQ(n.code, 0) << n.err;
  EXPECT_EQ(load_json_file(json).find("config")->find("noise_factor")->as_number(), 2.0);
  // --duration and --made-window replace fig7's T = 64 x period and MADE(T/8).
  const Result d = attitude({"--preset", "fig7", "--estimators", "spl4", "--sweep-points", "2", "--seeds", "1",
                             "--duration", "0.02", "--made-window", "10", "--json", json});
  ASSERT_EQ(d.code, 0) << d.err;
  const JsonValue fig7 = load_json_file(json);
  EXPECT_EQ(write_json(*fig7.find("parameter")->find("values"), -1), "[1,32]");
  const JsonValue& c7 = *fig7.find("config");
  EXPECT_EQ(c7.find("duration_s")->as_number(), 72.0);
  EXPECT_EQ(c7.find("made_window_s")->as_number(), 10.0);
  EXPECT_TRUE(c7.find("readings_per_sensor")->is_null());
  EXPECT_TRUE(c7.find("made_window_fraction")->is_null());
  EXPECT_TRUE(c7.find("sensor_period_s")->is_null());  // swept
  EXPECT_EQ(lines_of(d.out)[0].rfind("MADE(10 s) in deg over 1 seed (0); T = 0.02 h, sensors gyro,sun,tam, period "
                                     "swept, preset fig7; sweep over sensor period [s], 2 values",
                                     0),
            0u)
      << d.out;
}

TEST(AttitudeSweep, ShardsMergeIntoTheResultsOfOneRun) {
  const std::vector<std::string> run = with(kShortSweep, {"--seeds", "5", "--first-seed", "3"});
  const std::string one = temp_path("one.json");
  ASSERT_EQ(attitude(with(run, {"--json", one})).code, 0);
  const JsonValue expected = without_timing(load_json_file(one));
  for (int count : {2, 3}) {
    std::vector<std::string> files;
    for (int k = 0; k < count; ++k) {
      files.push_back(temp_path("shard" + std::to_string(k) + "of" + std::to_string(count) + ".json"));
      const std::string shard = std::to_string(k) + "/" + std::to_string(count);
      const Result r =
          attitude(with(run, {"--shard", shard, "--threads", std::to_string(k + 1), "--json", files.back()}));
      ASSERT_EQ(r.code, 0) << r.err;
      EXPECT_NE(r.out.find("(shard " + shard + " of the seeds 3 ... 7)"), std::string::npos) << r.out;
      const JsonValue doc = load_json_file(files.back());
      EXPECT_EQ(write_json(*doc.find("shard"), -1),
                "{\"index\":" + std::to_string(k) + ",\"count\":" + std::to_string(count) + "}");
    }
    const std::string merged = temp_path("merged" + std::to_string(count) + ".json");
    std::vector<std::string> args(files.rbegin(), files.rend());  // any order
    args.insert(args.end(), {"--output", merged});
    const Result m = merge(args);
    ASSERT_EQ(m.code, 0) << m.err;
    EXPECT_EQ(m.out, "");
    EXPECT_EQ(m.err, "");
    EXPECT_EQ(without_timing(load_json_file(merged)), expected) << count;
  }
  // The same through the built program.
  const Result p = run_program("attitude merge '" + temp_path("shard1of2.json") + "' '" + temp_path("shard0of2.json") +
                               "' -o '" + temp_path("program.json") + "'");
  ASSERT_EQ(p.code, 0) << p.err;
  EXPECT_EQ(without_timing(load_json_file(temp_path("program.json"))), expected);
}

TEST(AttitudeSweep, MergeErrorsNameTheFileExitOneForDataTwoForUsage) {
  const std::string a = temp_path("m0of2.json"), b = temp_path("m1of2.json"), out = temp_path("m.json");
  const std::vector<std::string> run = with(kShortSweep, {"--seeds", "2"});
  ASSERT_EQ(attitude(with(run, {"--shard", "0/2", "--json", a})).code, 0);
  ASSERT_EQ(attitude(with(run, {"--shard", "1/2", "--json", b})).code, 0);
  const std::string bad = temp_path("bad.json"), other = temp_path("other.json");
  std::ofstream(bad) << "{\"preset\": ";
  std::ofstream(other) << "{\"spline\": 1}";
  const struct {
    std::vector<std::string> args;
    int code;
    std::string message;
  } cases[] = {
      {{}, 2, "ctopt attitude merge: no FILE given, expected the results files of the shards to merge"},
      {{a}, 2, "ctopt attitude merge: no --output given, expected --output FILE for the merged results"},
      {{a, "--output"}, 2, "ctopt attitude merge: option --output needs a value"},
      {{a, "--output", ""}, 2, "ctopt attitude merge: option --output needs a non-empty value"},
      {{a, "--output", out, "-o", out}, 2, "ctopt attitude merge: option --output given twice"},
      {{a, "--bogus", "--output", out},
       2,
       "ctopt attitude merge: unknown option '--bogus' (see ctopt attitude merge --help)"},
      {{bad, "--output", out}, 1, "ctopt attitude merge: error: " + bad + ":1:12: end of input, expected a value"},
      {{temp_path("missing.json"), "--output", out},
       1,
       "ctopt attitude merge: error: cannot open '" + temp_path("missing.json")},
      {{other, "--output", out}, 1,
       "ctopt attitude merge: error: " + other +
           ": not a ctopt attitude results file: the document has no member 'preset', expected the layout of ctopt "
           "attitude --json"},
      {{a, a, "--output", out}, 1, "ctopt attitude merge: error: " + a + ": seed 0 is also in " + a},
      {{b, "--output", out}, 1,
       "ctopt attitude merge: error: merge: the 1 file holds 1 of the 2 seeds 0 ... 1 of the experiment; missing 1 "
       "seed: 0"},
      {{a, b, "--output", "/nonexistent-ctopt-dir/m.json"}, 1,
       "ctopt attitude merge: error: cannot write --output '/nonexistent-ctopt-dir/m.json': directory "
       "'/nonexistent-ctopt-dir' does not exist"},
  };
  for (const auto& c : cases) {
    std::filesystem::remove(out);
    const Result r = merge(c.args);
    EXPECT_EQ(r.code, c.code) << c.message << "\n" << r.err;
    EXPECT_EQ(r.err.rfind(c.message, 0), 0u) << "stderr: " << r.err << "\nexpected: " << c.message;
    EXPECT_EQ(lines_of(r.err).size(), 1u) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.message;
  }
  // Another experiment: the differing member and its value in the first file.
  const std::string c = temp_path("m-noise.json");
  ASSERT_EQ(attitude(with(run, {"--shard", "1/2", "--noise-factor", "3", "--json", c})).code, 0);
  const Result r = merge({a, c, "--output", out});
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.err, "ctopt attitude merge: error: " + c + ": not a shard of the experiment of " + a +
                       ": \"config\".\"noise_factor\" is 3, expected 1 as in " + a + "\n");
  const Result help = merge({"--help"});
  EXPECT_EQ(help.code, 0);
  EXPECT_EQ(help.out.rfind("usage: ctopt attitude merge FILE... --output FILE", 0), 0u) << help.out;
  EXPECT_NE(help.out.find("exit status"), std::string::npos);
}

// ---- needs the MEKF and splVan estimators (merged from other branches) ------------------------

// Every preset that names a baseline, with its own estimators (spline orders, splVan, MEKF), on 1
// seed, 2 sweep values, T <= 0.02 h (fig7's default spl4 knot spacing at 32 s is 64 s), through
// the command line (under the sanitizers without the slow TAM-only presets tam and fig8). (The presets with splines only,
// fig12* and fig15*, and every preset with the baselines played by spl4, run in
// sweep_test.cc's SweepPresets.EveryPresetRunsShortenedWithSplines.) Fails until make_estimator
// knows "MEKF" and "splVan".
TEST(AttitudePresetsWithBaselines, EveryPresetRunsShortenedWithItsOwnEstimators) {
  std::size_t run = 0;
  for (const spacecraft::ExperimentPreset& p : spacecraft::experiment_presets()) {
#ifdef CTOPT_SANITIZED
    if (!p.config.sensors.gyro && !p.config.sensors.sun) {
      ++run;
      continue;
    }
#endif
    ++run;
    const std::string json = temp_path("preset-" + p.name + ".json");
    std::vector<std::string> args{"--preset", p.name, "--seeds", "1", "--test-max-duration", "0.025", "--json", json};
    if (p.config.sweep) args.insert(args.end(), {"--sweep-points", "2"});
    // T is capped at 90 s, where some presets' attitude is not observable (TAM only: posterior sigma
    // 30-47 deg; fig3-bias-prior's bias prior of 1000 deg/h: 20 deg), which exits 1 unless accepted;
    // at their own T every preset is observable (docs/RESULTS.md).
    // The same short T leaves the highest orders of the knot sweeps with more vertices than readings
    // (fig12's spl13 on 90 s knots: the fit is singular), a failed seed, which exits 1 unless accepted.
    args.insert(args.end(), {"--allow-unobservable", "--allow-failed"});
    const Result r = attitude(args);
    ASSERT_EQ(r.code, 0) << p.name << ": " << r.err;
    const JsonValue doc = load_json_file(json);
    const std::size_t points = p.config.sweep ? 2 : 1;
    const JsonValue::Array& results = doc.find("results")->as_array();
    ASSERT_EQ(results.size(), points * p.config.estimators.size()) << p.name;
    for (std::size_t i = 0; i < results.size(); ++i) {
      EXPECT_EQ(results[i].find("estimator")->as_string(), p.config.estimators[i % p.config.estimators.size()]);
      EXPECT_EQ(results[i].find("made_deg")->as_array().size(), 1u);
    }
    // The title, the header, a row per result, then only warnings (ctopt/experiments/spacecraft/results.hpp).
    const std::vector<std::string> lines = lines_of(r.out);
    ASSERT_GE(lines.size(), 2 + results.size()) << r.out;
    for (std::size_t i = 2 + results.size(); i < lines.size(); ++i)
      EXPECT_EQ(lines[i].rfind("warning: ", 0), 0u) << r.out;
  }
  EXPECT_EQ(run, spacecraft::experiment_presets().size());
}

TEST(AttitudePresetsWithBaselines, Fig16RunsTheApproximationStudyWithThePresetFlags) {
  const std::string json = temp_path("preset-fig16.json");
  const Result r = attitude({"--preset", "fig16", "--seeds", "1", "--sweep-points", "2", "--test-max-duration", "0.025",
                             "--json", json});
  ASSERT_EQ(r.code, 0) << r.err;
  const JsonValue doc = load_json_file(json);
  EXPECT_EQ(doc.find("kind")->as_string(), "approximation-study");
  EXPECT_EQ(doc.find("preset")->as_string(), "fig16");
  const JsonValue::Array& s_over_n = doc.find("s_over_n")->as_array();
  ASSERT_EQ(s_over_n.size(), 2u);  // the first and the last of the preset's values
  EXPECT_EQ(s_over_n.front().as_number(), 1.0);
  EXPECT_EQ(s_over_n.back().as_number(), 360.0);
  EXPECT_EQ(doc.find("orders")->as_array().size(), 2u);  // the test cap: orders 2 and 4
  // A flag the study has no use for is a usage error naming it.
  const Result bad = attitude({"--preset", "fig16", "--noise-factor", "2"});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("'--noise-factor': not an option of --preset fig16"), std::string::npos) << bad.err;
  const Result points = attitude({"--preset", "fig16-quick", "--sweep-points", "1"});
  EXPECT_EQ(points.code, 2);
  EXPECT_NE(points.err.find("--sweep-points '1': expected an integer in 2 ... 9 (the S/N values of --preset fig16-quick)"), std::string::npos) << points.err;
}

// Issue 24: an estimate flagged as not observable (posterior sigma > 10 deg on some axis) is no
// answer: the run prints its table, writes its files and exits 1, unless --allow-unobservable.
// Gyro + sun without the TAM: the rotation about the sun line is not observable in 0.05 h.
TEST(AttitudeCommand, UnobservableEstimateExitsOneUnlessAllowed) {
  const std::string json = temp_path("unobservable.json");
  std::filesystem::remove(json);
  const std::vector<std::string> args{"--sensors", "gyro,sun", "--estimators", "spl4", "--duration", "0.05",
                                      "--seeds", "1", "--json", json};
  const Result r = attitude(args);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.out.find("deg from the sun direction, is not observable with the sensors gyro,sun"), std::string::npos)
      << r.out;
  EXPECT_NE(r.err.find("ctopt attitude: spl4: not observable with these sensors and this T (posterior sigma "),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find(" deg > 10 deg on seed 0; see the warning), so the run exits 1 (--allow-unobservable accepts it)"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(std::filesystem::exists(json));  // the results are written before the exit status is decided
  const Result allowed = attitude(with(args, {"--allow-unobservable"}));
  EXPECT_EQ(allowed.code, 0) << allowed.err;
  EXPECT_NE(allowed.out.find("is not observable with the sensors gyro,sun"), std::string::npos) << allowed.out;
  EXPECT_EQ(allowed.err.find("not observable with these sensors"), std::string::npos) << allowed.err;
  // With the TAM the same run is observable and exits 0 without the flag.
  const Result observable = attitude({"--sensors", "gyro,sun,tam", "--estimators", "spl4", "--duration", "0.05",
                                      "--seeds", "1"});
  EXPECT_EQ(observable.code, 0) << observable.err;
  EXPECT_EQ(observable.out.find("is not observable"), std::string::npos) << observable.out;
  // --help documents the flag and the exit status.
  const Result help = attitude({"--help"});
  EXPECT_NE(help.out.find("--allow-unobservable"), std::string::npos);
  EXPECT_NE(help.out.find("or if an estimate is not observable"), std::string::npos);
  EXPECT_NE(help.out.find("if a seed's solve did not converge"), std::string::npos);
}

// Issue 24 item 6: app/ dispatches on the registry's PresetKind; no source of app/ names a preset of
// the registry as a string (the names live in experiments/spacecraft/src/presets.cc).
TEST(AttitudePresetsWithBaselines, TheAppNamesNoPresetOfTheRegistry) {
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test_support::app_source_dir())) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".cc" && ext != ".hpp") continue;
    ++files;
    std::ifstream in(entry.path());
    std::stringstream text;
    text << in.rdbuf();
    for (const spacecraft::PresetEntry& p : spacecraft::preset_entries()) {
      if (p.name == "default") continue;  // the configuration without --preset is the preset `default`
      // The preset `tam` (TAM only) shares its name with the sensor, which app/ names as a sensor
      // (labels, file names of ctopt attitude estimate); a dispatch on it would read `preset == "tam"`.
      if (p.name == "tam") {
        EXPECT_EQ(text.str().find("== \"tam\""), std::string::npos) << entry.path() << " compares with tam";
        continue;
      }
      EXPECT_EQ(text.str().find("\"" + p.name + "\""), std::string::npos) << entry.path() << " names " << p.name;
    }
  }
  EXPECT_GE(files, 10u);  // the folder was found
}

TEST(AttitudeProgram, TheBuiltProgramRunsAndGivesTheSameResultsWithTwoThreads) {
  const Result help = run_program("attitude --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--made-window S"), std::string::npos);
  const Result top = run_program("--help");
  EXPECT_NE(top.out.find("attitude"), std::string::npos);
  const Result bad = run_program("attitude --threads 0");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("ctopt attitude: --threads 0: out of range"), std::string::npos) << bad.err;

  const std::string json1 = temp_path("threads1.json"), json2 = temp_path("threads2.json");
  const Result direct = attitude(with(kShortRun, {"--json", json1}));
  ASSERT_EQ(direct.code, 0) << direct.err;
  std::string args = "attitude";
  for (const std::string& a : kShortRun) args += " " + a;
  const Result program = run_program(args + " --threads 2 --json '" + json2 + "'");
  ASSERT_EQ(program.code, 0) << program.err;
  EXPECT_EQ(lines_of(program.out).size(), 3u) << program.out;
  EXPECT_EQ(lines_of(program.out)[0], lines_of(direct.out)[0]);
  EXPECT_NE(program.err.find("seeds 2/2 done"), std::string::npos) << program.err;
  const JsonValue a = load_json_file(json1), b = load_json_file(json2);
  EXPECT_EQ(b.find("config")->find("threads")->as_number(), 2.0);
  EXPECT_EQ(write_json(without_timing(a)), write_json(without_timing(b)));
}

}  // namespace
}  // namespace ctopt
