#pragma once
// The true angular rate of the platform over a schedule, in the global frame:
//   omega_global(t) = rate(t) * (R_actual_commanded * axis) + R_enu_global(t)^T * omega_ie_enu
// with the platform attitude R_enu_global(t) integrated exactly (the axis is fixed within
// each phase and the rate linear, so each piece is one exact rotation). Earth rate in ENU
// is Omega_e * (0, cos lat, sin lat) (docs/math.md E45). The same code gives the simulator
// its truth and the calibration its reference rates (with R_actual_commanded = I).
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "imualign/sim/schedule.hpp"

namespace imualign::sim {

class TableMotion {
 public:
  // R_actual_commanded: table-axis misalignment (actual axis = R * commanded axis).
  explicit TableMotion(const RateTableSchedule& schedule,
                       const Eigen::Matrix3d& R_actual_commanded = Eigen::Matrix3d::Identity());

  // True rate at time t_s. Calls must come in non-decreasing t_s (the attitude is
  // integrated forward); throws std::invalid_argument otherwise.
  Eigen::Vector3d omega_global_rad_s(double t_s);

  // Commanded rate only (no Earth rate, no table misalignment); any order of calls.
  Eigen::Vector3d commanded_rad_s(double t_s) const;

  const Eigen::Matrix3d& R_enu_global() const { return R_enu_global_; }
  const std::vector<Phase>& timeline() const { return phases_; }

 private:
  void advance_to(double t_s);
  std::size_t phase_at(double t_s) const;
  std::vector<Phase> phases_;
  Eigen::Matrix3d R_actual_commanded_;
  EarthRateModel earth_;
  Eigen::Vector3d omega_ie_enu_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_enu_global_;
  double t_s_ = 0.0;
  std::size_t cursor_ = 0;
};

}  // namespace imualign::sim
