#pragma once
// The result files of `imualign impact --json` ("imualign-impact", version 1) and
// `imualign allowable --json` ("imualign-allowable", version 1), docs/formats.md: one writer
// and one reader each. The structs hold SI (rad, rad/s); the files deg or deg/s by the
// maneuver's kind, named in the keys (`error_dps`, `error_deg`). An angle bound that no
// misalignment reaches is +infinity in the struct and null in the file.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "imualign/io/json.hpp"

namespace imualign::io {

struct ImpactFile {
  std::string misalignment_source;  // the flag or file the misalignment came from
  bool angle = false;               // maneuver kind: angle (rad) or rate (rad/s)
  Eigen::Vector3d motion_global = Eigen::Vector3d::Zero();
  bool worst_over_direction = false;  // per-gyro angles only: the worst tilt direction
  Eigen::Vector3d reported = Eigen::Vector3d::Zero();
  Eigen::Vector3d error = Eigen::Vector3d::Zero();
  Eigen::Vector3d on_axis_error = Eigen::Vector3d::Zero();
  Eigen::Matrix3d cross_axis_error = Eigen::Matrix3d::Zero();
  Eigen::Vector3d cross_axis_total = Eigen::Vector3d::Zero();
  std::string note;  // empty: none
};

Json impact_file_to_json(const ImpactFile& impact);
ImpactFile impact_file_from_json(const Json& j, const std::string& file);
ImpactFile read_impact_json(const std::string& path);

struct AllowableFile {
  bool angle = false;
  Eigen::Vector3d motion_global = Eigen::Vector3d::Zero();
  Eigen::Vector3d error_limit = Eigen::Vector3d::Zero();  // per axis, maneuver's SI unit; +inf: no limit
  Eigen::Matrix3d cross_axis_rad = Eigen::Matrix3d::Zero();  // (i, k), i != k: phi_ik; diagonal unused
  Eigen::Vector3d on_axis_rad = Eigen::Vector3d::Zero();     // Psi_i
  Eigen::Vector3d any_direction_rad = Eigen::Vector3d::Zero();
  Eigen::Vector3d combined_rad = Eigen::Vector3d::Zero();
  double combined_all_rad = 0.0;
  std::vector<std::string> notes;
};

Json allowable_file_to_json(const AllowableFile& allowable);
AllowableFile allowable_file_from_json(const Json& j, const std::string& file);
AllowableFile read_allowable_json(const std::string& path);

}  // namespace imualign::io
