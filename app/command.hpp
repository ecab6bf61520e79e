// app/command.hpp — the subcommand interface of the `ctopt` program.
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace ctopt::app {

/// One subcommand: a name, a one-line summary for `ctopt --help`, and its entry point. `run`
/// receives the arguments after the subcommand name and returns the process exit code.
struct Command {
  const char* name;
  const char* summary;
  int (*run)(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
};

/// `ctopt demo`: the main job of the quick start.
int run_demo(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// `ctopt eval`: evaluates a spline file at the times of a text file, CSV on `out`
/// (see `ctopt eval --help`). Returns 0, 1 (bad input files or times) or 2 (usage error).
int run_eval(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// `ctopt attitude`: runs a spacecraft attitude experiment of Section V over an ensemble of seeds,
/// once or at every value of a sweep (see `ctopt attitude --help`; `merge` as the first argument
/// runs run_attitude_merge): the MADE table on `out`, progress (and with --verbose the solver
/// logs) on `err`. Returns 0, 1 (the run stopped with an error, or an output file cannot be
/// written) or 2 (usage error).
int run_attitude(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// `ctopt attitude merge FILE... --output FILE`: joins the JSON results of the shards of one
/// experiment into the document one unsharded run writes (ctopt/experiments/spacecraft/merge.hpp). Returns 0,
/// 1 (a file that cannot be read, is not a results file, or does not fit the others; an unwritable
/// output) or 2 (usage error).
int run_attitude_merge(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// `ctopt attitude estimate --gyro FILE --sun FILE --tam FILE ...`: one of the spacecraft
/// estimators on telemetry files (the --dump layout; see `ctopt attitude estimate --help`): the
/// summary on `out`, progress and warnings on `err`, the attitude CSV, spline files and JSON as
/// asked. Returns 0, 1 (a bad file, files that do not belong together, no convergence, an
/// unwritable output) or 2 (usage error).
int run_attitude_estimate(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

/// `ctopt imu --input FILE --output FILE`: estimates a strapdown IMU's orientation from a CSV
/// recording with the batch estimator or the Madgwick filter (see `ctopt imu --help`): q_SE at every
/// sample to the output CSV, a summary table on `out`, progress on `err`. Returns 0, 1 (an input that
/// cannot be read or has bad rows, a failed run, an unwritable output; no output file is then
/// written) or 2 (usage error).
int run_imu(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace ctopt::app
