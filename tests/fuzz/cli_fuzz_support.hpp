// tests/fuzz/cli_fuzz_support.hpp — shared by the command-line fuzz targets (cli_*_fuzz.cc).
//
// The fuzzer's bytes become an argument vector: split at '\n', at most kMaxArguments arguments of
// at most kMaxArgumentLength bytes (the rest is dropped). Each target runs in a sandbox: a fresh
// temporary directory holding small valid input files (spline.json, times.txt, imu.csv), made the
// working directory once; every '/' in an argument becomes '_', so file names the fuzzer makes up
// stay inside the sandbox (it cannot name /dev/zero or write outside).
//
// What must hold for every argument vector (check_exit): the command returns 0, 1 or 2 — it never
// throws, crashes, hangs or trips a sanitizer; a non-zero exit has a message on the error stream
// that starts with "ctopt <command>" and ends with a newline; a zero exit printed something.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <system_error>
#include <string>
#include <string_view>
#include <vector>

namespace ctopt::fuzz {

constexpr std::size_t kMaxArguments = 32;       ///< arguments taken from one input
constexpr std::size_t kMaxArgumentLength = 80;  ///< bytes per argument

/// The argument vector of one fuzz input (see the header comment).
inline std::vector<std::string> arguments_from_bytes(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> args;
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  while (!rest.empty() && args.size() < kMaxArguments) {
    const std::size_t end = rest.find('\n');
    std::string arg(rest.substr(0, std::min(end, kMaxArgumentLength)));
    for (char& c : arg)
      if (c == '/') c = '_';
    args.push_back(std::move(arg));
    if (end == std::string_view::npos) break;
    rest.remove_prefix(end + 1);
  }
  return args;
}

inline void write_file(const char* name, const char* text) {
  std::ofstream f(name, std::ios::binary);
  f << text;
  if (!f) std::abort();
}

/// The sandbox directory, removed with everything in it when the process exits normally.
inline std::string& sandbox_path() {
  static std::string path;
  return path;
}

/// Makes a temporary directory with the fixture files the working directory (once per process).
inline void enter_sandbox() {
  char dir[] = "/tmp/ctopt-fuzz-XXXXXX";
  if (!mkdtemp(dir) || chdir(dir) != 0) {
    std::perror("cli fuzz: cannot create the sandbox directory");
    std::abort();
  }
  sandbox_path() = dir;
  std::atexit([] {
    std::error_code ec;
    std::filesystem::remove_all(sandbox_path(), ec);
  });
  write_file("spline.json",
             "{\"group\": \"S3\", \"order\": 4, \"knots\": [0, 1, 2, 3, 4, 5, 6, 7, 8, 9], \"control_vertices\": "
             "[[0, 0, 0, 1], [0, 0, 0.0998334166468, 0.995004165278], [0, 0, 0.198669330795, 0.980066577841], "
             "[0, 0, 0.295520206661, 0.955336489126], [0, 0, 0.389418342309, 0.921060994003], "
             "[0, 0, 0.479425538604, 0.87758256189]]}\n");
  write_file("times.txt", "3\n3.5 # a comment\n\n4e0\n5.25\n");
  std::string csv = "t,gx,gy,gz,ax,ay,az,mx,my,mz\n";
  for (int k = 0; k <= 40; ++k)
    csv += std::to_string(0.01 * k) + ",0.01,-0.02,0.03,0.1,0.2,9.81,20,5,-40\n";
  write_file("imu.csv", csv.c_str());
}

/// The property every command must keep (see the header comment); aborts on a violation.
inline void check_exit(int code, const std::string& out, const std::string& err, std::string_view command) {
  const std::string prefix = "ctopt " + std::string(command);
  if (code == 0) {
    if (out.empty()) std::abort();
    return;
  }
  if (code != 1 && code != 2) std::abort();
  if (err.compare(0, prefix.size(), prefix) != 0 || err.back() != '\n') {
    std::fprintf(stderr, "cli fuzz: exit %d without a '%s' message; error stream: %s\n", code, prefix.c_str(),
                 err.c_str());
    std::abort();
  }
}

/// One fuzz input through a command: the argument vector of `data` (with `extra` appended, e.g.
/// "--dry-run"), run with string streams, and check_exit on what it did.
template <class Run>
void run_command(const std::uint8_t* data, std::size_t size, Run run, std::string_view command,
                 const char* extra = nullptr) {
  std::vector<std::string> args = arguments_from_bytes(data, size);
  if (extra) args.emplace_back(extra);
  std::ostringstream out, err;
  const int code = run(args, out, err);
  check_exit(code, out.str(), err.str(), command);
}

}  // namespace ctopt::fuzz
