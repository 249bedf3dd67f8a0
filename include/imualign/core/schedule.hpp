#pragma once
// A rate-table schedule: steps of constant rate about fixed axes, joined by constant-
// acceleration ramps through rest. Time line of one step:
//   rest_s | ramp up | settle_s | dwell_s (the measurement window) | ramp down | ... | rest_s
// Axes are unit vectors in the global (platform) frame: the frame the IMU is mounted in,
// which the table carries. See docs/formats.md for the JSON form. Plain data in core: the
// simulator (sim) runs it, the schedule file (io) persists it, the calibration (calib)
// reads its reference rates; sim/schedule.hpp keeps the old sim:: names.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace imualign {

struct ScheduleStep {
  Eigen::Vector3d axis_global = Eigen::Vector3d::UnitX();  // unit rotation axis, global frame
  double rate_rad_s = 0.0;                                 // signed rate about the axis
  double dwell_s = 10.0;                                   // length of the measurement window
  std::string label;                                       // e.g. "+x 100 dps"; for messages
};

// Where the table stands, for Earth rate (docs/math.md E45). The platform attitude at t = 0
// is R_enu_global_initial (global axes expressed in East-North-Up); it then follows the
// table's motion. With enabled = false the Earth rate is left out.
struct EarthRateModel {
  bool enabled = false;
  double latitude_rad = 0.0;
  Eigen::Matrix3d R_enu_global_initial = Eigen::Matrix3d::Identity();
};

struct RateTableSchedule {
  std::vector<ScheduleStep> steps;
  double accel_rad_s2 = 1.7453292519943295;  // 100 deg/s^2 ramps
  double settle_s = 1.0;                     // constant rate before each window (transients)
  double rest_s = 1.0;                       // at rest before, between and after the steps
  EarthRateModel earth;
};

enum class PhaseKind { kRest, kRamp, kSettle, kDwell };

// A piece of the time line in which the axis is fixed and the rate varies linearly.
struct Phase {
  double t_begin_s = 0.0;
  double t_end_s = 0.0;
  Eigen::Vector3d axis_global = Eigen::Vector3d::UnitX();
  double rate_begin_rad_s = 0.0;
  double rate_end_rad_s = 0.0;
  PhaseKind kind = PhaseKind::kRest;
  int step = -1;  // index of the schedule step, -1 for rest
};

struct DwellWindow {
  double t_begin_s = 0.0;
  double t_end_s = 0.0;
  int step = 0;
};

// Validates the schedule (unit axes, positive dwell, positive acceleration, ...) and
// throws std::invalid_argument naming the step and field.
void validate(const RateTableSchedule& schedule);

std::vector<Phase> build_timeline(const RateTableSchedule& schedule);
std::vector<DwellWindow> dwell_windows(const RateTableSchedule& schedule);
double duration_s(const RateTableSchedule& schedule);

// Parses "+x", "-y", "z" or "x" into a unit vector; returns false if it is none of them.
bool parse_axis_name(const std::string& name, Eigen::Vector3d& axis);
// "+x" for a unit axis vector, or "(0.577, 0.577, 0.577)" for a general one.
std::string axis_name(const Eigen::Vector3d& axis);

}  // namespace imualign

// The old names (the schedule lived in sim until issue 11): io and calib code that says
// sim::RateTableSchedule keeps compiling without including sim.
namespace imualign::sim {

using imualign::DwellWindow;
using imualign::EarthRateModel;
using imualign::Phase;
using imualign::PhaseKind;
using imualign::RateTableSchedule;
using imualign::ScheduleStep;
using imualign::axis_name;
using imualign::build_timeline;
using imualign::duration_s;
using imualign::dwell_windows;
using imualign::parse_axis_name;
using imualign::validate;

}  // namespace imualign::sim
