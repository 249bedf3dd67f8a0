#pragma once
// Log sample types shared by every layer (docs/architecture.md): the readers in io fill
// them, sim produces them, calib and noise consume them. Plain data, SI units, sensor
// frame for measured values. Each log keeps an optional origin per sample for messages:
// the file it came from (`path`) and the file line of each sample (`line`, empty for data
// made in memory); origin(i) formats it.
//
// The old names stay valid: io::GyroLog, io::GyroLogLayout, io::RateUnit (io/gyro_log.hpp),
// io::ImuLog (io/imu_log.hpp), sim::GyroSample (sim/gyro_simulator.hpp).
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "imualign/core/units.hpp"

namespace imualign {

// "path:line" of sample i when its line is known, else "sample i (0-based)" with the path
// when there is one.
inline std::string sample_origin(const std::string& path, const std::vector<std::size_t>& line, std::size_t i) {
  if (i < line.size() && line[i] > 0) return (path.empty() ? std::string("line ") : path + ":") + std::to_string(line[i]);
  return (path.empty() ? std::string() : path + ": ") + "sample " + std::to_string(i);
}

enum class RateUnit { kDegPerSecond, kRadPerSecond };

// Column layout of a gyro log file, kept so that `apply` can write the other columns back.
struct GyroLogLayout {
  std::vector<std::string> columns;   // header names in order
  std::vector<std::string> comments;  // '#' lines before the header, verbatim
  std::size_t header_line = 0;        // 1-based line number of the header
  std::size_t t_column = 0;
  std::array<std::size_t, 3> gyro_columns{};
  RateUnit unit = RateUnit::kDegPerSecond;
  double range_rad_s = std::numeric_limits<double>::infinity();  // from "range_dps=" metadata
  // Factor from file units to rad/s.
  double to_rad_s() const { return unit == RateUnit::kDegPerSecond ? units::kRadPerDeg : 1.0; }
};

// A gyro log, structure of arrays (one entry per sample in each vector).
struct GyroLog {
  std::string path;
  GyroLogLayout layout;
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> rate_sensor_rad_s;  // measured gyro output, rad/s
  std::vector<std::size_t> line;                   // file line of each sample, for messages (optional)
  double sample_interval_s = 0.0;                  // median time step
  std::string origin(std::size_t i) const { return sample_origin(path, line, i); }
};

// One sample of a simulated rate-table run: the true rate and what the gyros report.
struct GyroSample {
  double t_s = 0.0;
  Eigen::Vector3d actual_omega_global_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d measured_rad_s = Eigen::Vector3d::Zero();
  bool saturated = false;
};

// An IMU log (accelerometer and gyro together), structure of arrays.
struct ImuLog {
  std::string path;                                 // file (or "acc;gyro" for a pair)
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> accel_m_s2;          // measured specific force, sensor frame
  std::vector<Eigen::Vector3d> gyro_rad_s;          // measured rate, sensor frame
  std::vector<std::size_t> line;                    // file line of each sample (optional)
  double sample_interval_s = 0.0;                   // median step (after any rebuild)
  double accel_range_m_s2 = std::numeric_limits<double>::infinity();
  double gyro_range_rad_s = std::numeric_limits<double>::infinity();
  std::vector<std::string> notes;                   // what was done to the data (time rebuild)
  std::string origin(std::size_t i) const { return sample_origin(path, line, i); }
};

}  // namespace imualign
