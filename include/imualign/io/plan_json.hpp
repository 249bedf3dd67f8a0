#pragma once
// The result file of `imualign plan --json` ("imualign-plan", version 1; docs/formats.md):
// its one writer and its one reader. The struct holds SI (rad, rad/s, s); the file deg,
// deg/s, deg/h and s, named in the keys. design::plan_file (design/planner.hpp) fills it.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "imualign/core/schedule.hpp"
#include "imualign/io/json.hpp"

namespace imualign::io {

// Named angles, rad, in the planner's order (design::angle_names()); key name + "_deg".
using PlanAngles = std::vector<std::pair<std::string, double>>;

struct PlanFileVerify {
  int runs = 0;  // simulated sessions, seeds 1..runs
  Eigen::Matrix3d observed_sigma_M = Eigen::Matrix3d::Zero();
  PlanAngles observed_sigma_rad;
  std::string worst_angle;
  double worst_ratio_observed_predicted = 1.0;
};

struct PlanFile {
  // inputs
  double table_rate_rad_s = 0.0;
  double alignment_target_rad = 0.0;
  double noise_margin = 0.0;
  std::string noise_source;  // "terms" or the Allan CSV's name
  std::string method;        // calibration method name
  // results
  double required_noise_rad_s = 0.0;
  double averaging_time_s = 0.0;
  double dwell_s = 0.0;
  double allan_deviation_at_dwell_rad_s = 0.0;
  double total_test_time_s = 0.0;
  sim::RateTableSchedule schedule;  // "steps" is its number of steps
  Eigen::Matrix3d predicted_sigma_M = Eigen::Matrix3d::Zero();
  Eigen::Vector3d predicted_sigma_bias_rad_s = Eigen::Vector3d::Zero();
  PlanAngles predicted_sigma_rad;
  std::optional<PlanFileVerify> verify;
  std::vector<std::string> notes;
};

Json plan_file_to_json(const PlanFile& plan);
// Format and version checked; unknown and missing keys, non-finite numbers, a step count
// that is not the schedule's, required_noise_dps and _deg_h that disagree are refused.
PlanFile plan_file_from_json(const Json& j, const std::string& file);
PlanFile read_plan_json(const std::string& path);

}  // namespace imualign::io
