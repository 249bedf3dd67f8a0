#pragma once
// Gyro log files: CSV with a header that names units.
//
//   # imualign-log v1 sample_rate_hz=2000 range_dps=450      (optional '#' lines, before the header)
//   t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps[,any other columns]
//   0.0000,0.01,-0.02,0.003
//
// Time is `t_s` (seconds, strictly increasing). Rates are `gyro_{x,y,z}_dps` (deg/s) or
// `gyro_{x,y,z}_rad_s` (rad/s), all three in the same unit. Other columns are allowed and
// kept by `apply`. `range_dps=` in a comment line gives the full-scale range used to
// detect saturated samples. See docs/formats.md.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "imualign/core/samples.hpp"

namespace imualign::io {

// The sample types live in core (core/samples.hpp); the io names stay valid.
using imualign::GyroLog;
using imualign::GyroLogLayout;
using imualign::RateUnit;

// Value of "key=value" in the '#' comment lines before the header (e.g. range_dps=450);
// NaN when absent. Shared by the IMU log reader (imu_log.hpp).
double log_metadata_value(const std::vector<std::string>& comments, std::string_view key);

// Median time step of a log (at least 2 samples); throws InputError at the first step
// longer than max_gap_factor medians (0: no check). Shared by the IMU log reader.
double median_step_checked(const std::string& path, const std::vector<double>& t_s, const std::vector<std::size_t>& line,
                           double max_gap_factor);

// Parses the header line (and remembers the comment lines seen before it). Throws
// InputError naming the missing column and the expected header.
GyroLogLayout parse_gyro_header(std::string_view header, std::vector<std::string> comments, const std::string& file,
                                std::size_t line);

struct GyroLogReadOptions {
  // A step longer than max_gap_factor times the median step is a gap (error). 0 disables.
  double max_gap_factor = 1.5;
};

// Reads and validates a whole log: header, numbers, finite values, strictly increasing
// time, no gaps. Throws InputError with file, line and column.
GyroLog read_gyro_log(const std::string& path, const GyroLogReadOptions& options = {});

class AtomicFile;

// Writes a gyro log: comment lines, header, then one row per sample with time to
// time_decimals and rates to rate_decimals digits after the point.
class GyroLogWriter {
 public:
  GyroLogWriter(AtomicFile& out, RateUnit unit, const std::vector<std::string>& comments, int rate_decimals = 9,
                int time_decimals = 9);
  ~GyroLogWriter();
  void write(double t_s, const Eigen::Vector3d& rate_rad_s);
  void flush();

 private:
  AtomicFile& out_;
  double scale_;
  int rate_decimals_;
  int time_decimals_;
  std::string buffer_;
};

// Text safe to print in a message: bytes outside printable ASCII become \xNN.
std::string printable(std::string_view text);

// Expected header text, used in messages.
inline constexpr std::string_view kGyroHeaderExample = "t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps";

}  // namespace imualign::io
