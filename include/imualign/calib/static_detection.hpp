#pragma once
// Static intervals and motion segments of an IMU log (issue 5).
//
// Static detection follows Tedaldi, Pretto and Menegatti (ICRA 2014, sec. IV-A) as
// implemented by imu_tk: the norm of the per-axis accelerometer variance over a centred
// moving window is compared with a threshold = multiplier * reference, where the
// reference is the same variance norm of the IMU at rest. Samples below it are static;
// runs shorter than min_static_s are dropped. The reference comes from the data, never
// from a constant: the first init_static_s seconds when given (imu_tk's protocol starts
// with a rest), otherwise the median window variance over the whole log (valid when the
// IMU rests for more than half the log, as the multi-pose protocol has it; a note says so).
// The field calibration searches the multiplier over imu_tk's range 2..10 and keeps the
// one whose static poses fit the gravity norm best.
//
// The accelerometer alone misses turns about the vertical (gravity stays put in the sensor
// frame), so a window is static only when the gyro rests too (issue 13, docs/math.md E67):
// the windowed mean rate, less a bias estimate, must stay below
//   max(gyro_rate_sigma * sqrt(tr S_g / w), gyro_rate_floor_rad_s),
// with tr S_g the median windowed gyro variance (summed over the axes) of the
// accelerometer-quiet windows and w the window's sample count. The bias estimate is the
// mean rate of the densest cluster of accelerometer-quiet window means (rests share one
// bias; turns do not), so a constant-rate turn, whose gyro variance is as low as a rest's,
// is still caught by its rate. The floor (0.2 deg/s) keeps Earth rate (0.004 deg/s) and
// slow bias drift from splitting a long rest. Each static interval is then checked for
// rotation: its integrated angle |(mean_k - b) T_k|, with b robust to a turn hidden in an
// interval (the per-axis median of the interval means with 3 or more intervals, else the
// gyro test's bias estimate),
// against rotation_sigma times what angle random walk and the bias uncertainty give (scaled
// by the median excess scatter of 5 or more intervals, for real gyros' non-white noise), plus
// unmodelled_rate_rad_s * T_k (Earth rate differs between poses); beyond it, a warning.
//
// Motion segments are the stretches between static intervals, classified from the gyro
// (bias = mean over the static intervals): "rotation" when the rate vector keeps one axis
// (second singular value of the rate samples below sin(axis_tolerance) of the first),
// "constant-rate" when, in addition, the rate magnitude over its central half varies less
// than rate_tolerance, else "motion". The segment table (io/segment_table.hpp) lists
// them for the user to edit (labels, reference angles) and feed back.
#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "imualign/core/segments.hpp"
#include "imualign/io/imu_log.hpp"

namespace imualign::calib {

struct StaticDetectionOptions {
  double window_s = 0.5;        // moving variance window (imu_tk: 101 samples, 0.5 s at 200 Hz)
  double min_static_s = 1.0;    // shortest static interval kept (imu_tk: 100 samples)
  double init_static_s = std::numeric_limits<double>::quiet_NaN();  // rest at the start; NaN: median (see above)
  // Multiplier of the reference; NaN: the field calibration searches 2..10, detect_static_intervals uses 2.
  double threshold_multiplier = std::numeric_limits<double>::quiet_NaN();
  // Gyro test (E67). false: accelerometer only (imu_tk's detector; blind to turns about the vertical).
  bool use_gyro = true;
  double gyro_rate_sigma = 5.0;  // threshold in standard deviations of the windowed mean rate
  double gyro_rate_floor_rad_s = 0.0034906585039886592;  // 0.2 deg/s: the threshold never goes below it
  // Rotation check of each static interval (warnings, E67).
  double rotation_sigma = 5.0;                    // k in |theta_k| > k sigma_k + unmodelled * T_k
  double unmodelled_rate_rad_s = 1.4584230e-4;    // 2 x Earth rate (7.292115e-5 rad/s): poses see it differently
};

// The rotation check of one static interval (E67). It sees the net angle: a turn and its
// return inside one interval cancel (the gyro test, not this check, must find them).
struct StaticRotationCheck {
  double angle_rad = 0.0;        // |integral of (gyro - b)| over the interval
  double sigma_rad = 0.0;        // 1 sigma from ARW and the bias uncertainty
  double limit_rad = 0.0;        // rotation_sigma * sigma_rad + unmodelled_rate_rad_s * T
  bool rotates = false;          // angle_rad > limit_rad: a warning names it
};

struct StaticDetection {
  std::vector<StaticInterval> intervals;
  double reference_var_norm = 0.0;  // (m/s^2)^2
  double threshold_multiplier = 0.0;
  double threshold_var_norm = 0.0;
  // Gyro test (the bias estimate and threshold are made even when use_gyro is false).
  bool has_gyro_bias_estimate = false;  // false: no accelerometer-quiet window
  Eigen::Vector3d gyro_bias_estimate_rad_s = Eigen::Vector3d::Zero();  // the densest cluster of quiet window means
  double gyro_reference_var_trace_rad2_s2 = 0.0;  // median windowed gyro variance, summed over axes
  double gyro_rate_threshold_rad_s = 0.0;
  double gyro_rejected_s = 0.0;  // accelerometer-quiet time the gyro test called motion (turns about the vertical)
  std::vector<StaticRotationCheck> rotation;  // one per interval
  double rotation_noise_factor = 1.0;  // sigma scale: median excess scatter of the interval means (>= 1)
  std::vector<std::string> notes;
  std::vector<std::string> warnings;  // intervals that show rotation
};

// Windowed accelerometer variance norm per sample (NaN within half a window of the ends).
std::vector<double> accel_variance_norm(const io::ImuLog& log, std::size_t window_samples);

// The rotation check (E67) of each interval; fills d.rotation and d.warnings.
void check_static_rotation(const io::ImuLog& log, StaticDetection& d, const StaticDetectionOptions& options = {});

StaticDetection detect_static_intervals(const io::ImuLog& log, const StaticDetectionOptions& options = {});

// Means and (co)variances of samples [first, first + count).
StaticInterval summarize_interval(const io::ImuLog& log, std::size_t first, std::size_t count, std::string label = {});

// Bad input for a static interval, as InputError naming the log line and what to record
// again: an accelerometer sample at or beyond the full-scale range (accel_range_m_s2, or
// the log's range_g= metadata; unknown range: not checked), and motion (the interval's
// accelerometer or gyro variance norm more than motion_factor times the median over all
// intervals).
struct StaticCheckOptions {
  double accel_range_m_s2 = std::numeric_limits<double>::quiet_NaN();  // NaN: from the log
  double motion_factor = 100.0;  // variance ratio (10x in standard deviation; hand-held rests vary 5x)
};
void check_static_intervals(const io::ImuLog& log, const std::vector<StaticInterval>& intervals,
                            const StaticCheckOptions& options = {});

struct MotionSegmentationOptions {
  StaticDetectionOptions statics;
  double axis_tolerance_rad = 0.08726646259971647;  // 5 deg
  double rate_tolerance = 0.05;                     // relative spread of |rate| for constant-rate
  // A "static" interval whose mean gyro exceeds this is no rest (a log that never rests
  // fools the median noise reference: a steady turn has a steady accelerometer variance):
  // GeometryError. 20 deg/s is above the turn-on bias of MEMS gyros.
  double max_static_rate_rad_s = 0.3490658503988659;
};

struct MotionSegmentation {
  std::vector<MotionSegment> segments;   // in time order, static and moving alternating
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  StaticDetection statics;
  std::vector<std::string> notes;
  std::vector<std::string> warnings;  // from statics.warnings
};

MotionSegmentation segment_motion(const io::ImuLog& log, const MotionSegmentationOptions& options = {});

}  // namespace imualign::calib
