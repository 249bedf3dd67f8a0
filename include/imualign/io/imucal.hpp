#pragma once
// imucal calibration JSON (mad-lab-fau/imucal, FerrarisCalibrationInfo.to_json_file,
// format version "2.0.0"; docs/format_imucal.md). Keys:
//   cal_type "Ferraris", _format_version "2.0.0", acc_unit, gyr_unit, from_acc_unit,
//   from_gyr_unit, comment, K_a, R_a, b_a, K_g, R_g, K_ga, b_g
// imucal's correction: acc_c = R_a^-1 K_a^-1 (acc - b_a);
//                      gyr_c = R_g^-1 K_g^-1 (gyr - K_ga acc_c - b_g)
// so our M = K R with K diagonal (the norms of M's rows) and R = K^-1 M (rows of unit
// norm: the sensitive axes), exact up to rounding. The gyro is written in deg/s (imucal's
// default gyr_unit) or rad/s: b_g and K_ga in that unit (K_ga per m/s^2); the accelerometer
// in m/s^2. A sensor the calibration lacks is written as null (imucal's defaults);
// K_ga is zero when the calibration has a gyro but no g-sensitivity.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "imualign/core/estimate.hpp"
#include "imualign/io/json.hpp"

namespace imualign::io {

struct ImucalOptions {
  bool gyro_dps = true;  // gyr_unit "deg/s" (true) or "rad/s"
  std::string comment;   // imucal's free "comment" field (JSON-escaped)
};

struct ImucalTriad {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  // diagonal scale
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // rows: sensitive axes (unit norm)
  Eigen::Vector3d b = Eigen::Vector3d::Zero();      // bias in the file's unit
  Eigen::Matrix3d M() const { return K * R; }
};

struct ImucalFile {
  std::string acc_unit = "m/s^2", gyr_unit = "deg/s", from_acc_unit = "m/s^2", from_gyr_unit = "deg/s";
  std::optional<ImucalTriad> acc;
  std::optional<ImucalTriad> gyr;
  std::optional<Eigen::Matrix3d> K_ga;  // gyr_unit per m/s^2
};

// The JSON text. Throws std::invalid_argument for a non-finite number or a calibration with
// neither sensor.
std::string imucal_json(const ImuCalibration& cal, const ImucalOptions& options = {});

// Reads imucal's JSON back (cal_type Ferraris or Turntable, _format_version 2.x); null
// matrices are absent sensors. Throws InputError naming file and key.
ImucalFile imucal_from_json(const Json& j, const std::string& file);
ImucalFile read_imucal_json(const std::string& path);

}  // namespace imualign::io
