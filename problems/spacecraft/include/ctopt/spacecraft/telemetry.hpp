/// \file
/// ctopt/spacecraft/telemetry.hpp — the readings files of one recording (gyro, sun, TAM; each at
/// its own rate, with its own gaps; ctopt/spacecraft/readings_file.hpp) as one SensorReadings for
/// the estimators.
///
///     const GyroFile gyro = read_gyro_file("gyro.csv");
///     const BearingFile sun = read_bearing_file("sun.csv", ReadingsFileKind::kSun);
///     const Telemetry telemetry = assemble_telemetry(&gyro, &sun, nullptr);
///     estimator->estimate(telemetry.readings, settings);          // times t − telemetry.t0
///
/// Time origin: t0 = the earliest reading of all files; the estimators see t − t0 on [0, T] with
/// T = the latest reading − t0 (files that start at 0, as `ctopt attitude --dump` writes, are
/// unchanged). Periods: each sensor's is its file's median reading interval
/// (SensorReadings::gyro_period, …); the reference SensorReadings::sensor_period is the gyro's if
/// a gyro file is given, else the shortest of the bearing sensors' (the rate the splines' default
/// knot spacing scales with, Section IV.E). The sensors are those whose files are given.
///
/// Errors (ctopt::InvalidArgument naming the file and the times): no sun or TAM file (the gyro
/// alone cannot observe the attitude), a file whose readings do not overlap in time those of the
/// other files (a file from another pass, a clock on another origin) and a recording of zero
/// length (then no file has two readings, so every sensor with a file has a period).
#pragma once

#include "ctopt/spacecraft/readings.hpp"
#include "ctopt/spacecraft/readings_file.hpp"

namespace ctopt::spacecraft {

/// One recording's readings on the estimators' time origin (see header).
struct Telemetry {
  SensorReadings readings;  ///< times t − t0, duration T, the periods
  double t0 = 0.0;          ///< the file time of the estimators' t = 0, s
  SensorSet sensors;        ///< the sensors with a file
};

/// Joins the files given (null = no such sensor; see header).
Telemetry assemble_telemetry(const GyroFile* gyro, const BearingFile* sun, const BearingFile* tam);

}  // namespace ctopt::spacecraft
