// app/attitude_approximation_command.hpp — `ctopt attitude approximation`: the pure approximation
// study of the seed paper's Section V.C.5 / Fig. 16 (ctopt/experiments/spacecraft/approximation.hpp).
#pragma once

#include <iosfwd>
#include <string>
#include <vector>

namespace ctopt::app {

/// `ctopt attitude approximation [options]` (see its --help): fits the splines of every order and
/// S/N to the sinusoids and the simulated spacecraft trajectories, prints one error table per
/// trajectory on `out` (progress on `err`), optionally writes the JSON document. `args` are the
/// arguments after "approximation". Returns 0, 1 (the study stopped with an error or the JSON file
/// cannot be written) or 2 (usage error).
int run_attitude_approximation(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace ctopt::app

namespace ctopt::app {

/// `ctopt attitude --preset NAME [...]` for a preset of the kind PresetKind::kApproximationStudy
/// (ctopt/experiments/spacecraft/presets.hpp): the approximation study run through the flags of a
/// figure preset, so that every figure N = 3 … 16 is `--preset figN`. Takes --json, --threads,
/// --first-seed (the spacecraft trajectory's seed), --sweep-points N (N of the S/N values, evenly
/// spread, first and last kept) and --test-max-duration (for tests: the smallest sinusoid and
/// orders 2 and 4 only) into ApproximationPresetOptions; --seeds is accepted and has no effect (the
/// study is deterministic and fits one simulated trajectory per duration); any other flag is a
/// usage error naming it. `preset` is the name given to --preset. Returns 0, 1 or 2 like
/// run_attitude_approximation.
int run_attitude_approximation_preset(const std::string& preset, const std::vector<std::string>& args,
                                      std::ostream& out, std::ostream& err);

}  // namespace ctopt::app
