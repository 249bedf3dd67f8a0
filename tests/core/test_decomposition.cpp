// Decomposition round trips and closed-form cases (docs/math.md E16-E18, E32-E34).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "imualign/core/decomposition.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/core/sensor_model.hpp"
#include "imualign/core/units.hpp"

using namespace imualign;

namespace {
Eigen::Matrix3d random_rotation(std::mt19937_64& rng, double max_angle_rad) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, max_angle_rad);
  Eigen::Vector3d axis(n(rng), n(rng), n(rng));
  return rotation_from_vector(u(rng) * axis.normalized());
}
}  // namespace

TEST(Decomposition, IdentityIsAligned) {
  const auto d = decompose(Eigen::Matrix3d::Identity());
  EXPECT_TRUE(d.scale.isApprox(Eigen::Vector3d::Ones()));
  EXPECT_NEAR(d.axis_to_axis_rad.norm(), 0.0, 1e-15);
  EXPECT_NEAR(d.axis_to_frame_rad.norm(), 0.0, 1e-15);
  EXPECT_NEAR(d.rotation_vector_rad.norm(), 0.0, 1e-15);
}

TEST(Decomposition, RigidRotationAboutZ) {
  // A rigid rotation of the triad by g about z: u_x = (cos g, sin g, 0), so M12 = sin g and
  // M21 = -sin g (docs/math.md E35-E38); both x and y tilt by g, z not at all.
  const double g = units::deg_to_rad(2.0);
  Eigen::Matrix3d M;
  M << std::cos(g), std::sin(g), 0, -std::sin(g), std::cos(g), 0, 0, 0, 1;
  const auto d = decompose(M);
  EXPECT_NEAR(d.axis_to_frame_rad(0), g, 1e-15);
  EXPECT_NEAR(d.axis_to_frame_rad(1), g, 1e-15);
  EXPECT_NEAR(d.axis_to_frame_rad(2), 0.0, 1e-15);
  EXPECT_NEAR(d.axis_to_axis_rad.norm(), 0.0, 1e-15);
  EXPECT_NEAR(d.phi_rad(0, 1), g, 1e-15);
  EXPECT_NEAR(d.phi_rad(1, 0), -g, 1e-15);
  EXPECT_TRUE(d.rotation_vector_rad.isApprox(Eigen::Vector3d(0, 0, -g), 1e-12));
}

TEST(Decomposition, NonOrthogonalityClosedForm) {
  // u_y tilted towards u_x by delta: angle(u_x, u_y) = 90 - delta exactly.
  const double delta = units::deg_to_rad(0.3);
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  M.row(1) << std::sin(delta), std::cos(delta), 0;
  M.row(0) *= 1.01;
  const auto d = decompose(M);
  EXPECT_NEAR(d.scale(0), 1.01, 1e-15);
  EXPECT_NEAR(d.axis_to_axis_rad(0), -delta, 1e-14);
  EXPECT_NEAR(d.axis_to_axis_rad(1), 0.0, 1e-15);
  EXPECT_NEAR(d.axis_to_frame_rad(1), delta, 1e-14);
}

// CONSISTENCY TEST (compares the code with itself, not a correctness test): decompose/compose round trip (closed forms: test_decomposition_closed_form.cpp).
TEST(Decomposition, RoundTripRandom) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::Vector3d scale = Eigen::Vector3d::Ones() + 0.05 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Vector3d aa = units::deg_to_rad(5.0) * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Matrix3d R = random_rotation(rng, units::deg_to_rad(30.0));
    const Eigen::Matrix3d M = compose(scale, aa, R);
    const auto d = decompose(M);
    EXPECT_TRUE(d.scale.isApprox(scale, 1e-13));
    EXPECT_LT((d.axis_to_axis_rad - aa).norm(), 1e-12);
    EXPECT_LT((d.R_ortho_global - R).norm(), 1e-12);
    EXPECT_LT((compose(d.scale, d.axis_to_axis_rad, d.R_ortho_global) - M).norm(), 1e-13);
    EXPECT_LT((rotation_from_vector(d.rotation_vector_rad) - R).norm(), 1e-12);
    // Direction-cosine angles: back to M exactly.
    EXPECT_LT((compose_from_direction_angles(d.scale, d.phi_rad) - M).norm(), 1e-13);
  }
}

TEST(Decomposition, AxisToFrameMatchesDefinition) {
  std::mt19937_64 rng(7);
  const Eigen::Matrix3d M = compose(Eigen::Vector3d(1.0, 1.0, 1.0), Eigen::Vector3d(0.001, -0.002, 0.0015),
                                    random_rotation(rng, 0.05));
  const auto d = decompose(M);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d u = M.row(i).normalized();
    EXPECT_NEAR(std::cos(d.axis_to_frame_rad(i)), u(i), 1e-15);
  }
}

TEST(Decomposition, RejectsLeftHandedAndSingular) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  M(2, 2) = -1;
  EXPECT_THROW(decompose(M), GeometryError);
  M = Eigen::Matrix3d::Identity();
  M.row(1) = M.row(0);
  EXPECT_THROW(decompose(M), GeometryError);
  EXPECT_THROW(make_correction(TriadModel{Eigen::Matrix3d::Zero(), Eigen::Vector3d::Zero()}), GeometryError);
}

TEST(SensorModel, CorrectionInvertsMeasurement) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  TriadModel m;
  m.M = compose(Eigen::Vector3d(1.01, 0.99, 1.002), Eigen::Vector3d(0.001, 0.002, -0.001), random_rotation(rng, 0.1));
  m.b_rad_s = Eigen::Vector3d(0.01, -0.02, 0.005);
  const Correction c = make_correction(m);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d omega(u(rng), u(rng), u(rng));
    EXPECT_LT((c.correct(m.measure(omega)) - omega).norm(), 1e-14);
  }
}
