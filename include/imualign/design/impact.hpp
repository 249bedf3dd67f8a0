#pragma once
// Effect of a misalignment on what each gyro reports over a maneuver (docs/math.md section 2).
//
// A maneuver is either a constant angular rate omega_global (E8-E10) or a rotation about a
// fixed axis, given as the rotation vector theta_global = angle * unit axis (E11-E13). The
// reported value is M * motion and the error on axis i is (M * motion)_i - motion_i, exact
// for any misalignment (no small-angle shortcut). For angles this holds only while the
// rotation axis stays fixed in the global frame (rate table, gimbal axis); a motion about a
// changing axis does not integrate this way.
#include <Eigen/Core>
#include <string>

#include "imualign/io/budget_json.hpp"
#include "imualign/io/json.hpp"
#include "imualign/io/maneuver_json.hpp"

namespace imualign::design {

enum class ManeuverKind { kRate, kAngle };

struct Maneuver {
  ManeuverKind kind = ManeuverKind::kRate;
  Eigen::Vector3d omega_global_rad_s = Eigen::Vector3d::Zero();  // kRate
  Eigen::Vector3d theta_global_rad = Eigen::Vector3d::Zero();    // kAngle: fixed-axis rotation vector
  const Eigen::Vector3d& motion() const { return kind == ManeuverKind::kRate ? omega_global_rad_s : theta_global_rad; }
};

// Throws std::invalid_argument when the maneuver has no motion or a non-finite component.
void validate(const Maneuver& m);

struct Impact {
  Eigen::Vector3d reported = Eigen::Vector3d::Zero();  // M * motion (rad/s or rad, as the maneuver)
  Eigen::Vector3d error = Eigen::Vector3d::Zero();     // reported - motion
  Eigen::Vector3d on_axis_error = Eigen::Vector3d::Zero();        // (M_ii - 1) motion_i (E5-E7 with scale)
  Eigen::Matrix3d cross_axis_error = Eigen::Matrix3d::Zero();     // (i, j): M_ij motion_j, i != j
  Eigen::Vector3d cross_axis_total = Eigen::Vector3d::Zero();     // sum over j != i of row i
  bool worst_over_direction = false;  // true for impact_of_magnitudes
};

// Exact error of a sensitivity matrix M (rows: scale * unit axis) over a maneuver (E8-E13).
Impact evaluate_impact(const Eigen::Matrix3d& M, const Maneuver& maneuver);

// When only each gyro's misalignment angle Psi_i is known (a budget), not its direction:
// the largest error over all tilt directions, |m_i| (1 - cos Psi_i) + sin Psi_i |m_perp_i|
// (E8-E10 with the unit axis at angle Psi_i from e_i), with m_perp_i the motion about the
// other two axes. `reported` is what a gyro tilted in that worst direction reads: the
// on-axis part m_i (cos Psi_i - 1) always shrinks it (E5), and the cross-axis part pushes
// the same way, so |error_i| = |on_axis_error_i| + |cross_axis_total_i| and every field
// keeps its sign as for a matrix (error = reported - motion); cross_axis_error stays zero.
Impact evaluate_impact_of_magnitudes(const Eigen::Vector3d& misalignment_rad, const Maneuver& maneuver);

// Each gyro's misalignment from an `imualign budget` result (io::read_budget_json): figure is
// "worst_case", "rss", or a Monte Carlo percentile of the total such as "p99". Throws
// InputError naming the file and the figures it holds.
Eigen::Vector3d misalignment_from_budget(const io::BudgetFile& budget, const std::string& file, const std::string& figure);

// The result in the impact file's struct (io/maneuver_json.hpp, "imualign-impact"), with
// the misalignment's source (a flag or a file name) and, for angles, the fixed-axis note.
io::ImpactFile impact_file(const Impact& impact, const Maneuver& maneuver, const std::string& misalignment_source);

}  // namespace imualign::design
