// app/command_settings.hpp — the settings the options of `ctopt attitude` and `ctopt imu` describe,
// for callers other than the commands themselves (the Python module, python/src/).
//
// Each function parses the arguments with the command's own option definitions, validators and
// checks (cli_support.hpp), so that a bad value gets exactly the message the command prints after
// "ctopt <command>: ". Both throw ctopt::InvalidArgument with that message (a usage error of the
// command, exit code 2, becomes an InvalidArgument here); neither reads or writes a file.
#pragma once

#include <string>
#include <vector>

#include "ctopt/experiments/spacecraft/experiment.hpp"
#include "ctopt/imu/filter_baseline.hpp"
#include "ctopt/imu/screening.hpp"
#include "ctopt/imu/settings.hpp"

namespace ctopt::app {

/// The experiment configuration `ctopt attitude ARGS` runs: the preset (or `default`), then every
/// option given. validate_experiment is not called (the command calls it next, with its own
/// messages). The options that only steer the command (--json, --dump, --verbose, --dry-run,
/// --list-presets) are accepted and have no effect here.
spacecraft::ExperimentConfig attitude_config_from_arguments(const std::vector<std::string>& args);

/// What `ctopt imu` runs on a recording: the method and its settings (the input and output files
/// aside).
struct ImuMethod {
  bool madgwick = false;  ///< --method madgwick (the filter baseline) instead of batch
  imu::BadDataPolicy bad_samples = imu::BadDataPolicy::kSkip;  ///< --bad-samples
  imu::ImuSettings settings;     ///< the batch estimator's settings (validated unless madgwick)
  imu::MadgwickSettings filter;  ///< the filter's settings (validated)
};

/// The method and settings `ctopt imu ARGS` uses, checked as the command checks them (the method
/// options, --window-overlap against --window-length, ImuSettings::validate for batch). --input
/// and --output are not required; --input, --output and --dry-run have no effect here.
ImuMethod imu_method_from_arguments(const std::vector<std::string>& args);

}  // namespace ctopt::app
