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
};

struct StaticDetection {
  std::vector<StaticInterval> intervals;
  double reference_var_norm = 0.0;  // (m/s^2)^2
  double threshold_multiplier = 0.0;
  double threshold_var_norm = 0.0;
  std::vector<std::string> notes;
};

// Windowed accelerometer variance norm per sample (NaN within half a window of the ends).
std::vector<double> accel_variance_norm(const io::ImuLog& log, std::size_t window_samples);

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
};

MotionSegmentation segment_motion(const io::ImuLog& log, const MotionSegmentationOptions& options = {});

}  // namespace imualign::calib
