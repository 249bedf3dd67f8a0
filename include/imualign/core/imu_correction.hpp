#pragma once
// The correction arithmetic of an IMU calibration (docs/firmware.md), the one definition
// `apply`, Python and the firmware header (include/imualign/runtime/correct.hpp) share:
//
//   a_c = A_a (a - b_a);   w_c = A_g (w - b_g - K_ga a_c)
//
// Every matrix-vector product is summed in column order,
//   r = A.col(0) v0 + A.col(1) v1 + A.col(2) v2,  i.e. r_i = (A_i0 v0 + A_i1 v1) + A_i2 v2,
// and w - b_g - K_ga a_c is (w - b_g) - (K_ga a_c). Eigen's own `A * v` does not promise an
// order: with SSE2 (packets of two doubles) it sums row 2 as A_20 v0 + (A_21 v1 + A_22 v2)
// and rows 0-1 in column order (measured: 1 in 3 results of row 2 differ in the last
// bit), and AVX changes it again. Written out like this the result is the same on every
// build without fused multiply-add, and equal bit for bit to the firmware header's.
#include <Eigen/Core>
#include <optional>

#include "imualign/core/estimate.hpp"

namespace imualign {

// r = A.col(0) v0 + A.col(1) v1 + A.col(2) v2.
inline Eigen::Vector3d column_order_product(const Eigen::Matrix3d& A, const Eigen::Vector3d& v) {
  Eigen::Vector3d r;
  for (int i = 0; i < 3; ++i) r(i) = A(i, 0) * v(0) + A(i, 1) * v(1) + A(i, 2) * v(2);
  return r;
}

// a_c = A_a (a - b_a); the sample unchanged without an accelerometer estimate.
inline Eigen::Vector3d correct_accel_sample(const ImuCalibration& cal, const Eigen::Vector3d& a_m_s2) {
  if (!cal.accel) return a_m_s2;
  return column_order_product(cal.accel->A, a_m_s2 - cal.accel->bias_si);
}

// w_c = A_g ((w - b_g) - K_ga a_c), SI (rad/s, m/s^2); the sample unchanged without a gyro
// estimate. a_c: the corrected specific force (the raw one when there is no accelerometer).
inline Eigen::Vector3d correct_gyro_sample(const ImuCalibration& cal, const Eigen::Vector3d& w_rad_s,
                                           const Eigen::Vector3d& a_c_m_s2) {
  if (!cal.gyro) return w_rad_s;
  Eigen::Vector3d d = w_rad_s - cal.gyro->bias_si;
  if (cal.gyro_g_sensitivity) d -= column_order_product(cal.gyro_g_sensitivity->K_ga_rad_s_per_m_s2, a_c_m_s2);
  return column_order_product(cal.gyro->A, d);
}

}  // namespace imualign
