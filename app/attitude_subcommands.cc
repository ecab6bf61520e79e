// The subcommand table of `ctopt attitude` (app/attitude_subcommands.hpp).
#include "attitude_subcommands.hpp"

#include "attitude_approximation_command.hpp"
#include "attitude_plot_command.hpp"
#include "command.hpp"

namespace ctopt::app {

const std::vector<Command>& attitude_subcommands() {
  static const std::vector<Command> commands{
      {"merge", "join the --json files of the shards of one experiment into the results of one run",
       run_attitude_merge},
      {"approximation", "the pure approximation study of Fig. 16 (spline fits to known trajectories)",
       run_attitude_approximation},
      {"estimate", "run an estimator on telemetry files (gyro.csv, sun.csv, tam.csv as --dump writes them)",
       run_attitude_estimate},
      {"plot", "draw a results JSON of ctopt attitude (run, sweep or approximation study) as PNG",
       run_attitude_plot},
  };
  return commands;
}

std::optional<int> run_attitude_subcommand(const std::vector<std::string>& args, std::ostream& out,
                                           std::ostream& err) {
  if (args.empty()) return std::nullopt;
  for (const Command& c : attitude_subcommands())
    if (args[0] == c.name) return c.run(std::vector<std::string>(args.begin() + 1, args.end()), out, err);
  return std::nullopt;
}

}  // namespace ctopt::app
