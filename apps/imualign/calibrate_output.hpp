#pragma once
// The method extras of the version-3 calibration file (io/calibration_file.hpp: the
// writer takes core types and the extras as an already-built JSON): segments of the rate
// table, rotations of the angle and rigid methods, poses of the accelerometer methods,
// static intervals and metrics of the field calibration. One function per method.
#include <string>
#include <vector>

#include "imualign/calib/accel_static.hpp"
#include "imualign/calib/angle_rigid_session.hpp"
#include "imualign/calib/field_calibration.hpp"
#include "imualign/calib/rate_table_session.hpp"
#include "imualign/io/calibration_file.hpp"

namespace imualign::cli {

io::CalibrationExtras rate_table_extras(const calib::RateTableSession& s);
io::Json angle_rigid_extras(const calib::AngleRigidSession& s);
io::Json accel_extras(const calib::AccelCalibration& a);
io::CalibrationExtras field_extras(const calib::FieldCalibrationResult& r, double gravity_m_s2);

// Provenance inputs: (role, path) with the SHA-256 of each file's bytes.
std::vector<InputDigest> digest_inputs(const std::vector<std::pair<std::string, std::string>>& role_path);

// Writes the file atomically when path is not empty.
void write_calibration(const std::string& path, const io::Json& j);

}  // namespace imualign::cli
