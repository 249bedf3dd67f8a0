#pragma once
// Gyro triad model, docs/math.md (E14, E15):
//   measured G = M * omega_global + b        (M: sensitivity, b: bias, both in SI)
//   corrected omega_global = A * (G - b),    A = M^-1 (the alignment / correction matrix)
#include <Eigen/Core>

namespace imualign {

struct TriadModel {
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();  // sensor output per unit global rate (dimensionless)
  Eigen::Vector3d b_rad_s = Eigen::Vector3d::Zero();   // bias in the sensor frame, rad/s

  // Sensor output for a true rate (E14 plus bias).
  Eigen::Vector3d measure(const Eigen::Vector3d& omega_global_rad_s) const {
    return M * omega_global_rad_s + b_rad_s;
  }
};

// A correction ready to apply to a stream: precomputed A = M^-1.
struct Correction {
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b_rad_s = Eigen::Vector3d::Zero();

  // (E15) omega_global = A (G - b). Works for any unit as long as G and b share it.
  Eigen::Vector3d correct(const Eigen::Vector3d& measured) const { return A * (measured - b_rad_s); }
};

// Inverts M; throws GeometryError if M is singular or so ill-conditioned (condition
// number above max_condition) that A would amplify noise without bound.
Correction make_correction(const TriadModel& model, double max_condition = 1e8);

// 2-norm condition number of a 3x3 matrix (ratio of extreme singular values; inf if singular).
double condition_number(const Eigen::Matrix3d& m);

}  // namespace imualign
