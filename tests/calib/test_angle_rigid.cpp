// Angle method (E31) and rigid two-axis alignment (Wahba), issue 5: simulated truth is
// recovered within the reported uncertainty (100 seeds), exactly without noise, and
// geometry that cannot determine M is refused. The article's symmetric two-axis fill
// (M21 = M12, M31 = M13) is shown to give the wrong correction for a known rotation.
#include <gmock/gmock.h>
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>

#include "coverage.hpp"
#include "imu_sim.hpp"
#include "imualign/calib/angle_method.hpp"
#include "imualign/calib/rigid_alignment.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"

using namespace imualign;
using ::testing::HasSubstr;

namespace {

// Turns of 90 deg about +x, back, +y, back, +z, back (a gimbal or hand turn against a
// stop), body axes = reference axes. Returns the rotations with their integrated gyro.
std::vector<calib::AngleRotation> turns(const TriadModel& gyro, double arw, std::uint64_t seed,
                                        const std::vector<Eigen::Vector3d>& axes) {
  sim::ImuPoseSimOptions o;
  o.R_nav_body.push_back(Eigen::Matrix3d::Identity());
  for (const auto& a : axes) {
    o.R_nav_body.push_back(rotation_from_vector(a * units::deg_to_rad(90)));
    o.R_nav_body.push_back(Eigen::Matrix3d::Identity());
  }
  o.first_hold_s = 0.5;
  o.hold_s = 0.5;
  o.move_s = 2.0;
  o.sample_rate_hz = 200;
  o.gyro = gyro;
  o.gyro_noise.arw_rad_rts = arw;
  o.seed = seed;
  const auto s = sim::simulate_imu_poses(o);
  std::vector<calib::AngleRotation> out;
  for (std::size_t k = 0; k + 1 < s.hold_first.size(); ++k) {
    const std::size_t first = s.hold_first[k] + s.hold_count[k] - 1;  // last rest sample .. first rest sample
    const std::size_t count = s.hold_first[k + 1] - first + 1;
    const Eigen::Vector3d ref = vector_from_rotation(o.R_nav_body[k].transpose() * o.R_nav_body[k + 1]);
    auto r = calib::integrate_rotation(s.log.t_s, s.log.gyro_rad_s, first, count, ref, gyro.b_rad_s, arw);
    r.label = "turn " + std::to_string(k + 1);
    out.push_back(r);
  }
  return out;
}

const std::vector<Eigen::Vector3d> kXYZ = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};

TriadModel gyro_truth() { return test::general_gyro(); }

}  // namespace

TEST(AngleMethod, NoiseFreeTurnsGiveMExactly) {
  const auto g = gyro_truth();
  const auto rot = turns(g, 0.0, 1, kXYZ);
  calib::AngleMethodOptions o;
  o.estimate_bias = true;
  const auto r = calib::calibrate_angles(rot, o);
  // Fixed-axis turns with a smooth rate: trapezoid error below 1e-7 of the angle.
  EXPECT_LT((r.estimate.M - g.M).cwiseAbs().maxCoeff(), 2e-7);
  EXPECT_LT((r.estimate.bias_si - g.b_rad_s).cwiseAbs().maxCoeff(), 1e-7);
  for (const auto& t : rot) {
    EXPECT_LT(t.noncommutativity_rad, 1e-9) << "fixed axis";
    EXPECT_GT(t.quadrature_bound_rad, 0.0);
  }
}

TEST(AngleMethod, RecoversTruthWithinReportedSigma100Seeds) {
  const auto g = gyro_truth();
  test::ZBlock zm("M"), zb("b");  // per block, counts asserted (tests/coverage.hpp)
  int suspect = 0;
  double chi2 = 0.0, dof = 0.0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const auto rot = turns(g, 0.002, seed, kXYZ);
    calib::AngleMethodOptions o;
    o.estimate_bias = true;
    const auto r = calib::calibrate_angles(rot, o);
    zm.add(r.estimate.M, g.M, r.estimate.sigma_M);
    zb.add(r.estimate.bias_si, g.b_rad_s, r.estimate.sigma_bias_si);
    ASSERT_TRUE(r.estimate.check.tested);
    suspect += r.estimate.check.suspect;
    chi2 += r.chi2.sum();
    dof += 3 * r.dof;
  }
  test::expect_coverage(zm, 900, 0.7, 1.35);
  test::expect_coverage(zb, 300, 0.6, 1.5);
  // Residual check on consistent data: chi2 / dof near 1 (600 dof: 1 sigma 0.06) and about
  // 0.3 false alarms expected at p < 1e-3 on three axes (P(> 2) = 0.004).
  EXPECT_NEAR(chi2 / dof, 1.0, 0.2);
  EXPECT_LE(suspect, 2);
}

TEST(AngleMethod, AWrongReferenceAngleIsFlaggedSuspect) {
  const auto g = gyro_truth();
  auto rot = turns(g, 0.002, 7, kXYZ);
  calib::AngleMethodOptions o;
  o.estimate_bias = true;
  EXPECT_FALSE(calib::calibrate_angles(rot, o).estimate.check.suspect);
  rot[2].reference_rad *= 92.0 / 90.0;  // the stop was at 92 deg, the table says 90 (1 sigma of a turn: 0.2 deg)
  const auto r = calib::calibrate_angles(rot, o);
  EXPECT_TRUE(r.estimate.check.suspect) << r.estimate.check.summary;
  EXPECT_THAT(r.estimate.check.summary, HasSubstr("on axis y"));
  EXPECT_THAT(r.estimate.notes.front(), HasSubstr("SUSPECT: chi2"));
}

TEST(AngleMethod, RefusesCoplanarAxesAndTooFewRotations) {
  const auto g = gyro_truth();
  const auto rot = turns(g, 0.0, 1, {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()});
  try {
    calib::calibrate_angles(rot);
    FAIL() << "coplanar axes accepted";
  } catch (const GeometryError& e) {
    EXPECT_THAT(e.what(), HasSubstr("add a rotation about the z axis"));
  }
  const std::vector<calib::AngleRotation> two(rot.begin(), rot.begin() + 2);
  EXPECT_THROW(calib::calibrate_angles(two), GeometryError);
}

TEST(RigidAlignment, ExactFromTwoAxesWithoutNoise) {
  TriadModel g;
  g.M = rotation_from_vector(Eigen::Vector3d(0.02, -0.015, 0.03));  // orthonormal triad, mounted rotated
  std::vector<calib::VectorObservation> obs;
  for (const auto& r : turns(g, 0.0, 1, {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()})) {
    obs.push_back({r.label, r.integrated_rad, r.reference_rad, 0.0});
  }
  const auto r = calib::solve_rigid_alignment({obs[0], obs[2]});  // one turn about x, one about y
  EXPECT_LT((r.R_sensor_ref() - g.M).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(r.R_sensor_ref().determinant(), 1.0, 1e-12);
}

TEST(RigidAlignment, RecoversRotationWithinReportedSigma100Seeds) {
  TriadModel g;
  g.M = rotation_from_vector(Eigen::Vector3d(0.02, -0.015, 0.03));
  double chi2 = 0.0, res_chi2 = 0.0, res_dof = 0.0;
  int suspect = 0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    std::vector<calib::VectorObservation> obs;
    for (const auto& r : turns(g, 0.002, seed, kXYZ)) {
      obs.push_back({r.label, r.integrated_rad, r.reference_rad, std::sqrt(r.noise_var_rad2(0))});
    }
    const auto r = calib::solve_rigid_alignment(obs);
    const Eigen::Vector3d delta = vector_from_rotation(g.M * r.R_sensor_ref().transpose());  // R_true = exp(delta) R
    chi2 += delta.dot(r.covariance_rad2.inverse() * delta);
    res_chi2 += r.chi2;
    res_dof += r.dof;
    suspect += r.estimate.check.suspect;
    EXPECT_NEAR(r.estimate.condition_number, 1.0, 1e-9) << "three perpendicular axes: information 2 I";
  }
  EXPECT_GT(chi2 / 100.0, 3.0 * 0.75);  // chi^2 with 3 degrees of freedom per seed
  EXPECT_LT(chi2 / 100.0, 3.0 * 1.3);
  EXPECT_NEAR(res_chi2 / res_dof, 1.0, 0.15);  // residual check: 1500 dof, 1 sigma 0.04
  EXPECT_LE(suspect, 2);                       // 0.1 false alarms expected
}

TEST(RigidAlignment, AScaleErrorTheRigidModelCannotFitIsFlaggedSuspect) {
  TriadModel g;
  g.M = rotation_from_vector(Eigen::Vector3d(0.02, -0.015, 0.03));
  for (double scale : {1.0, 1.01}) {
    TriadModel s = g;
    s.M = g.M * Eigen::Vector3d(scale, 1.0, 1.0).asDiagonal();  // 1 % scale error on x: 0.9 deg on a 90 deg turn
    std::vector<calib::VectorObservation> obs;
    for (const auto& r : turns(s, 0.002, 11, kXYZ)) {
      obs.push_back({r.label, r.integrated_rad, r.reference_rad, std::sqrt(r.noise_var_rad2(0))});
    }
    const auto r = calib::solve_rigid_alignment(obs);
    EXPECT_EQ(r.estimate.check.suspect, scale != 1.0) << r.estimate.check.summary;
    if (r.estimate.check.suspect) {
      EXPECT_THAT(r.estimate.notes, ::testing::Contains(HasSubstr("use the angle method")));
    }
  }
}

TEST(RigidAlignment, RefusesParallelAxes) {
  TriadModel g;
  std::vector<calib::VectorObservation> obs;
  for (const auto& r : turns(g, 0.0, 1, {Eigen::Vector3d::UnitZ()})) obs.push_back({r.label, r.integrated_rad, r.reference_rad, 0.0});
  try {
    calib::solve_rigid_alignment(obs);
    FAIL() << "parallel axes accepted";
  } catch (const GeometryError& e) {
    EXPECT_THAT(e.what(), HasSubstr("Add a rotation about a second, perpendicular axis"));
  }
}

TEST(RigidAlignment, ArticleSymmetricAssumptionGivesTheWrongCorrection) {
  // Sensor mounted rotated by 1 deg about z: M = R_sensor_global, M12 = sin g, M21 = -sin g.
  const double gam = units::deg_to_rad(1.0);
  const Eigen::Matrix3d M = rotation_from_vector(Eigen::Vector3d(0, 0, -gam));
  ASSERT_NEAR(M(0, 1), std::sin(gam), 1e-15);
  ASSERT_NEAR(M(1, 0), -std::sin(gam), 1e-15);
  // Rotations about y and z measure columns 2 and 3 exactly.
  const Eigen::Matrix3d sym = calib::article_symmetric_two_axis(M.col(1), M.col(2));
  const Eigen::Matrix3d orth = calib::orthonormal_two_axis(M.col(1), M.col(2));
  const Eigen::Vector3d omega_x(1.0, 0.0, 0.0);  // a rotation about global x
  const Eigen::Vector3d with_article = sym.inverse() * (M * omega_x);
  const Eigen::Vector3d with_cross = orth.inverse() * (M * omega_x);
  // The article's fill leaves a cross-axis error of ~2 sin g on y (worse than no correction: sin g).
  EXPECT_NEAR(with_article(1), -2.0 * std::sin(gam), 1e-4);
  EXPECT_GT(std::fabs(with_article(1)), std::fabs((M * omega_x)(1)));
  EXPECT_LT((with_cross - omega_x).norm(), 1e-15);
  // Wahba from the same two columns is exact as well.
  const auto r = calib::solve_rigid_alignment({{"y", M.col(1), Eigen::Vector3d::UnitY(), 0.0}, {"z", M.col(2), Eigen::Vector3d::UnitZ(), 0.0}});
  EXPECT_LT((r.R_sensor_ref() - M).cwiseAbs().maxCoeff(), 1e-15);
}
