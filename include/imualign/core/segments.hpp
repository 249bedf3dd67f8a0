#pragma once
// Static intervals and motion segments of an IMU log: the plain data that calib's
// detection produces and io's segment table persists (docs/architecture.md). The
// detection itself is in calib/static_detection.hpp, whose calib:: names alias these.
#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <string>

namespace imualign {

struct StaticInterval {
  std::size_t first = 0;  // sample index of the first sample
  std::size_t count = 0;
  double t_begin_s = 0.0;
  double t_end_s = 0.0;
  std::string label;      // e.g. "x_p" for a Ferraris pose; empty when detected
  Eigen::Vector3d mean_accel_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Matrix3d accel_cov_of_mean_m2_s4 = Eigen::Matrix3d::Zero();  // sample covariance / count
  Eigen::Vector3d accel_var_m2_s4 = Eigen::Vector3d::Zero();          // per-axis sample variance
  Eigen::Vector3d gyro_var_rad2_s2 = Eigen::Vector3d::Zero();
};

enum class SegmentKind { kStatic, kRotation, kConstantRate, kMotion };
const char* segment_kind_name(SegmentKind k);               // "static", "rotation", "constant-rate", "motion"
SegmentKind parse_segment_kind(const std::string& name);     // throws std::invalid_argument

struct MotionSegment {
  SegmentKind kind = SegmentKind::kMotion;
  std::string label;
  std::size_t first = 0, count = 0;
  double t_begin_s = 0.0, t_end_s = 0.0;
  Eigen::Vector3d mean_accel_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d mean_gyro_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_sensor = Eigen::Vector3d::Zero();  // unit rotation axis, sensor frame (rotations)
  double angle_rad = 0.0;                                 // |integral of (gyro - bias)| (rotations)
  // User-supplied reference (segment table): rotation axis in the reference frame and angle.
  Eigen::Vector3d reference_axis = Eigen::Vector3d::Zero();
  double reference_angle_rad = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace imualign

// The old names (these lived in calib until issue 11): io's segment table says
// calib::MotionSegment without including calib.
namespace imualign::calib {
using imualign::MotionSegment;
using imualign::parse_segment_kind;
using imualign::SegmentKind;
using imualign::segment_kind_name;
using imualign::StaticInterval;
}  // namespace imualign::calib
