// tests/common/cli_test_support.hpp — calling a `ctopt` subcommand in-process from a test, and
// per-process temporary file names.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>

#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "ctopt/core/json.hpp"  // read_text_file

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

/// Runs `program args` through the shell: exit code, standard output, and standard error (sent to
/// the file `stderr_path`, then read back). code is -1 if the program could not be started or did
/// not exit normally.
inline CommandResult run_program(const std::string& program, const std::string& args, const std::string& stderr_path) {
  const std::string cmd = program + " " + args + " 2>" + stderr_path;
  CommandResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) r.out.append(buffer, n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.err = read_text_file(stderr_path);
  return r;
}

}  // namespace ctopt::test_support
