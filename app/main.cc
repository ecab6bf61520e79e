// The `ctopt` command-line program. `ctopt --help` lists the subcommands.
#include <algorithm>
#include <iostream>
#include <string>
#include <vector>

#include "command.hpp"
#include "ctopt/core/error.hpp"
#include "ctopt/core/version.hpp"

namespace {

const ctopt::app::Command kCommands[] = {
    {"demo", "a short tour of unit quaternions and a fitted quaternion spline", ctopt::app::run_demo},
    {"eval", "evaluate a spline file at given times, CSV output", ctopt::app::run_eval},
    {"attitude", "run a spacecraft attitude experiment (Sec. V) over many seeds, MADE table",
     ctopt::app::run_attitude},
    {"imu", "estimate a strapdown IMU's orientation from a CSV recording (batch or Madgwick)",
     ctopt::app::run_imu},
};

void print_help(std::ostream& out) {
  out << "ctopt " << ctopt::version()
      << " - continuous-time batch estimation on Lie groups\n\n"
         "usage: ctopt <command> [options]\n"
         "       ctopt --help | --version\n\n"
         "commands:\n";
  std::size_t width = 0;
  for (const auto& c : kCommands) width = std::max(width, std::string(c.name).size());
  for (const auto& c : kCommands)
    out << "  " << c.name << std::string(width + 2 - std::string(c.name).size(), ' ') << c.summary << "\n";
  out << "\n`ctopt <command> --help` describes a command's options.\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    print_help(std::cout);
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    std::cout << "ctopt " << ctopt::version() << "\n";
    return 0;
  }
  for (const auto& c : kCommands) {
    if (args[0] == c.name) {
      try {
        return c.run(std::vector<std::string>(args.begin() + 1, args.end()), std::cout, std::cerr);
      } catch (const std::exception& e) {
        std::cerr << "ctopt " << c.name << ": error: " << e.what() << "\n";
        return 1;
      }
    }
  }
  std::cerr << "ctopt: unknown command '" << args[0] << "' (see ctopt --help)\n";
  return 2;
}
