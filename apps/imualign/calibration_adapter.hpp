#pragma once
// TEMPORARY adapter until read_imu_calibration lands: the calibration file of versions 1
// and 2 (io::read_calibration_file: gyro M, b and an optional accelerometer block) as the
// ImuCalibration every consumer is coded against. The integrator swaps it for
// io::read_imu_calibration(path) at merge.
#include <string>

#include "imualign/core/estimate.hpp"

namespace imualign::cli {

// TEMPORARY adapter until read_imu_calibration lands.
ImuCalibration read_imu_calibration_adapter(const std::string& path);

}  // namespace imualign::cli
