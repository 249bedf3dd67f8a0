#pragma once
// imu_tk calibration files (`.calib`, docs/format_imu_tk.md): what imu_tk's
// CalibratedTriad_::save writes and CalibratedTriad_::load reads, one file per triad:
//
//   misalignment matrix T (3 rows of 3)    unit diagonal
//   scale matrix K (3 rows of 3)           diagonal
//   bias B (3 numbers, one per line)       in the unit of the raw samples
//
// as whitespace-separated numbers (load reads 21 numbers with operator>>, so the file holds
// no comment). imu_tk's model: X' = T K (X - B), i.e. our A = T K and B = bias. The split
// is exact: K = diag(A_00, A_11, A_22), T = A K^-1. imu_tk integrates the gyro in rad/s,
// so the gyro bias is written in rad/s, the accelerometer's in m/s^2. imu_tk has no
// g-sensitivity term.
#include <Eigen/Core>
#include <string>

#include "imualign/core/estimate.hpp"

namespace imualign::io {

struct ImuTkTriad {
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();  // misalignment, unit diagonal
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  // scale, diagonal
  Eigen::Vector3d B = Eigen::Vector3d::Zero();      // bias, SI (rad/s or m/s^2)
  Eigen::Matrix3d A() const { return T * K; }
};

// Throws std::invalid_argument when a diagonal entry of A is not positive or a number is
// not finite.
ImuTkTriad imu_tk_triad(const TriadEstimate& estimate);
std::string imu_tk_calib_text(const ImuTkTriad& triad);

// Reads the 21 numbers as imu_tk's load does, and refuses what load would misread: fewer
// numbers, anything after the 21st, a non-number. Throws InputError with line and column.
ImuTkTriad parse_imu_tk_calib(const std::string& text, const std::string& file);
ImuTkTriad read_imu_tk_calib(const std::string& path);

}  // namespace imualign::io
