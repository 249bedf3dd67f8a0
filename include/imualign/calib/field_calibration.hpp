#pragma once
// Field calibration with no equipment (Tedaldi, Pretto and Menegatti, "A robust and easy
// to implement method for IMU calibration without external equipments", ICRA 2014;
// docs/math.md section 5). The user rests the IMU in many orientations and turns it by hand
// between them. Then:
//  1. static intervals are detected (static_detection.hpp); the threshold multiplier is
//     searched over imu_tk's range 2..10 and the one whose poses fit the gravity norm best
//     (lowest rms of |f| - g) is kept;
//  2. the accelerometer is calibrated on the static poses (accel_static.hpp, least
//     squares: f = T_a K_a (a - b_a), T_a upper triangular, which defines the body frame);
//  3. the gyro is calibrated by integrating it from the end of each pose to the start of
//     the next and asking that it carries that pose's gravity direction onto the next
//     one's (Tedaldi et al. eq. 11-14):  r_k = R_k^T u_k - u_{k+1}, u = f / |f|, with
//     omega = T_g K_g (G - b_g), T_g = [1 -g_yz g_zy; g_xz 1 -g_zx; -g_xy g_yx 1]
//     (imu_tk's general misalignment, 6 angles), K_g = diag(s_g). R_k is the product of
//     exp(omega dt) over the samples (midpoint rate per step).
//     Solved with Ceres (automatic derivatives). The gyro bias is the mean over all
//     static intervals (or a parameter when estimate_gyro_bias is set).
//  4. (joint_refinement) both sets of parameters are refined together, each residual
//     weighted by its stage's sigma; this departs from Tedaldi et al.'s two stages.
// Initial values come from the data: the accelerometer from an ellipsoid fit, the gyro
// scale from the ratio of observed to integrated tilt angles over all moves, misalignment
// zero. The covariance of the gyro parameters is s^2 (J^T J)^-1 with s^2 from the
// residuals (the residual noise mixes gyro and accelerometer noise and is not known a
// priori).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "imualign/calib/accel_static.hpp"
#include "imualign/calib/static_detection.hpp"
#include "imualign/core/residual_check.hpp"
#include "imualign/core/scale_check.hpp"
#include "imualign/io/imu_log.hpp"

namespace imualign::calib {

struct FieldCalibrationOptions {
  StaticDetectionOptions statics;  // threshold_multiplier NaN: searched over 2..10
  AccelStaticOptions accel;        // gravity_m_s2 (give the local value), min_poses
  StaticCheckOptions checks;       // saturation and motion inside static intervals
  bool estimate_gyro_bias = false;
  // After the two stages, refine accelerometer and gyro parameters together (residuals
  // weighted by each stage's sigma): the gravity norm alone leaves the accelerometer's
  // non-orthogonality weakly determined, and the gravity directions between poses pin it.
  bool joint_refinement = true;
  double max_condition = 1e4;  // of the column-normalised Jacobian of the gyro stage
  double suspect_p_value = kDefaultSuspectPValue;  // gyro residual check threshold (the accelerometer's is in accel)
  // Unmodelled error accepted by the gyro residual check: 1 sigma per component of the
  // gravity-direction residual of a move (rad), added in quadrature. 0: noise alone.
  double model_error_rad = 0.0;
  // Scale factors of both triads near 1 (core/scale_check.hpp); accel.scale_check is not used here.
  ScaleCheckOptions scale_check;
};

struct GyroFieldCalibration {
  // G = M omega + b (omega in the accelerometer body frame, bias in rad/s), A = M^-1 =
  // T K, covariance of (M row-major, b), sigmas, decomposition. condition_number: of the
  // column-normalised Jacobian of the gyro stage. check: chi2 of the gravity-direction
  // residuals against the noise predicted before the fit: per move and per component
  // (u_k - u_k+1 has 2 degrees of freedom), the direction noise of both pose means
  // (accelerometer noise / g) plus the gyro's angle random walk and bias uncertainty over
  // the move; dof = 2 moves - parameters.
  TriadEstimate estimate;
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();    // imu_tk form
  Eigen::Vector3d K = Eigen::Vector3d::Ones();
  double initial_scale = 1.0;                         // the data-derived starting scale
  double residual_rms = 0.0;                          // rms of the gravity-direction residual components
  double residual_sigma = 0.0;                        // the same with dof correction (weight of the joint step)
  Eigen::Vector3d bias_var_rad2_s2 = Eigen::Vector3d::Zero();  // variance of the pooled static bias
  std::vector<double> parameters;                     // (yz, zy, zx, xz, xy, yx, sx, sy, sz[, bx, by, bz])
  int moves = 0;
};

// Quality on a log, for any calibration (ours or another tool's), over given intervals:
// rms over all static samples of |f| - g, and the angle between the gyro-propagated
// gravity direction of pose k and the measured one of pose k + 1.
struct FieldMetrics {
  double rms_norm_error_m_s2 = 0.0;
  std::vector<double> direction_error_rad;  // per move
  double rms_direction_error_rad = 0.0;
  double max_direction_error_rad = 0.0;
};

// accel: f = A_a (a - b_a); gyro: omega = A_g (G - b_g).
FieldMetrics evaluate_field_calibration(const io::ImuLog& log, const std::vector<StaticInterval>& intervals,
                                        const Eigen::Matrix3d& A_a, const Eigen::Vector3d& b_a_m_s2,
                                        const Eigen::Matrix3d& A_g, const Eigen::Vector3d& b_g_rad_s,
                                        double gravity_m_s2);

struct MultiplierTrial {
  double multiplier = 0.0;
  int intervals = 0;
  double rms_norm_error_m_s2 = 0.0;  // NaN when too few intervals or the fit failed
};

struct FieldCalibrationResult {
  StaticDetection statics;
  std::vector<MultiplierTrial> trials;
  AccelCalibration accel;
  GyroFieldCalibration gyro;
  FieldMetrics metrics;
  std::vector<std::string> notes;
};

// Throws GeometryError (too few poses, moves that do not determine the gyro) and
// InputError (saturation, motion in a static interval), saying what to record again.
FieldCalibrationResult field_calibrate(const io::ImuLog& log, const FieldCalibrationOptions& options = {});

// Gyro part alone, on given static intervals and accelerometer calibration.
GyroFieldCalibration calibrate_gyro_between_poses(const io::ImuLog& log, const std::vector<StaticInterval>& intervals,
                                                  const AccelCalibration& accel, const FieldCalibrationOptions& options);

}  // namespace imualign::calib
