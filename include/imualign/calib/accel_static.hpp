#pragma once
// Accelerometer calibration from static poses, gravity as the reference (docs/math.md section 5):
//
//  - Ferraris six-position closed form with the three-rotation gyro part (docs/math.md E59-E60;
//    Ferraris et al., Sensors and Materials 7(5), 1995), in imucal's exact conventions so
//    that it reproduces imucal's numbers: inputs in any consistent raw unit, gravity
//    9.81 and rotation angle -360 deg by default.
//  - Many-pose least squares on the gravity norm (Tedaldi, Pretto, Menegatti, ICRA 2014,
//    eq. 8-10; imu_tk's parametrisation): the calibrated specific force is
//        f = T K (a - b),  T = [1 -a_yz a_zy; 0 1 -a_zx; 0 0 1],  K = diag(s)
//    and sum_k ((g - |f(a_k)|) / sigma_k)^2 is minimised over the 9 parameters with
//    Ceres, one residual per pose mean, sigma_k from the pose's own sample covariance.
//    The lower-left zeros of T fix the sensor frame to the accelerometer triad (x along
//    the x axis, y in the x-y plane): gravity magnitude alone cannot see a rotation.
//    Initial values come from the data: an axis-aligned ellipsoid fitted linearly to
//    the pose means gives b and s (T = I).
// Both report the project's model a = M_a f + b_a (M_a = (T K)^-1) with a covariance of
// (M_a row-major, b_a) and the decomposition through propagate_uncertainty.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "imualign/calib/rate_table.hpp"
#include "imualign/calib/static_detection.hpp"
#include "imualign/core/residual_check.hpp"
#include "imualign/core/scale_check.hpp"

namespace imualign::calib {

// ---- Ferraris (imucal-compatible) -------------------------------------------------

struct FerrarisRegions {
  // Samples of each region in raw units (rows as read). Static order: x_p, x_a, y_p, y_a,
  // z_p, z_a ("_p": that axis reads +1 g). Rotations: x_rot, y_rot, z_rot.
  std::array<std::vector<Eigen::Vector3d>, 6> accel_static, gyro_static;
  std::array<std::vector<Eigen::Vector3d>, 3> accel_rotation, gyro_rotation;
};
inline constexpr std::array<const char*, 9> kFerrarisParts = {"x_p", "x_a", "y_p", "y_a", "z_p",
                                                              "z_a", "x_rot", "y_rot", "z_rot"};

// Groups labelled rows into the nine regions; throws InputError naming a missing region.
FerrarisRegions ferraris_regions(const std::vector<std::string>& part, const std::vector<Eigen::Vector3d>& accel,
                                 const std::vector<Eigen::Vector3d>& gyro, const std::string& file);

struct FerrarisOptions {
  double gravity = 9.81;             // in the unit the calibrated accelerometer should read (imucal: m/s^2)
  double rotation_angle = -360.0;    // per rotation, in the calibrated gyro's unit x s (imucal: deg, clockwise)
  double sample_rate_hz = 0.0;       // required
};

// Uncertainty (first order, white sample noise): every output is a function of 54 sample
// statistics, the 6 static means of accelerometer and gyro (U_p, U_n, V_p, V_n; b_g is
// their count-weighted mean, which is the pooled mean) and the 3 rotations' accelerometer
// and gyro sums (W_j = (S_g,j - K_ga A_a (S_a,j - N_j b_a) - N_j b_g) / fs, A_a = R_a^-1 K_a^-1,
// which is the per-sample correction of docs/math.md E59-E60 summed). Their covariance: a static mean's
// 6x6 accelerometer-gyro sample covariance / n_j; a rotation sum's N_j times the pooled
// within-hold 6x6 sample covariance (the noise while turning is taken from the rests). The
// result's covariance is J S J^T with J by central differences. Not included: bias drift
// between the holds and the rotations, the rotation angle's own error, Earth rate.
struct FerrarisResult {
  // imucal's fields (docs/math.md E59-E60), raw units per calibrated unit.
  Eigen::Matrix3d K_a = Eigen::Matrix3d::Identity(), R_a = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b_a = Eigen::Vector3d::Zero();
  Eigen::Matrix3d K_g = Eigen::Matrix3d::Identity(), R_g = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d K_ga = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b_g = Eigen::Vector3d::Zero();
  // Covariance of (diag K_g, R_g row-major, K_ga row-major, b_g, diag K_a, R_a row-major,
  // b_a): 3 + 9 + 9 + 3 + 3 + 9 + 3 = 39 entries; the gyro part first. 1-sigma of each:
  Eigen::MatrixXd covariance;
  Eigen::Vector3d sigma_k_g = Eigen::Vector3d::Zero(), sigma_b_g = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sigma_R_g = Eigen::Matrix3d::Zero(), sigma_K_ga = Eigen::Matrix3d::Zero();
  Eigen::Vector3d sigma_k_a = Eigen::Vector3d::Zero(), sigma_b_a = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sigma_R_a = Eigen::Matrix3d::Zero();
  std::vector<std::string> notes;
  // Applied as imucal does: a_cal = R_a^-1 K_a^-1 (a - b_a); w_cal = R_g^-1 K_g^-1 (w - K_ga a_cal - b_g).
  Eigen::Vector3d calibrate_accel(const Eigen::Vector3d& raw) const;
  Eigen::Vector3d calibrate_gyro(const Eigen::Vector3d& raw, const Eigen::Vector3d& accel_calibrated) const;
};

// Throws GeometryError when U_d or W is singular (a pose or rotation recorded twice).
FerrarisResult ferraris_calibration(const FerrarisRegions& regions, const FerrarisOptions& options);

// The Ferraris result as the project's IMU calibration (frame "fixture": the six poses'
// axes): accelerometer M = K_a R_a, b = b_a; gyro M = K_g R_g, b = b_g (deg/s -> rad/s);
// g-sensitivity K_ga (deg/s -> rad/s per m/s^2); covariances J C J^T from the 39x39
// covariance (J by central differences). gyro_unit_rad_s: rad/s per calibrated gyro
// unit (pi/180 for imucal's rotation angle in deg; 1 for an angle in rad); gravity must
// have been given in m/s^2. The raw inputs are taken as m/s^2 and that gyro unit: apply
// the file to a log whose columns hold the same raw numbers under _m_s2 and _dps (_rad_s).
ImuCalibration ferraris_imu_calibration(const FerrarisResult& r, double gyro_unit_rad_s = 0.017453292519943295);

// imu_tk's T K from (a_yz, a_zy, a_zx, s_x, s_y, s_z): T = [1 -a_yz a_zy; 0 1 -a_zx; 0 0 1].
template <typename T>
Eigen::Matrix<T, 3, 3> accel_tk_matrix(const T* p) {
  Eigen::Matrix<T, 3, 3> m;
  m << p[3], -p[0] * p[4], p[1] * p[5], T(0), p[4], -p[2] * p[5], T(0), T(0), p[5];  // T * diag(s)
  return m;
}

// ---- Accelerometer estimate common to both static methods -------------------------

enum class AccelMethod { kSixPosition, kLeastSquares };
const char* accel_method_name(AccelMethod m);              // "six-position", "least-squares"
AccelMethod parse_accel_method(const std::string& name);   // throws std::invalid_argument

struct PoseResidual {
  std::string label;
  double t_begin_s = 0.0, t_end_s = 0.0;
  double residual_m_s2 = 0.0;  // |f_k| - g
  double sigma_m_s2 = 0.0;     // predicted 1-sigma of |f_k| from the pose's noise
};

struct AccelCalibration {
  AccelMethod method = AccelMethod::kLeastSquares;
  // a = M f + b (M dimensionless, bias in m/s^2), A = M^-1 (f = A (a - b)), covariance of
  // (M row-major, b), sigmas, decomposition of M. check: least squares, chi2 of the
  // gravity-norm residuals against each pose's own noise (not the inflated weights), dof
  // = poses - 9; six-position: untested (an exact fit). condition_number: least squares,
  // of the column-normalised weighted Jacobian.
  TriadEstimate estimate;
  // imu_tk form of the same calibration (f = T K (a - b)); T has zeros below the
  // diagonal for least squares, and is general for six-position.
  Eigen::Matrix3d T = Eigen::Matrix3d::Identity();
  Eigen::Vector3d K = Eigen::Vector3d::Ones();
  std::vector<PoseResidual> residuals;
  double chi2 = 0.0;  // least squares, with the fitting weights (noise plus any extra scatter: then = dof)
  int dof = 0;
  double rms_norm_error_m_s2 = 0.0;  // rms of |f_k| - g over the poses
  // Least squares: the 9 parameters (a_yz, a_zy, a_zx, s_x, s_y, s_z, b_x, b_y, b_z) and
  // the 1-sigma of each pose's |f| used as its weight (noise plus any extra scatter).
  Eigen::Matrix<double, 9, 1> parameters = Eigen::Matrix<double, 9, 1>::Zero();
  std::vector<double> pose_sigma_m_s2;
  Eigen::Vector3d calibrate(const Eigen::Vector3d& a_m_s2) const { return estimate.A * (a_m_s2 - estimate.bias_si); }
};

struct AccelStaticOptions {
  AccelMethod method = AccelMethod::kLeastSquares;
  double gravity_m_s2 = 9.80665;  // local gravity: give your site's value (it sets the scale)
  int min_poses = 9;              // least squares: 9 parameters need at least 9 poses (12-20 recommended)
  double max_condition = 1e4;     // of the column-normalised weighted Jacobian
  double suspect_p_value = kDefaultSuspectPValue;  // residual check threshold (core/residual_check.hpp)
  // Unmodelled error accepted by the residual check: added in quadrature to each pose's
  // noise (1 sigma of |f|). 0: the check is against the noise alone.
  double model_error_m_s2 = 0.0;
  // Scale factors near 1, checked by calibrate_accel_log (core/scale_check.hpp): a second
  // line of defence behind the log reader's gravity check.
  ScaleCheckOptions scale_check;
};

// Six-position (poses labelled x_p, x_a, y_p, y_a, z_p, z_a: the Ferraris accelerometer
// part with the given gravity; other labels ignored) or many-pose least squares (all
// poses). Throws GeometryError for too few poses or poses that do not determine the
// parameters, naming what to record again.
// Sets the model, imu_tk form, covariance and decomposition of r from the 9 least-squares
// parameters and their covariance (used again by the joint field refinement).
void set_accel_parameters(AccelCalibration& r, const Eigen::Matrix<double, 9, 1>& parameters,
                          const Eigen::Matrix<double, 9, 9>& covariance, const std::vector<double>& pose_sigma_m_s2);

// Recomputes A_a, the decomposition and sigmas from M_a and the covariance, and the pose
// residuals and rms.
void update_accel_residuals(AccelCalibration& r, const std::vector<StaticInterval>& poses, double gravity_m_s2);

// Least squares: the residual check of r (see AccelCalibration::check) from its pose
// residuals; six-position: untested. Adds a note when suspect (replacing an earlier one).
void update_accel_check(AccelCalibration& r, double suspect_p_value, double model_error_m_s2);

AccelCalibration calibrate_accel_static(const std::vector<StaticInterval>& poses, const AccelStaticOptions& options = {});

// The path `imualign calibrate-accel --log` takes: detect the static poses of an IMU log
// (static_detection.hpp, default options), check them (saturation, motion), calibrate.
struct AccelStaticSession {
  StaticDetection statics;
  AccelCalibration result;
};
AccelStaticSession calibrate_accel_log(const io::ImuLog& log, const AccelStaticOptions& options = {});

}  // namespace imualign::calib
