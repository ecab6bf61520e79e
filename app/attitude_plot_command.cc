// `ctopt attitude plot RESULTS.json --output FIG.png`: checks its arguments and the tools, then runs
// scripts/plot_results.py (matplotlib) and passes its messages on. This file draws nothing itself.
//
// The script is looked up in this order: $CTOPT_PLOT_SCRIPT; <dir of the executable>/../share/ctopt/
// plot_results.py (an installed or relocated tree); the configured install path
// (plot_script_installed_path()); the source tree's scripts/plot_results.py
// (plot_script_source_path(), for the build tree; both from build_paths.hpp). Python: $CTOPT_PYTHON
// if set, otherwise /usr/bin/python3 (Debian's python3-matplotlib is installed for it), then the
// first python3 on PATH (a pyenv, venv or conda python with its own matplotlib). The script checks its input first and exits with 3 when
// matplotlib cannot be imported; the next python is then tried.
#include "attitude_plot_command.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <ostream>
#include <string>
#include <system_error>
#include <vector>

#include "build_paths.hpp"
#include "cli_support.hpp"
#include "ctopt/core/error.hpp"

extern char** environ;

namespace ctopt::app {

namespace {

namespace fs = std::filesystem;

constexpr const char* kName = "attitude plot";
/// The script's exit code for "matplotlib cannot be imported".
constexpr int kNoMatplotlib = 3;
constexpr const char* kInstallHint =
    "install the Debian package python3-matplotlib (sudo apt-get install python3-matplotlib, or run "
    "scripts/install-deps.sh)";

constexpr const char* kDescription =
    R"TXT(Draws a results file of `ctopt attitude` (--json) as a PNG in the style of the paper's
figures, with matplotlib (Debian: python3-matplotlib) through the script plot_results.py:
  a sweep (parameter not null)   mean +- standard deviation of MADE [deg] over the seeds per
                                 estimator against the swept parameter; log y axis, log x axis
                                 if the parameter says log_scale; seeds that failed are left out
                                 and counted in the legend ("spl4 (3 failed)"), a point whose
                                 seeds all failed is not drawn
  one run (parameter null)       one bar per estimator (mean +- standard deviation, log y)
  "seconds_per_iteration" in the results: time per iteration [s] instead of MADE
  "made_per_iteration_deg" (one run, or parameter "iteration"): MADE over the iterations, a
                                 line per estimator (mean +- standard deviation over the seeds)
  "kind": "approximation-study" (ctopt attitude approximation --json): one heat map per
                                 trajectory, order against S/N, colours log-scaled and clamped
                                 to [1e-6, 1e-1] deg as in Fig. 16
The title names the preset and the sensors (or the study).

arguments:
  RESULTS.json            the results JSON of ctopt attitude --json or of ctopt attitude
                          approximation --json (format: ctopt attitude --help)
)TXT";

constexpr const char* kFooter = R"TXT(environment: CTOPT_PYTHON  the python3 to use (default: /usr/bin/python3, then python3 on
                            PATH, the first that can import matplotlib)
             CTOPT_PLOT_SCRIPT  the plot script (default: found next to the executable or in
                            the source tree)

exit status: 0 when the PNG was written; 1 if RESULTS cannot be read or is malformed (the
message names the file and the member), the output cannot be written, or python3, matplotlib
or the script is missing (the message names the package to install); 2 for a usage error
(missing RESULTS or --output, an output name not ending in .png, unknown option).
)TXT";

struct Options {
  std::string results, output;
};

void define_options(CLI::App& app, Options& o) {
  configure_command(app, "ctopt attitude plot RESULTS.json --output FIG.png", 26);
  app.description(kDescription);
  app.footer(kFooter);
  app.add_option("results", o.results, "the results JSON of ctopt attitude or ctopt attitude approximation")
      ->option_text("")
      ->group("options");
  app.add_option("-o,--output", o.output, "the PNG file to write (the name must end in .png)")
      ->option_text("FIG.png");
  app.set_help_flag("-h,--help", "this text");
}

std::string help_text() {
  CLI::App app;
  Options o;
  define_options(app, o);
  return app.help();
}

bool ends_with_png(const std::string& path) {
  if (path.size() < 5) return false;
  std::string tail = path.substr(path.size() - 4);
  std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return std::tolower(c); });
  return tail == ".png" && fs::path(path).filename().string().size() > 4;
}

/// Throws UsageError for a bad command line (see the footer).
Options parse_options(const std::vector<std::string>& args) {
  CLI::App app;
  Options o;
  define_options(app, o);
  parse_arguments(app, args, kName);
  if (app.count("results") == 0)
    throw UsageError("missing the results file RESULTS.json (see ctopt attitude plot --help)");
  if (app.count("--output") == 0) throw UsageError("missing option --output FIG.png (see ctopt attitude plot --help)");
  if (!ends_with_png(o.output))
    throw UsageError("--output '" + o.output + "': expected a file name ending in .png");
  return o;
}

/// Throws ctopt::InvalidArgument if the results cannot be read or the PNG cannot be written.
void check_files(const Options& o) {
  std::error_code ec;
  if (!fs::exists(o.results, ec)) throw InvalidArgument("cannot read '" + o.results + "': no such file");
  if (fs::is_directory(o.results, ec)) throw InvalidArgument("cannot read '" + o.results + "': it is a directory");
  if (access(o.results.c_str(), R_OK) != 0) throw InvalidArgument("cannot read '" + o.results + "': permission denied");
  check_writable_file("--output", o.output);
}

bool is_executable_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && access(p.c_str(), X_OK) == 0;
}

/// The plot script (see the file comment); throws ctopt::InvalidArgument naming the places tried.
std::string find_script() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("CTOPT_PLOT_SCRIPT"); env && *env) {
    candidates.emplace_back(env);
  } else {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) candidates.push_back((exe.parent_path().parent_path() / "share" / "ctopt" / "plot_results.py").string());
    candidates.emplace_back(plot_script_installed_path());
    candidates.emplace_back(plot_script_source_path());
  }
  std::string tried;
  for (const std::string& c : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(c, ec)) return c;
    tried += (tried.empty() ? "" : ", ") + c;
  }
  throw InvalidArgument("cannot find the plot script plot_results.py (tried: " + tried +
                        "); set CTOPT_PLOT_SCRIPT to its path");
}

/// The pythons to try, in order (see the file comment).
std::vector<std::string> python_candidates() {
  if (const char* env = std::getenv("CTOPT_PYTHON"); env && *env) return {env};
  std::vector<std::string> found;
  if (is_executable_file("/usr/bin/python3")) found.emplace_back("/usr/bin/python3");
  if (const char* path = std::getenv("PATH")) {
    std::string dirs = path;
    std::size_t start = 0;
    for (;;) {
      const std::size_t colon = dirs.find(':', start);
      const std::string dir = dirs.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
      const fs::path p = fs::path(dir.empty() ? "." : dir) / "python3";
      if (is_executable_file(p)) {
        std::error_code ec;
        if (!fs::equivalent(p, "/usr/bin/python3", ec)) found.push_back(p.string());
        break;
      }
      if (colon == std::string::npos) break;
      start = colon + 1;
    }
  }
  return found;
}

/// Exit code (−1 if it did not exit normally, 127 if it could not be started) and the merged
/// standard output and error of `argv`.
struct ProcessResult {
  int code = -1;
  std::string output;
};

ProcessResult run_process(const std::vector<std::string>& argv) {
  int fds[2];
  if (pipe(fds) != 0) throw InvalidArgument(std::string("cannot create a pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  ProcessResult r;
  if (spawned != 0) {
    close(fds[0]);
    r.code = 127;
    return r;
  }
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(fds[0], buffer, sizeof buffer);
    if (n > 0) {
      r.output.append(buffer, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;
    }
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace

int run_attitude_plot(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (asks_for_help(args)) {
    out << help_text();
    return 0;
  }
  Options options;
  try {
    options = parse_options(args);
  } catch (const UsageError& e) {
    err << "ctopt " << kName << ": " << e.what() << "\n";
    return 2;
  }
  try {
    check_files(options);
    const std::string script = find_script();
    const std::vector<std::string> pythons = python_candidates();
    if (pythons.empty())
      throw InvalidArgument("python3 not found (neither on PATH nor /usr/bin/python3); install the Debian packages "
                            "python3 and python3-matplotlib (sudo apt-get install python3-matplotlib, or run "
                            "scripts/install-deps.sh)");
    std::string tried;
    bool started = false;
    for (const std::string& python : pythons) {
      const ProcessResult r =
          run_process({python, script, options.results, "--output", options.output, "--prog", "ctopt " + std::string(kName)});
      tried += (tried.empty() ? "" : ", ") + python;
      if (r.code == 127) continue;  // cannot be started
      started = true;
      if (r.code == kNoMatplotlib) continue;  // no matplotlib for this python
      err << r.output;
      if (!r.output.empty() && r.output.back() != '\n') err << "\n";
      if (r.code != 0) {
        if (r.output.empty()) err << "ctopt " << kName << ": error: the plot script exited with status " << r.code << "\n";
        return 1;
      }
      out << "wrote " << options.output << "\n";
      return 0;
    }
    if (!started)
      throw InvalidArgument("python3 cannot be started (tried: " + tried +
                            "); install the Debian packages python3 and python3-matplotlib (or run "
                            "scripts/install-deps.sh)");
    throw InvalidArgument("matplotlib is not available to python3 (tried: " + tried + "); " + kInstallHint);
  } catch (const std::exception& e) {
    err << "ctopt " << kName << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace ctopt::app
