// Closed-form values of every decomposition term (issue 18): each M below is written out
// by hand from its geometry, and decompose() / compose() are checked against the values
// the geometry gives (not against each other). Conventions (decomposition.hpp, spec
// section 3): axis_to_axis = angle(u_i, u_j) - 90 deg for (xy, xz, yz); axis_to_frame_i =
// angle(u_i, e_i); phi_ij = asin(U_ij), Psi_i = acos(U_ii); M = diag(scale) L R_ortho_global.
#include <gtest/gtest.h>

#include <cmath>

#include "imualign/core/decomposition.hpp"

namespace imualign {
namespace {

constexpr double kTol = 1e-14;

// Rodrigues' formula written out: R = I + sin(t) [k]x + (1 - cos t) [k]x^2.
Eigen::Matrix3d rodrigues(const Eigen::Vector3d& axis_unit, double t) {
  Eigen::Matrix3d K;
  K << 0, -axis_unit.z(), axis_unit.y(), axis_unit.z(), 0, -axis_unit.x(), -axis_unit.y(), axis_unit.x(), 0;
  return Eigen::Matrix3d::Identity() + std::sin(t) * K + (1 - std::cos(t)) * K * K;
}

TEST(DecompositionClosedForm, XzAxisToAxisAlone) {
  // z tilted by a towards +x: angle(u_x, u_z) = 90 deg - a, so xz = -a; xy = yz = 0.
  const double a = 0.01;
  Eigen::Matrix3d M;
  M << 1, 0, 0, 0, 1, 0, std::sin(a), 0, std::cos(a);
  const auto d = decompose(M);
  EXPECT_NEAR(d.axis_to_axis_rad(0), 0.0, kTol);
  EXPECT_NEAR(d.axis_to_axis_rad(1), -a, kTol);
  EXPECT_NEAR(d.axis_to_axis_rad(2), 0.0, kTol);
  EXPECT_NEAR(d.axis_to_frame_rad(2), a, kTol);
  EXPECT_NEAR(d.phi_rad(2, 0), a, kTol);
  EXPECT_NEAR(d.phi_rad(2, 2), a, kTol);
  EXPECT_TRUE(d.R_ortho_global.isApprox(Eigen::Matrix3d::Identity(), kTol));
  // compose from the closed-form angles gives the hand-written matrix.
  EXPECT_TRUE(compose(Eigen::Vector3d::Ones(), Eigen::Vector3d(0, -a, 0), Eigen::Matrix3d::Identity()).isApprox(M, kTol));
}

TEST(DecompositionClosedForm, YzAxisToAxisAlone) {
  // z tilted by b towards +y: angle(u_y, u_z) = 90 deg - b, so yz = -b; xy = xz = 0.
  const double b = 0.02;
  Eigen::Matrix3d M;
  M << 1, 0, 0, 0, 1, 0, 0, std::sin(b), std::cos(b);
  const auto d = decompose(M);
  EXPECT_NEAR(d.axis_to_axis_rad(0), 0.0, kTol);
  EXPECT_NEAR(d.axis_to_axis_rad(1), 0.0, kTol);
  EXPECT_NEAR(d.axis_to_axis_rad(2), -b, kTol);
  EXPECT_NEAR(d.axis_to_frame_rad(2), b, kTol);
  EXPECT_NEAR(d.phi_rad(2, 1), b, kTol);
  EXPECT_TRUE(compose(Eigen::Vector3d::Ones(), Eigen::Vector3d(0, 0, -b), Eigen::Matrix3d::Identity()).isApprox(M, kTol));
}

TEST(DecompositionClosedForm, XyAxisToAxisWithScale) {
  // y tilted by c towards +x, rows scaled: scale = row norms, xy = -c.
  const double c = 0.003;
  const Eigen::Vector3d s(1.01, 0.98, 1.002);
  Eigen::Matrix3d U;
  U << 1, 0, 0, std::sin(c), std::cos(c), 0, 0, 0, 1;
  const Eigen::Matrix3d M = s.asDiagonal() * U;
  const auto d = decompose(M);
  EXPECT_NEAR(d.scale(0), 1.01, kTol);
  EXPECT_NEAR(d.scale(1), 0.98, kTol);
  EXPECT_NEAR(d.scale(2), 1.002, kTol);
  EXPECT_NEAR(d.axis_to_axis_rad(0), -c, kTol);
  EXPECT_NEAR(d.phi_rad(1, 0), c, kTol);
  EXPECT_NEAR(d.phi_rad(1, 1), c, kTol);
  EXPECT_NEAR(d.axis_to_frame_rad(0), 0.0, kTol);
  EXPECT_NEAR(d.axis_to_frame_rad(1), c, kTol);
  EXPECT_TRUE(compose(s, Eigen::Vector3d(-c, 0, 0), Eigen::Matrix3d::Identity()).isApprox(M, kTol));
}

TEST(DecompositionClosedForm, AllThreeAxisToAxis) {
  // u_x = e_x, u_y = (sin c, cos c, 0), u_z = (sin a, sin b, sqrt(1 - sin^2 a - sin^2 b)):
  // xz = -asin(sin a), yz = -asin(u_y . u_z) = -asin(sin c sin a + cos c sin b).
  const double a = 0.004, b = -0.007, c = 0.002;
  Eigen::Matrix3d M;
  M << 1, 0, 0, std::sin(c), std::cos(c), 0, std::sin(a), std::sin(b),
      std::sqrt(1 - std::sin(a) * std::sin(a) - std::sin(b) * std::sin(b));
  const auto d = decompose(M);
  EXPECT_NEAR(d.axis_to_axis_rad(0), -c, kTol);
  EXPECT_NEAR(d.axis_to_axis_rad(1), -a, kTol);
  EXPECT_NEAR(d.axis_to_axis_rad(2), -std::asin(std::sin(c) * std::sin(a) + std::cos(c) * std::sin(b)), kTol);
  EXPECT_NEAR(d.phi_rad(2, 0), a, kTol);
  EXPECT_NEAR(d.phi_rad(2, 1), b, kTol);
  EXPECT_NEAR(d.axis_to_frame_rad(2), std::acos(M(2, 2)), 1e-12);
  const Eigen::Vector3d angles(-c, -a, -std::asin(std::sin(c) * std::sin(a) + std::cos(c) * std::sin(b)));
  EXPECT_TRUE(compose(Eigen::Vector3d::Ones(), angles, Eigen::Matrix3d::Identity()).isApprox(M, 1e-13));
}

TEST(DecompositionClosedForm, RotationAndAxisToFrame) {
  // A rigid triad R (Rodrigues, written out): L = I, R_ortho_global = R, the rotation
  // vector is angle * axis, and axis_to_frame_i = acos(R_ii).
  const Eigen::Vector3d k = Eigen::Vector3d(1, 2, 2) / 3.0;
  const double t = 0.03;
  const Eigen::Matrix3d R = rodrigues(k, t);
  const auto d = decompose(R);
  EXPECT_TRUE(d.R_ortho_global.isApprox(R, kTol));
  EXPECT_NEAR(d.rotation_vector_rad(0), t / 3.0, kTol);
  EXPECT_NEAR(d.rotation_vector_rad(1), 2 * t / 3.0, kTol);
  EXPECT_NEAR(d.rotation_vector_rad(2), 2 * t / 3.0, kTol);
  for (int i = 0; i < 3; ++i) {
    // R_ii = cos t + (1 - cos t) k_i^2 (Rodrigues' diagonal).
    const double Rii = std::cos(t) + (1 - std::cos(t)) * k(i) * k(i);
    EXPECT_NEAR(d.axis_to_frame_rad(i), std::acos(Rii), 1e-10) << i;
    EXPECT_NEAR(d.axis_to_axis_rad(i), 0.0, 1e-14) << i;
  }
  // R_12 = -sin t k_3 + (1 - cos t) k_1 k_2: phi_xy = asin of it.
  EXPECT_NEAR(d.phi_rad(0, 1), std::asin(-std::sin(t) * k(2) + (1 - std::cos(t)) * k(0) * k(1)), kTol);
  EXPECT_TRUE(rotation_from_vector(t * k).isApprox(R, kTol));
}

TEST(DecompositionClosedForm, NonOrthogonalTimesRotation) {
  // M = diag(s) L R with L the hand-written lower-triangular factor of the previous test:
  // the factorisation is unique, so R_ortho_global = R and the angles are L's.
  const double a = 0.004, b = -0.007, c = 0.002;
  Eigen::Matrix3d L;
  L << 1, 0, 0, std::sin(c), std::cos(c), 0, std::sin(a), std::sin(b),
      std::sqrt(1 - std::sin(a) * std::sin(a) - std::sin(b) * std::sin(b));
  const Eigen::Matrix3d R = rodrigues(Eigen::Vector3d(0, 0.6, -0.8), 0.05);
  const Eigen::Vector3d s(0.99, 1.003, 1.02);
  const auto d = decompose(s.asDiagonal() * L * R);
  EXPECT_TRUE(d.R_ortho_global.isApprox(R, 1e-13));
  EXPECT_NEAR(d.rotation_vector_rad(1), 0.6 * 0.05, 1e-13);
  EXPECT_NEAR(d.rotation_vector_rad(2), -0.8 * 0.05, 1e-13);
  EXPECT_NEAR(d.axis_to_axis_rad(1), -a, 1e-13);
  EXPECT_NEAR(d.scale(2), 1.02, 1e-13);
  const Eigen::Matrix3d M = compose(s, Eigen::Vector3d(-c, -a, -std::asin(std::sin(c) * std::sin(a) + std::cos(c) * std::sin(b))), R);
  EXPECT_TRUE(M.isApprox(s.asDiagonal() * L * R, 1e-13));
}

TEST(DecompositionClosedForm, ComposeFromDirectionAngles) {
  // Row i: off-diagonal sin(phi_ij), diagonal sqrt(1 - sum of their squares) (E16-E18).
  Eigen::Matrix3d phi = Eigen::Matrix3d::Zero();
  phi(0, 1) = 0.01;
  phi(1, 2) = -0.02;
  phi(2, 0) = 0.03;
  const Eigen::Vector3d s(1.0, 2.0, 0.5);
  const Eigen::Matrix3d M = compose_from_direction_angles(s, phi);
  EXPECT_NEAR(M(0, 1), std::sin(0.01), kTol);
  EXPECT_NEAR(M(0, 0), std::cos(0.01), kTol);
  EXPECT_NEAR(M(1, 2), 2.0 * std::sin(-0.02), kTol);
  EXPECT_NEAR(M(1, 1), 2.0 * std::cos(0.02), kTol);
  EXPECT_NEAR(M(2, 0), 0.5 * std::sin(0.03), kTol);
  EXPECT_NEAR(M(2, 2), 0.5 * std::cos(0.03), kTol);
}

}  // namespace
}  // namespace imualign
