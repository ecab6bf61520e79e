// The CSV dump of the first seed (ctopt/experiments/spacecraft/results.hpp, write_first_seed_dump).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "ctopt/core/error.hpp"
#include "ctopt/core/format.hpp"
#include "ctopt/experiments/spacecraft/results.hpp"

namespace ctopt::spacecraft {

namespace {

void append(std::string& row, double x) {
  row += ',';
  row += format_double(x);
}
void append(std::string& row, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) append(row, v(i));
}
void append(std::string& row, const Eigen::Vector4d& q) {
  for (int i = 0; i < 4; ++i) append(row, q(i));
}

void write_file(const std::filesystem::path& path, const std::string& text, DumpReport& report) {
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw InvalidArgument("cannot open '" + path.string() + "' for writing");
  file << text;
  file.flush();
  if (!file) throw InvalidArgument("error while writing '" + path.string() + "'");
  report.written.push_back(path.string());
}

std::string bearing_csv(const std::vector<BearingReading>& readings, const char* reference_columns) {
  std::string csv = std::string("t,x,y,z,") + reference_columns + "\n";
  for (const BearingReading& r : readings) {
    std::string row = format_double(r.t);
    append(row, r.measured);
    append(row, r.reference);
    csv += row + "\n";
  }
  return csv;
}

/// True if `t` is one of the (sorted) sample times within 1e-6 s.
bool is_sample_time(const std::vector<double>& samples, double t) {
  const auto it = std::lower_bound(samples.begin(), samples.end(), t - 1e-6);
  return it != samples.end() && std::abs(*it - t) <= 1e-6;
}

std::string estimate_csv(const std::vector<TruthSample>& truth, const AttitudeTrajectory& estimate) {
  const std::vector<double> samples = estimate.sample_times();
  std::string csv = "t,qx,qy,qz,qw\n";
  for (const TruthSample& s : truth) {
    if (samples.empty() ? (s.t < estimate.t_begin() || s.t > estimate.t_end()) : !is_sample_time(samples, s.t))
      continue;
    Eigen::Vector4d q = estimate.attitude(s.t).coeffs();
    if (q.dot(s.attitude.coeffs()) < 0.0) q = -q;  // same rotation, the truth's hemisphere
    std::string row = format_double(s.t);
    append(row, q);
    csv += row + "\n";
  }
  return csv;
}

}  // namespace

DumpReport write_first_seed_dump(const std::string& directory, const ExperimentResults& results) {
  if (!results.first_seed)
    throw InvalidArgument("write_first_seed_dump: the results hold no first-seed data (run with "
                          "RunHooks::keep_first_seed)");
  const FirstSeedRecord& first = *results.first_seed;
  const SimulatedData& data = first.data;
  const std::filesystem::path dir(directory);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw InvalidArgument("cannot create the dump directory '" + directory + "'" +
                          (ec ? ": " + ec.message() : std::string()));
  DumpReport report;

  std::string truth = "t,qx,qy,qz,qw,wx,wy,wz,bx,by,bz\n";
  for (const TruthSample& s : data.truth) {
    std::string row = format_double(s.t);
    append(row, s.attitude.coeffs());
    append(row, s.omega);
    append(row, s.bias);
    truth += row + "\n";
  }
  write_file(dir / "truth.csv", truth, report);
  // The prior mean the estimators were given, x,y,z,w: `ctopt attitude estimate --prior-attitude
  // $(cat prior_attitude.txt)` on the readings below repeats the run's estimates bit for bit.
  const Eigen::Vector4d prior = data.prior_attitude_mean.coeffs();
  std::string prior_text = format_double(prior(0));
  for (int i = 1; i < 4; ++i) append(prior_text, prior(i));
  write_file(dir / "prior_attitude.txt", prior_text + "\n", report);

  const SensorSet& used = results.config.sensors;
  if (used.gyro) {
    std::string gyro = "t,x,y,z\n";
    for (const GyroReading& r : data.readings.gyro) {
      std::string row = format_double(r.t);
      append(row, r.rate);
      gyro += row + "\n";
    }
    write_file(dir / "gyro.csv", gyro, report);
  }
  if (used.sun) write_file(dir / "sun.csv", bearing_csv(data.readings.sun, "sx,sy,sz"), report);
  if (used.tam) write_file(dir / "tam.csv", bearing_csv(data.readings.tam, "bx,by,bz"), report);

  for (std::size_t k = 0; k < results.config.estimators.size() && k < first.trajectories.size(); ++k) {
    const std::string& name = results.config.estimators[k];
    const std::string file = "estimate_" + name + ".csv";
    if (!first.trajectories[k]) {
      std::string why;
      if (k < results.estimators.size() && !results.estimators[k].failures.empty())
        why = results.estimators[k].failures.front();
      report.skipped.push_back(file + " not written: " + name + " failed on seed " + std::to_string(data.seed) +
                               (why.empty() ? std::string() : " (" + why + ")"));
      continue;
    }
    write_file(dir / file, estimate_csv(data.truth, *first.trajectories[k]), report);
  }
  return report;
}

}  // namespace ctopt::spacecraft
