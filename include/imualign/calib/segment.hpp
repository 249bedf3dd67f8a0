#pragma once
// A segment: the samples of one constant-rate window of a rate-table log, reduced to
// what the calibration uses (docs/math.md section 3): the mean measured output and the reference
// rate vector over the window, and the noise of that mean.
#include <Eigen/Core>
#include <cstddef>
#include <string>

namespace imualign::calib {

struct Segment {
  int step = -1;                 // schedule step index (0-based)
  std::string label;             // schedule label, e.g. "+x 100 dps"
  std::size_t first = 0;         // first sample index in the log
  std::size_t count = 0;         // number of samples
  double t_begin_s = 0.0;        // log time of the first and last sample
  double t_end_s = 0.0;
  Eigen::Vector3d mean_measured_rad_s = Eigen::Vector3d::Zero();  // sample mean of the gyro output
  Eigen::Vector3d omega_global_rad_s = Eigen::Vector3d::Zero();   // reference rate (mean over the same samples)
  // Variance of the error of mean_measured per channel, rad^2/s^2: the Allan variance at
  // the window length from the log's noise (see noise_estimate.hpp). 0 if unknown.
  Eigen::Vector3d noise_var_rad2_s2 = Eigen::Vector3d::Zero();
  // Samples of the window left out of the mean as outliers (segment_outliers.hpp); the
  // mean is over count - outliers samples.
  std::size_t outliers = 0;
};

}  // namespace imualign::calib
