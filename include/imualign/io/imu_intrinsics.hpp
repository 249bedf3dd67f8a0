#pragma once
// OpenVINS / Kalibr-style IMU intrinsics block (kalibr_imu_chain.yaml), see
// docs/format_openvins.md. OpenVINS's "kalibr" IMU model, in its notation:
//
//   w_m = Tw * R_IMUtoGYRO * w_I + Tg * a_I + b_g       (Dw = Tw^-1 lower triangular)
//   a_m = Ta * R_IMUtoACC  * a_I + b_a                   (Da = Ta^-1 lower triangular, R_IMUtoACC = I)
//
// Our model is G = M * omega_global + b. With no accelerometer, the IMU frame I is our
// global frame and M = Tw * R_IMUtoGYRO, split exactly as decompose() does:
// Tw = diag(scale) * L (lower triangular, positive diagonal), R_IMUtoGYRO = R_ortho_global.
// With an accelerometer (M_accel), the kalibr model has no accelerometer rotation, so I is
// the accelerometer's orthogonalised frame: R_IMU_global = R_ortho_global of M_accel,
// Ta = M_accel * R_IMU_global^T, and the gyro is split from M_gyro * R_IMU_global^T.
// R_IMU_global is written as the extra key imualign_R_IMU_global (estimators ignore it);
// it is what the extrinsics must account for when I is not the platform frame.
// Tg (g-sensitivity, rad/s per m/s^2) = K_ga R_IMU_global^T from the calibration's
// gyro_g_sensitivity, zero without one. The file starts "%YAML 1.0" and "---", which both
// OpenCV's FileStorage (OpenVINS) and PyYAML read.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "imualign/core/estimate.hpp"
#include "imualign/io/kalibr_imu.hpp"

namespace imualign::io {

struct ImuIntrinsics {
  Eigen::Matrix3d Tw = Eigen::Matrix3d::Identity();           // gyro scale / non-orthogonality, dimensionless
  Eigen::Matrix3d R_IMUtoGYRO = Eigen::Matrix3d::Identity();  // rotation IMU frame -> gyro frame
  Eigen::Matrix3d Ta = Eigen::Matrix3d::Identity();           // accelerometer, dimensionless
  Eigen::Matrix3d R_IMUtoACC = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d Tg = Eigen::Matrix3d::Zero();               // rad/s per m/s^2
  Eigen::Matrix3d R_IMU_global = Eigen::Matrix3d::Identity(); // imualign: IMU frame from our global frame
};

// The noise and stream fields of the same imu0 block (Kalibr imu.yaml keys); empty ones are
// left out of the file.
struct ImuChainFields {
  std::optional<double> gyroscope_noise_density_rad_s_rthz;      // = ARW in rad/sqrt(s)
  std::optional<double> gyroscope_random_walk_rad_s2_rthz;       // = RRW in rad/s/sqrt(s)
  std::optional<double> accelerometer_noise_density_m_s2_rthz;   // = VRW in m/s/sqrt(s)
  std::optional<double> accelerometer_random_walk_m_s3_rthz;
  double update_rate_hz = 0.0;  // 0: left out
  std::string rostopic = "/imu0";
};

// Exact split of the sensitivity matrices (GeometryError for a singular or left-handed M).
ImuIntrinsics intrinsics_from_models(const Eigen::Matrix3d& M_gyro, const std::optional<Eigen::Matrix3d>& M_accel = {});
// Back to our global frame: M_gyro = Tw R_IMUtoGYRO R_IMU_global, M_accel = Ta R_IMUtoACC R_IMU_global.
Eigen::Matrix3d gyro_M_from_intrinsics(const ImuIntrinsics& in);
Eigen::Matrix3d accel_M_from_intrinsics(const ImuIntrinsics& in);

// From an IMU calibration: its gyro and accelerometer M (identity for a sensor it lacks),
// Tg from its g-sensitivity.
ImuIntrinsics intrinsics_from_calibration(const ImuCalibration& cal);

// The OpenVINS kalibr_imu_chain.yaml of `cal`. Refuses (std::invalid_argument) unless
// `noise` holds all four densities, each > 0: OpenVINS reports "unable to parse all
// parameters" without them. Comment lines say which sensor the file does not calibrate.
std::string openvins_imu_chain_yaml(const ImuCalibration& cal, const KalibrImu& noise, const std::string& comment = "");

// The YAML text (%YAML 1.0 and ---, one imu0 block, matrices as rows, units in comments).
std::string imu_chain_yaml(const ImuIntrinsics& in, const ImuChainFields& fields, const std::string& comment = "");

struct ImuChainFile {
  ImuIntrinsics intrinsics;
  ImuChainFields fields;
};
// Reads the imu0 block back (the subset of YAML these files use: "key: value" and matrices
// as "- [a, b, c]" rows). Throws InputError with file, line and column.
ImuChainFile parse_imu_chain_yaml(const std::string& text, const std::string& file);
ImuChainFile read_imu_chain_yaml(const std::string& path);

}  // namespace imualign::io
