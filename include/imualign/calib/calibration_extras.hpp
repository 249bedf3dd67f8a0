#pragma once
// The method extras of the version-3 calibration file: the writer
// (io/calibration_file.hpp, imu_calibration_to_json) takes core types and each method's
// extras as JSON built here, from the method's own result: segments of the rate table,
// rotations of the angle and rigid methods, poses of the accelerometer methods, static
// intervals and metrics of the field calibration. One function per method; the CLI and
// Python write the same file with them. The reader's list of accepted extras keys is in
// io/calibration_file.cpp.
#include "imualign/calib/accel_static.hpp"
#include "imualign/calib/angle_rigid_session.hpp"
#include "imualign/calib/field_calibration.hpp"
#include "imualign/calib/rate_table_session.hpp"
#include "imualign/io/calibration_file.hpp"

namespace imualign::calib {

io::CalibrationExtras rate_table_extras(const RateTableSession& s);
io::Json angle_rigid_extras(const AngleRigidSession& s);
io::Json accel_extras(const AccelCalibration& a);
io::CalibrationExtras field_extras(const FieldCalibrationResult& r, double gravity_m_s2);

// The whole version-3 file of a method, as `imualign calibrate` / `field-calibrate` write
// it (the CLI and Python call these): the estimate(s), the frame, the extras.
io::Json rate_table_calibration_json(const RateTableSession& s);  // frame "global"
// Frame "accelerometer_triad": the accelerometer's upper-triangular T fixes the body frame.
io::Json field_calibration_json(const FieldCalibrationResult& r, double gravity_m_s2);

}  // namespace imualign::calib
