// tests/common/cli_test_support.hpp — calling a `ctopt` subcommand in-process from a test, and
// per-process temporary file names.
#pragma once

#include <unistd.h>

#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace ctopt::test_support {

/// Exit code and the two output streams of one subcommand run.
struct CommandResult {
  int code = -1;
  std::string out, err;
};

/// Runs a subcommand entry point (ctopt::app::run_eval, run_attitude, …) on `args`.
template <class Run>
CommandResult run_command(Run run, const std::vector<std::string>& args) {
  std::ostringstream out, err;
  CommandResult r;
  r.code = run(args, out, err);
  r.out = out.str();
  r.err = err.str();
  return r;
}

/// A temporary path unique to this process: several builds' test runs may share the directory.
inline std::string temp_path(const std::string& prefix, const std::string& name) {
  return ::testing::TempDir() + prefix + std::to_string(getpid()) + "_" + name;
}

}  // namespace ctopt::test_support
