// `ctopt imu`: estimates a strapdown IMU's orientation from a CSV recording (ctopt/imu/csv.hpp) with
// the continuous-time batch estimator (ctopt/imu/estimator.hpp) or the Madgwick filter baseline
// (ctopt/imu/filter_baseline.hpp), writes q_SE at every sample as CSV and prints a summary. This
// file only parses flags, calls the module and prints.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <ostream>
#include <string>
#include <system_error>
#include <vector>

#include "cli_support.hpp"
#include "command.hpp"
#include "command_settings.hpp"
#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/imu/csv.hpp"
#include "ctopt/imu/estimator.hpp"
#include "ctopt/imu/filter_baseline.hpp"
#include "ctopt/imu/settings.hpp"

namespace ctopt::app {

namespace {

namespace imu = ctopt::imu;

constexpr const char* kDescription =
    R"(Estimates the orientation q_SE(t) of a strapdown IMU (gyroscope, accelerometer,
magnetometer on one time base) from a CSV recording. q_SE maps East-North-Up earth
coordinates to sensor coordinates (north = magnetic north). --method batch (the default)
fits a B-spline on S3 and a gyro-bias spline to the whole recording in overlapping windows,
with the magnetic dip estimated and robust losses on the accelerometer and magnetometer
(docs/IMU.md); --method madgwick runs Madgwick's gradient-descent filter instead (the
baseline). Without the magnetometer (--no-mag) the heading is not observed
and follows the gyro from the start.
)";

constexpr const char* kFooter = R"(input (--input): a header row exactly
  t,gx,gy,gz,ax,ay,az,mx,my,mz
then one row per sample: time t (s, strictly increasing), gyro (rad/s), specific force
(m/s^2; at rest +g along up), magnetic field (any unit), all in the sensor frame. CRLF line
ends, spaces around fields and blank lines are accepted; every bad row is reported with its
line number. Bad readings (--bad-samples skip, the default): a nan/inf field or a row
repeating the previous time is read, then skipped and counted in the summary ("bad
samples"): a sample with a bad t or gyro, or a repeated time, is dropped (no output row);
a bad accelerometer or magnetometer triad gives no term for that sensor at that sample.
--bad-samples reject reports them as bad lines instead. A time before the previous row's
is always a bad line.

output (--output): a header row t,qx,qy,qz,qw, then one row per kept input sample: q_SE in the
order [x, y, z, w] (vector part first), 17 significant digits. The file is written only when
the run succeeds (through FILE.tmp, renamed at the end). A summary table goes to standard
output, progress over the batch windows to standard error.

exit status: 0 on success; 1 if the input cannot be read or has bad rows, the run fails, or
the output cannot be written; 2 for a usage error (unknown option, a value out of range,
a missing --input or --output).
)";

/// The option texts, bound to CLI11 and converted after parsing.
struct ImuOptions {
  std::string input, output, method, gyro_noise_density, gyro_bias_walk, accel_noise, mag_noise, initial_bias_sigma,
      order, knot_spacing, bias_knot_spacing, loss, accel_loss_scale, mag_loss_scale, window_length, window_overlap,
      accel_norm_tolerance, bearing_rate, max_iterations, threads, beta, zeta, bad_samples;
  bool no_mag = false;
  bool dry_run = false;
};

/// Options of the batch estimator only (a usage error with --method madgwick).
const char* const kBatchOnly[] = {"--gyro-noise-density", "--gyro-bias-walk", "--accel-noise",   "--mag-noise",
                                  "--initial-bias-sigma", "--order",          "--knot-spacing",  "--bias-knot-spacing",
                                  "--loss",               "--accel-loss-scale", "--mag-loss-scale", "--accel-norm-tolerance",
                                  "--bearing-rate",       "--window-length",
                                  "--window-overlap",     "--max-iterations", "--threads"};
/// Options of the filter only (a usage error with --method batch).
const char* const kFilterOnly[] = {"--beta", "--zeta"};

std::string d(double x) { return format_double(x); }

CLI::Validator path_check(const std::string& flag) {
  return text_check([flag](const std::string& text) {
    return text.empty() ? "option " + flag + " needs a non-empty value" : std::string();
  });
}

CLI::Validator choice_check(const std::string& flag, std::vector<std::string> choices, const std::string& expected) {
  return text_check([flag, choices = std::move(choices), expected](const std::string& text) {
    for (const std::string& c : choices)
      if (text == c) return std::string();
    return flag + " '" + text + "': unknown, expected " + expected;
  });
}

void define_options(CLI::App& app, ImuOptions& o) {
  const imu::ImuSettings def = imu::ImuSettings::consumer_mems();
  const imu::MadgwickSettings filter_def;
  configure_command(app, "ctopt imu --input FILE --output FILE [options]", 30);
  app.description(kDescription);
  app.footer(kFooter);
  const auto add = [&app](const char* group, const char* name, std::string& target, const char* placeholder,
                          const std::string& text, const CLI::Validator& check) {
    app.add_option(name, target, text)->option_text(placeholder)->check(check)->group(group);
  };
  const auto positive = [](double x) { return x > 0.0; };
  const auto non_negative = [](double x) { return x >= 0.0; };
  const char* io = "input and output";
  add(io, "--input", o.input, "FILE", "the IMU recording, CSV (layout below; required)", path_check("--input"));
  add(io, "--output", o.output, "FILE", "where to write q_SE at every sample, CSV (layout below;\nrequired)",
      path_check("--output"));
  add(io, "--method", o.method, "NAME",
      "batch (the continuous-time estimator) or madgwick (the filter\nbaseline) (default: batch)",
      choice_check("--method", {"batch", "madgwick"}, "batch or madgwick"));

  const char* sensor = "sensor model (--method batch)";
  add(sensor, "--gyro-noise-density", o.gyro_noise_density, "X",
      "gyro white noise, rad/s/sqrt(Hz), > 0 (default: " + d(def.gyro_noise_density) + ")",
      number_check("--gyro-noise-density", positive, "a number of rad/s/sqrt(Hz) > 0"));
  add(sensor, "--gyro-bias-walk", o.gyro_bias_walk, "X",
      "gyro bias random walk, rad/s/sqrt(s), > 0 (default: " + d(def.gyro_bias_walk) + ")",
      number_check("--gyro-bias-walk", positive, "a number of rad/s/sqrt(s) > 0"));
  add(sensor, "--accel-noise", o.accel_noise, "RAD",
      "sigma of the accelerometer's gravity direction per sample, rad,\n> 0 (default: " + d(def.accel_noise) + ")",
      number_check("--accel-noise", positive, "a number of rad > 0"));
  add(sensor, "--mag-noise", o.mag_noise, "RAD",
      "sigma of the magnetometer's field direction per sample, rad, > 0\n(default: " + d(def.mag_noise) + ")",
      number_check("--mag-noise", positive, "a number of rad > 0"));
  add(sensor, "--initial-bias-sigma", o.initial_bias_sigma, "RAD_PER_S",
      "prior sigma of the gyro bias at the start, rad/s, > 0 (default: " + d(def.initial_bias_sigma) + ")",
      number_check("--initial-bias-sigma", positive, "a number of rad/s > 0"));

  const char* model = "model (--method batch)";
  add(model, "--order", o.order, "O",
      "spline order (degree + 1) of the attitude and bias splines,\n" + std::to_string(imu::ImuSettings::kMinOrder) +
          " ... " + std::to_string(imu::ImuSettings::kMaxOrder) + " (default: " + std::to_string(def.order) + ")",
      integer_check("--order", imu::ImuSettings::kMinOrder, imu::ImuSettings::kMaxOrder,
                    "an integer in " + std::to_string(imu::ImuSettings::kMinOrder) + " ... " +
                        std::to_string(imu::ImuSettings::kMaxOrder)));
  add(model, "--knot-spacing", o.knot_spacing, "S",
      "attitude knot spacing, s, > 0 (default: " + d(def.knot_spacing) + ")",
      number_check("--knot-spacing", positive, "a number of seconds > 0"));
  add(model, "--bias-knot-spacing", o.bias_knot_spacing, "S",
      "gyro-bias knot spacing, s, > 0 (default: " + d(def.bias_knot_spacing) + ")",
      number_check("--bias-knot-spacing", positive, "a number of seconds > 0"));
  add(model, "--loss", o.loss, "NAME",
      "robust loss on the accelerometer and magnetometer residuals:\nnone, huber or cauchy (default: " +
          imu::to_string(def.loss) + ")",
      choice_check("--loss", {"none", "huber", "cauchy"}, "none, huber or cauchy"));
  add(model, "--accel-loss-scale", o.accel_loss_scale, "X",
      "robust scale of the accelerometer residual, in units of\n--accel-noise (sigmas), > 0 (default: " +
          d(def.accel_loss_scale) + ")",
      number_check("--accel-loss-scale", positive, "a number of sigmas > 0"));
  add(model, "--mag-loss-scale", o.mag_loss_scale, "X",
      "robust scale of the magnetometer residual, in units of\n--mag-noise (sigmas), > 0 (default: " +
          d(def.mag_loss_scale) + ")",
      number_check("--mag-loss-scale", positive, "a number of sigmas > 0"));
  add(model, "--accel-norm-tolerance", o.accel_norm_tolerance, "X",
      "accelerometer sigma inflation with |norm(a) - g|: sigma =\naccel-noise * (1 + |norm(a) - g| / (X g)), "
      "dimensionless, >= 0;\n0 = none (default: " + d(def.accel_norm_tolerance) + ")",
      number_check("--accel-norm-tolerance", non_negative, "a dimensionless number >= 0"));
  add(model, "--bearing-rate", o.bearing_rate, "HZ",
      "rate at which accelerometer and magnetometer samples enter the\nproblem, Hz, > 0 (default: " +
          d(def.bearing_rate) + ")",
      number_check("--bearing-rate", positive, "a number of Hz > 0"));

  const char* processing = "processing (--method batch)";
  add(processing, "--window-length", o.window_length, "S",
      "length of one batch window, s, > 0 (default: " + d(def.window_length) + ")",
      number_check("--window-length", positive, "a number of seconds > 0"));
  add(processing, "--window-overlap", o.window_overlap, "S",
      "overlap of consecutive windows, s, >= 0 and < the window length\n(default: " + d(def.window_overlap) + ")",
      number_check("--window-overlap", non_negative, "a number of seconds >= 0"));
  add(processing, "--max-iterations", o.max_iterations, "N",
      "Levenberg-Marquardt iterations per window, >= 1 (default: " + std::to_string(def.max_iterations) + ")",
      integer_check("--max-iterations", 1, 1000000, "an integer in 1 ... 1000000"));
  add(processing, "--threads", o.threads, "N",
      "worker threads of the solver, >= 1; the results are identical for\nany N (default: " +
          std::to_string(def.threads) + ")",
      integer_check("--threads", 1, 1024, "an integer in 1 ... 1024"));

  const char* filter = "filter baseline (--method madgwick)";
  add(filter, "--beta", o.beta, "X",
      "gradient-step gain beta, 1/s, >= 0 (default: " + d(filter_def.beta) + ")",
      number_check("--beta", non_negative, "a number of 1/s >= 0"));
  add(filter, "--zeta", o.zeta, "X",
      "gyro-bias gain zeta, 1/s, >= 0; 0 = no bias compensation\n(default: " + d(filter_def.zeta) + ")",
      number_check("--zeta", non_negative, "a number of 1/s >= 0"));

  app.add_flag("--no-mag", o.no_mag,
               "do not use the magnetometer (both methods): tilt from gravity,\nheading from the gyro only "
               "(default: the magnetometer is used)")
      ->group("both methods");
  add("both methods", "--bad-samples", o.bad_samples, "POLICY",
      "skip or reject input rows with a nan/inf field or a repeated time\n(see below) (default: skip)",
      choice_check("--bad-samples", {"skip", "reject"}, "skip or reject"));
  app.add_flag("--dry-run", o.dry_run,
               "check the options and read the recording, print what would run and\nexit without "
               "estimating or writing the output")
      ->group("both methods");
  app.set_help_flag("-h,--help", "this text (every option with its default and unit)")->group("both methods");
}

std::string help_text() {
  CLI::App app;
  ImuOptions o;
  define_options(app, o);
  return app.help();
}

/// What the run does, from the parsed options (usage errors as UsageError): the files, and the
/// method and settings (command_settings.hpp).
struct ImuJob : ImuMethod {
  std::string input, output;
  bool dry_run = false;
};

/// The method and settings of the parsed options (everything but the files).
ImuMethod make_method(const CLI::App& app, const ImuOptions& o) {
  const auto given = [&app](const char* name) { return app.count(name) > 0; };
  ImuMethod m;
  m.madgwick = given("--method") && o.method == "madgwick";
  if (given("--bad-samples")) m.bad_samples = imu::parse_bad_sample_policy(o.bad_samples);
  const auto only_with = [&given](const auto& flags, const char* method, const char* other) {
    for (const char* flag : flags)
      if (given(flag))
        throw UsageError(std::string(flag) + " applies to --method " + method + " only, expected no " + flag +
                         " with --method " + other);
  };
  if (m.madgwick)
    only_with(kBatchOnly, "batch", "madgwick");
  else
    only_with(kFilterOnly, "madgwick", "batch");

  imu::ImuSettings& s = m.settings;
  s = imu::ImuSettings::consumer_mems();
  const auto number = [&](const char* flag, const std::string& text, double& field) {
    if (given(flag)) field = *to_double(text);
  };
  number("--gyro-noise-density", o.gyro_noise_density, s.gyro_noise_density);
  number("--gyro-bias-walk", o.gyro_bias_walk, s.gyro_bias_walk);
  number("--accel-noise", o.accel_noise, s.accel_noise);
  number("--mag-noise", o.mag_noise, s.mag_noise);
  number("--initial-bias-sigma", o.initial_bias_sigma, s.initial_bias_sigma);
  if (given("--order")) s.order = static_cast<int>(*to_integer(o.order));
  number("--knot-spacing", o.knot_spacing, s.knot_spacing);
  number("--bias-knot-spacing", o.bias_knot_spacing, s.bias_knot_spacing);
  if (given("--loss")) s.loss = imu::parse_robust_loss(o.loss);
  number("--accel-loss-scale", o.accel_loss_scale, s.accel_loss_scale);
  number("--mag-loss-scale", o.mag_loss_scale, s.mag_loss_scale);
  number("--accel-norm-tolerance", o.accel_norm_tolerance, s.accel_norm_tolerance);
  number("--bearing-rate", o.bearing_rate, s.bearing_rate);
  number("--window-length", o.window_length, s.window_length);
  number("--window-overlap", o.window_overlap, s.window_overlap);
  if (given("--max-iterations")) s.max_iterations = static_cast<int>(*to_integer(o.max_iterations));
  if (given("--threads")) s.threads = static_cast<int>(*to_integer(o.threads));
  s.use_magnetometer = !o.no_mag;
  if (!m.madgwick && !(s.window_overlap < s.window_length))
    throw UsageError("--window-overlap " + d(s.window_overlap) + " s: not shorter than --window-length " +
                     d(s.window_length) + " s, expected an overlap in [0, " + d(s.window_length) + " s[");
  if (!m.madgwick) s.validate();  // what the flags above cannot see (InvalidArgument, exit 2)

  number("--beta", o.beta, m.filter.beta);
  number("--zeta", o.zeta, m.filter.zeta);
  m.filter.use_magnetometer = s.use_magnetometer;
  m.filter.validate();
  return m;
}

ImuJob make_job(const CLI::App& app, const ImuOptions& o) {
  const auto given = [&app](const char* name) { return app.count(name) > 0; };
  ImuJob job;
  job.dry_run = o.dry_run;
  if (!given("--input")) throw UsageError("missing --input FILE, expected the IMU recording (CSV) to read");
  if (!given("--output")) throw UsageError("missing --output FILE, expected the CSV file to write the orientation to");
  job.input = o.input;
  job.output = o.output;
  {
    std::error_code ec;
    if (job.input == job.output || std::filesystem::equivalent(job.input, job.output, ec))
      throw UsageError("--output '" + job.output + "' is the --input file, expected a different file");
  }
  static_cast<ImuMethod&>(job) = make_method(app, o);
  return job;
}

/// Progress over the batch windows on standard error: a line rewritten in place on a terminal,
/// otherwise a line whenever another 10 % of the windows are done. Silent for a single window.
class WindowProgress {
 public:
  WindowProgress(std::ostream& err, bool terminal) : err_(err), terminal_(terminal) {}
  void operator()(int done, int total) {
    if (total <= 1) return;
    const int decile = 10 * done / total;
    if (terminal_) {
      err_ << "\rctopt imu: window " << done << "/" << total << " solved" << std::flush;
      open_ = true;
      if (done == total) finish();
    } else if (decile > last_decile_ || done == total) {
      err_ << "ctopt imu: window " << done << "/" << total << " solved\n";
      last_decile_ = decile;
    }
  }
  void finish() {
    if (open_) err_ << "\n";
    open_ = false;
  }

 private:
  std::ostream& err_;
  const bool terminal_;
  bool open_ = false;
  int last_decile_ = 0;
};

std::string g6(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

/// One row of the summary table.
void row(std::ostream& out, const char* name, const std::string& value) {
  out << "  " << name << std::string(14 - std::string(name).size(), ' ') << value << "\n";
}

/// Writes the orientation CSV to `path` through `path`.tmp; removes the temporary file on failure.
void write_output(const std::string& path, const imu::ImuRecording& rec, const std::vector<S3>& attitude) {
  const std::string tmp = path + ".tmp";
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw InvalidArgument("cannot write --output: cannot create '" + tmp + "'");
      imu::write_orientation_csv(out, rec, attitude);
      out.close();
      if (!out) throw InvalidArgument("cannot write --output: writing '" + tmp + "' failed");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw InvalidArgument("cannot write --output '" + path + "': renaming '" + tmp + "' failed: " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw;
  }
}

/// The "samples" row: the samples estimated from, and how many rows were dropped if any were.
std::string samples_cell(const imu::ImuRecording& raw, const imu::ScreenedRecording& screened) {
  const std::size_t dropped = screened.report.dropped.size();
  return std::to_string(screened.recording().size()) +
         (dropped == 0 ? std::string()
                       : " (of " + std::to_string(raw.size()) + " rows; " + std::to_string(dropped) + " dropped)");
}

}  // namespace

ImuMethod imu_method_from_arguments(const std::vector<std::string>& args) {
  CLI::App app;
  ImuOptions options;
  define_options(app, options);
  try {
    parse_arguments(app, args, "imu");
    return make_method(app, options);
  } catch (const UsageError& e) {
    throw InvalidArgument(e.what());
  }
}

int run_imu(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  if (asks_for_help(args)) {
    out << help_text();
    return 0;
  }
  CLI::App app;
  ImuOptions options;
  define_options(app, options);
  ImuJob job;
  try {
    parse_arguments(app, args, "imu");
    job = make_job(app, options);
  } catch (const UsageError& e) {
    err << "ctopt imu: " << e.what() << "\n";
    return 2;
  } catch (const InvalidArgument& e) {
    err << "ctopt imu: " << e.what() << "\n";
    return 2;
  }

  if (job.dry_run) {
    try {
      const imu::ImuRecording raw = imu::read_imu_csv_file(job.input, job.bad_samples);
      const imu::ScreenedRecording screened(raw, job.bad_samples);
      const imu::ImuRecording& rec = screened.recording();
      out << "ctopt imu: --dry-run: the options are valid and " << job.input << " reads; this would run\n";
      row(out, "samples", samples_cell(raw, screened));
      row(out, "duration", g6(rec.duration()) + " s");
      row(out, "method", job.madgwick ? "madgwick (beta " + d(job.filter.beta) + " 1/s, zeta " + d(job.filter.zeta) + " 1/s)"
                                      : "batch (order " + std::to_string(job.settings.order) + ", knot spacing " +
                                            d(job.settings.knot_spacing) + " s, loss " + imu::to_string(job.settings.loss) + ")");
      row(out, "magnetometer", job.settings.use_magnetometer ? "used" : "not used (--no-mag)");
      row(out, "bad samples", screened.report.total() == 0 ? std::string("none") : screened.report.summary());
      row(out, "output", job.output + " (not written)");
      return 0;
    } catch (const std::exception& e) {
      err << "ctopt imu: error: " << e.what() << "\n";
      return 1;
    }
  }
  WindowProgress progress(err, &err == &std::cerr && isatty(STDERR_FILENO) == 1);
  try {
    for (const std::string& path : {job.output, job.output + ".tmp"})
      if (const std::string why = unwritable_file_reason("--output", path); !why.empty()) throw InvalidArgument(why);
    const imu::ImuRecording raw = imu::read_imu_csv_file(job.input, job.bad_samples);
    const imu::ScreenedRecording screened(raw, job.bad_samples);  // the estimators then find nothing
    const imu::ImuRecording& rec = screened.recording();

    std::vector<S3> attitude;
    std::string windows = "-", iterations = "-", converged = "-", downweighted = "-", dip = "-", method;
    bool not_converged = false;
    const double dip_deg_factor = 180.0 / M_PI;
    if (job.madgwick) {
      imu::MadgwickEstimate f = imu::madgwick_filter(rec, job.filter);
      attitude = std::move(f.attitude);
      method = "madgwick (beta " + d(job.filter.beta) + " 1/s, zeta " + d(job.filter.zeta) + " 1/s)";
      if (job.filter.use_magnetometer) dip = g6(f.dip_angle * dip_deg_factor) + " deg (mean of the measured field)";
    } else {
      const imu::ImuSettings& s = job.settings;
      imu::OrientationEstimate est =
          imu::estimate_orientation(rec, s, [&progress](int done, int total) { progress(done, total); });
      progress.finish();
      attitude = std::move(est.attitude);
      method = "batch (order " + std::to_string(s.order) + ", knot spacing " + d(s.knot_spacing) + " s, loss " +
               imu::to_string(s.loss) + ")";
      windows = std::to_string(est.windows);
      iterations = std::to_string(est.iterations);
      converged = est.converged ? "yes" : "no";
      not_converged = !est.converged;
      if (s.use_magnetometer) dip = g6(est.dip_angle * dip_deg_factor) + " deg (estimated)";
      downweighted = "accel " + std::to_string(est.downweighted_accel) +
                     (s.use_magnetometer ? ", mag " + std::to_string(est.downweighted_mag) : std::string()) +
                     " (samples beyond the robust scale)";
    }
    write_output(job.output, rec, attitude);

    const double duration = rec.duration();
    out << "ctopt imu: " << job.input << " -> " << job.output << "\n";
    row(out, "samples", samples_cell(raw, screened));
    row(out, "duration", g6(duration) + " s");
    row(out, "rate", g6(static_cast<double>(rec.size() - 1) / duration) + " Hz (mean)");
    row(out, "method", method);
    row(out, "magnetometer", job.settings.use_magnetometer ? "used" : "not used (--no-mag)");
    row(out, "windows", windows);
    row(out, "iterations", iterations);
    row(out, "converged", converged);
    row(out, "dip angle", dip);
    row(out, "downweighted", downweighted);
    row(out, "bad samples", screened.report.total() == 0 ? std::string("none") : screened.report.summary());
    out.flush();
    if (not_converged)
      err << "ctopt imu: warning: the solve did not converge in every window within --max-iterations "
          << job.settings.max_iterations << "; the output is the last iterate\n";
    return 0;
  } catch (const std::exception& e) {
    progress.finish();
    err << "ctopt imu: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace ctopt::app
