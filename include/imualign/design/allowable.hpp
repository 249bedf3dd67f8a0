#pragma once
// Largest misalignment a maneuver tolerates (docs/math.md section 2): given a maneuver and a limit
// on the error of each axis, the largest value of each misalignment term that keeps every
// axis within its limit, solved exactly from (E8-E13) with each gyro axis a unit vector.
//
// For gyro i with motion m (rates or fixed-axis angles) and limit e_i, a term of angle phi
// produces at worst  A (1 - cos phi) + B sin phi  with A = |m_i|; the bound solves it = e_i:
//   cross-axis phi_ij alone (cos Psi_i = cos phi_ij):   B = |m_j|
//   on-axis Psi_i alone (the cosine / scale effect):     B = 0, so Psi_i = acos(1 - e_i / |m_i|)
//   total tilt of gyro i in the worst direction:         B = hypot(m_j, m_k)
// Worked case 2: theta_Z = 30 deg, limit 1 deg -> phi_YZ <= asin(1/30), Psi_Z <= acos(29/30).
// Combined: phi_ij and phi_ik of every row at the same bound phi at once, signs that add up:
//   A (1 - sqrt(1 - 2 sin^2 phi)) + (|m_j| + |m_k|) sin phi = e_i.
// A term that cannot reach the limit at any angle (up to 90 deg, 45 deg combined) has the
// bound +infinity.
#include <Eigen/Core>

#include "imualign/design/impact.hpp"

namespace imualign::design {

struct Allowable {
  Eigen::Matrix3d cross_axis_rad = Eigen::Matrix3d::Zero();  // (i, j), i != j: largest |phi_ij| alone; diagonal 0
  Eigen::Vector3d on_axis_rad = Eigen::Vector3d::Zero();     // largest Psi_i from the cosine term alone
  Eigen::Vector3d any_direction_rad = Eigen::Vector3d::Zero();  // largest tilt of gyro i, worst direction
  Eigen::Vector3d combined_rad = Eigen::Vector3d::Zero();    // per gyro: common bound on its two cross terms
  double combined_all_rad = 0.0;                             // smallest of combined_rad: every term of M at once
};

// error_limit: per axis, in the maneuver's unit (rad/s or rad), > 0; +infinity leaves an
// axis unconstrained. Throws std::invalid_argument on a maneuver without motion or a bad limit.
Allowable allowable_misalignment(const Maneuver& maneuver, const Eigen::Vector3d& error_limit);

// The largest phi in [0, pi/2] with A (1 - cos phi) + B sin phi <= e (A, B >= 0, e > 0), or
// +infinity when A + B <= e. Closed form, then Newton steps on the cancellation-free form.
double largest_angle_within(double A, double B, double e);

// The result in the allowable file's struct (io/maneuver_json.hpp, "imualign-allowable"),
// with the limits it was computed for (the maneuver's SI unit, +inf = no limit) and its notes.
io::AllowableFile allowable_file(const Allowable& allowable, const Maneuver& maneuver, const Eigen::Vector3d& error_limit);

}  // namespace imualign::design
