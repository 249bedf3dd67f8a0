// Misalignment impact and allowance (docs/math.md section 2): worked case 2, every bound checked by
// evaluating the impact at the bound (error = limit to 1e-9) and just beyond it (exceeds).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <stdexcept>

#include "imualign/core/decomposition.hpp"
#include "imualign/core/units.hpp"
#include "imualign/design/allowable.hpp"
#include "imualign/design/impact.hpp"

namespace imualign::design {
namespace {

using units::deg_to_rad;
using units::rad_to_deg;

Maneuver angles_deg(double x, double y, double z) {
  Maneuver m;
  m.kind = ManeuverKind::kAngle;
  m.theta_global_rad = Eigen::Vector3d(x, y, z) * units::kRadPerDeg;
  return m;
}

TEST(Allowable, WorkedCase2ReproducesTheSpecBounds) {
  // Heading change theta_Z = 30 deg, no x/y rotation, 1 deg limit on each axis.
  const Allowable a = allowable_misalignment(angles_deg(0, 0, 30), Eigen::Vector3d::Constant(deg_to_rad(1.0)));
  EXPECT_NEAR(rad_to_deg(a.cross_axis_rad(1, 2)), 1.91, 0.005);   // printed phi_YZ <= 1.91 deg
  EXPECT_NEAR(rad_to_deg(a.on_axis_rad(2)), 14.8, 0.05);          // printed Psi_Z <= 14.8 deg
  EXPECT_NEAR(a.cross_axis_rad(1, 2), std::asin(1.0 / 30.0), 1e-14);  // exact
  EXPECT_NEAR(a.on_axis_rad(2), std::acos(29.0 / 30.0), 1e-14);
  EXPECT_NEAR(a.cross_axis_rad(0, 2), std::asin(1.0 / 30.0), 1e-14);  // gyro x sees theta_Z the same way
  // Motion only about z: the x and y rotations cannot push any axis past its limit.
  EXPECT_TRUE(std::isinf(a.cross_axis_rad(1, 0)));
  EXPECT_TRUE(std::isinf(a.on_axis_rad(0)));
  EXPECT_NEAR(a.any_direction_rad(1), std::asin(1.0 / 30.0), 1e-14);
}

// A random maneuver on all three axes and random limits (seeded).
struct Case {
  Maneuver maneuver;
  Eigen::Vector3d limit;
};
std::vector<Case> random_cases() {
  std::mt19937_64 rng(20240604);
  std::uniform_real_distribution<double> rate(-200.0, 200.0), limit(0.05, 3.0);
  std::vector<Case> cases;
  for (int k = 0; k < 20; ++k) {
    Case c;
    c.maneuver.kind = k % 2 ? ManeuverKind::kAngle : ManeuverKind::kRate;
    const Eigen::Vector3d v(rate(rng), rate(rng), rate(rng));
    (k % 2 ? c.maneuver.theta_global_rad : c.maneuver.omega_global_rad_s) = v * units::kRadPerDeg;
    c.limit = Eigen::Vector3d(limit(rng), limit(rng), limit(rng)) * units::kRadPerDeg;
    cases.push_back(c);
  }
  return cases;
}

// Largest |error_i| over the sign choices of the given off-diagonal direction angles of row i.
double worst_error_of_row(int i, double phi_j, double phi_k, const Maneuver& m) {
  const int j = (i + 1) % 3, k = (i + 2) % 3;
  double worst = 0.0;
  for (int signs = 0; signs < 4; ++signs) {
    Eigen::Matrix3d phi = Eigen::Matrix3d::Zero();
    phi(i, j) = (signs & 1 ? 1 : -1) * phi_j;
    phi(i, k) = (signs & 2 ? 1 : -1) * phi_k;
    const Impact r = evaluate_impact(compose_from_direction_angles(Eigen::Vector3d::Ones(), phi), m);
    worst = std::max(worst, std::fabs(r.error(i)));
    for (int other : {j, k}) EXPECT_NEAR(r.error(other), 0.0, 1e-15);
  }
  return worst;
}

TEST(Allowable, EachCrossAxisBoundMeetsTheLimitExactlyAndIsExceededJustBeyond) {
  int checked = 0;
  for (const Case& c : random_cases()) {
    const Allowable a = allowable_misalignment(c.maneuver, c.limit);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (i == j || std::isinf(a.cross_axis_rad(i, j))) continue;
        const double bound = a.cross_axis_rad(i, j);
        const bool j_first = j == (i + 1) % 3;
        const auto at = [&](double phi) { return worst_error_of_row(i, j_first ? phi : 0.0, j_first ? 0.0 : phi, c.maneuver); };
        EXPECT_NEAR(at(bound), c.limit(i), 1e-9 * c.limit(i)) << "phi_" << i << j;
        EXPECT_GT(at(bound * (1.0 + 1e-6)), c.limit(i)) << "phi_" << i << j;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(Allowable, OnAxisBoundMeetsTheCosineErrorExactly) {
  for (const Case& c : random_cases()) {
    const Allowable a = allowable_misalignment(c.maneuver, c.limit);
    for (int i = 0; i < 3; ++i) {
      if (std::isinf(a.on_axis_rad(i))) {
        EXPECT_LE(std::fabs(c.maneuver.motion()(i)), c.limit(i));  // even 90 deg is within the limit
        continue;
      }
      const auto at = [&](double psi) {  // (E5-E7): only the on-axis cosine term
        Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
        M(i, i) = std::cos(psi);
        return std::fabs(evaluate_impact(M, c.maneuver).error(i));
      };
      EXPECT_NEAR(at(a.on_axis_rad(i)), c.limit(i), 1e-9 * c.limit(i));
      EXPECT_GT(at(a.on_axis_rad(i) * (1.0 + 1e-6)), c.limit(i));
    }
  }
}

TEST(Allowable, CombinedBoundWithAllTermsAtOnceMeetsTheLimitOfTheWorstAxis) {
  for (const Case& c : random_cases()) {
    const Allowable a = allowable_misalignment(c.maneuver, c.limit);
    for (int i = 0; i < 3; ++i) {
      ASSERT_FALSE(std::isinf(a.combined_rad(i)));
      const double bound = a.combined_rad(i);
      EXPECT_NEAR(worst_error_of_row(i, bound, bound, c.maneuver), c.limit(i), 1e-9 * c.limit(i));
      EXPECT_GT(worst_error_of_row(i, bound * (1 + 1e-6), bound * (1 + 1e-6), c.maneuver), c.limit(i));
      // Never looser than a single term alone.
      EXPECT_LE(bound, a.cross_axis_rad(i, (i + 1) % 3));
    }
    // With every term of M at the overall bound, each axis stays within its limit.
    const double all = a.combined_all_rad;
    for (int i = 0; i < 3; ++i) EXPECT_LE(worst_error_of_row(i, all, all, c.maneuver), c.limit(i) * (1 + 1e-9));
  }
}

TEST(Impact, MagnitudeFormIsTheWorstOverTiltDirections) {
  for (const Case& c : random_cases()) {
    const Allowable a = allowable_misalignment(c.maneuver, c.limit);
    const Impact at_bound = evaluate_impact_of_magnitudes(a.any_direction_rad, c.maneuver);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(std::fabs(at_bound.error(i)), c.limit(i), 1e-9 * c.limit(i));
    // Brute force over the tilt direction with the exact matrix form.
    const Eigen::Vector3d psi(deg_to_rad(0.7), deg_to_rad(2.0), deg_to_rad(5.0));
    const Impact worst = evaluate_impact_of_magnitudes(psi, c.maneuver);
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      double brute = 0.0;
      for (int n = 0; n < 3600; ++n) {
        const double alpha = 2.0 * units::kPi * n / 3600.0;
        Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
        M.row(i).setZero();
        M(i, i) = std::cos(psi(i));
        M(i, j) = std::sin(psi(i)) * std::cos(alpha);
        M(i, k) = std::sin(psi(i)) * std::sin(alpha);
        brute = std::max(brute, std::fabs(evaluate_impact(M, c.maneuver).error(i)));
      }
      EXPECT_LE(brute, std::fabs(worst.error(i)) * (1 + 1e-12));
      EXPECT_GT(brute, std::fabs(worst.error(i)) * (1 - 1e-5));  // 0.1 deg steps
    }
  }
}

// Unit sensitive axis of gyro i at angle psi from e_i, tilted toward direction alpha in the
// plane of the other two axes: row i of M (the other rows stay the identity).
Eigen::Matrix3d tilted_row(int i, double psi, double alpha) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  M.row(i).setZero();
  M(i, i) = std::cos(psi);
  M(i, (i + 1) % 3) = std::sin(psi) * std::cos(alpha);
  M(i, (i + 2) % 3) = std::sin(psi) * std::sin(alpha);
  return M;
}

TEST(Impact, MagnitudeFormOfAMotionAlongTheAxisReadsTheCosineOfE5) {
  // (E5): a gyro whose axis is tilted by Psi from the motion reads w cos Psi, never more.
  // The issue's case: 1 deg on x, 100 deg/s about x reads 99.985 deg/s, not 100.015.
  Maneuver issue;
  issue.omega_global_rad_s = Eigen::Vector3d(100.0, 0.0, 0.0) * units::kRadPerDeg;
  const Impact r0 = evaluate_impact_of_magnitudes(Eigen::Vector3d(deg_to_rad(1.0), 0, 0), issue);
  EXPECT_NEAR(rad_to_deg(r0.reported(0)), 100.0 * std::cos(deg_to_rad(1.0)), 1e-12);
  EXPECT_NEAR(rad_to_deg(r0.reported(0)), 99.985, 0.0005);
  EXPECT_LT(r0.error(0), 0.0);
  for (int axis = 0; axis < 3; ++axis) {
    for (double psi_deg : {0.01, 0.5, 1.0, 7.0, 30.0, 89.0}) {
      for (double w_dps : {100.0, -250.0, 3.0}) {
        Maneuver m;
        m.kind = axis == 1 ? ManeuverKind::kAngle : ManeuverKind::kRate;  // (E11-E13) reads the same
        Eigen::Vector3d v = Eigen::Vector3d::Zero();
        v(axis) = w_dps * units::kRadPerDeg;
        (m.kind == ManeuverKind::kAngle ? m.theta_global_rad : m.omega_global_rad_s) = v;
        Eigen::Vector3d psi = Eigen::Vector3d::Constant(deg_to_rad(2.0));
        psi(axis) = deg_to_rad(psi_deg);
        const Impact r = evaluate_impact_of_magnitudes(psi, m);
        const double closed = v(axis) * std::cos(psi(axis));  // E5, independent of the tilt direction
        EXPECT_NEAR(r.reported(axis), closed, 1e-15 * std::fabs(v(axis))) << axis << " " << psi_deg;
        // closed - v cancels digits: its own rounding is about eps |v|.
        EXPECT_NEAR(r.on_axis_error(axis), closed - v(axis), 1e-15 * std::fabs(v(axis)));
        EXPECT_EQ(r.cross_axis_total(axis), 0.0);
        EXPECT_LT(std::fabs(r.reported(axis)), std::fabs(v(axis)));
        // Every tilt direction reads the same: the exact matrix form agrees.
        for (double alpha : {0.0, 1.0, 2.5, 4.0}) {
          EXPECT_NEAR(evaluate_impact(tilted_row(axis, psi(axis), alpha), m).reported(axis), closed,
                      1e-14 * std::fabs(v(axis)));
        }
      }
    }
  }
}

TEST(Impact, MagnitudeFormReportsAReadingThatATiltDirectionAttains) {
  // With motion on every axis, the signed reading must be one a real tilted axis produces:
  // some direction alpha gives the same reported value with the matrix form (E8-E10).
  for (const Case& c : random_cases()) {
    const Eigen::Vector3d psi(deg_to_rad(0.7), deg_to_rad(2.0), deg_to_rad(5.0));
    const Impact worst = evaluate_impact_of_magnitudes(psi, c.maneuver);
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d& v = c.maneuver.motion();
      const int j = (i + 1) % 3, k = (i + 2) % 3;
      const double sign = v(i) > 0.0 ? -1.0 : 1.0;  // the cross-axis part pushes with the cosine loss
      const double alpha = std::atan2(sign * v(k), sign * v(j));
      const Impact exact = evaluate_impact(tilted_row(i, psi(i), alpha), c.maneuver);
      EXPECT_NEAR(worst.reported(i), exact.reported(i), 1e-14 * v.norm());
      EXPECT_NEAR(worst.error(i), worst.reported(i) - v(i), 1e-15 * v.norm());
      EXPECT_NEAR(worst.on_axis_error(i), v(i) * (std::cos(psi(i)) - 1.0), 1e-12 * std::fabs(v(i)));
      // The two parts have the same sign, so their magnitudes add.
      EXPECT_GE(worst.on_axis_error(i) * worst.cross_axis_total(i), 0.0);
    }
  }
}

TEST(Impact, MatchesTheArticleExpansionWrittenWithDirectionAngles) {
  // (E8-E10) with the angles decompose() reads back from an arbitrary M of unit rows.
  const Eigen::Matrix3d M = compose(Eigen::Vector3d::Ones(), Eigen::Vector3d(0.01, -0.02, 0.005),
                                    rotation_from_vector(Eigen::Vector3d(0.03, -0.02, 0.05)));
  const Eigen::Matrix3d phi = decompose(M).phi_rad;
  Maneuver m;
  m.omega_global_rad_s = Eigen::Vector3d(0.5, -1.2, 2.0);
  const Impact r = evaluate_impact(M, m);
  const Eigen::Vector3d w = m.omega_global_rad_s;
  const double gx = w(0) * std::cos(phi(0, 0)) + w(1) * std::sin(phi(0, 1)) + w(2) * std::sin(phi(0, 2));
  const double gy = w(0) * std::sin(phi(1, 0)) + w(1) * std::cos(phi(1, 1)) + w(2) * std::sin(phi(1, 2));
  const double gz = w(0) * std::sin(phi(2, 0)) + w(1) * std::sin(phi(2, 1)) + w(2) * std::cos(phi(2, 2));
  EXPECT_NEAR(r.reported(0), gx, 1e-14);
  EXPECT_NEAR(r.reported(1), gy, 1e-14);
  EXPECT_NEAR(r.reported(2), gz, 1e-14);
  EXPECT_NEAR(r.error(2), gz - w(2), 1e-14);
  EXPECT_NEAR(r.on_axis_error(2) + r.cross_axis_total(2), r.error(2), 1e-15);
}

TEST(Impact, ManeuverWithoutMotionAndBadLimitsAreRefused) {
  try {
    (void)evaluate_impact(Eigen::Matrix3d::Identity(), angles_deg(0, 0, 0));
    ADD_FAILURE() << "no-motion maneuver accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no motion"), std::string::npos) << e.what();
  }
  EXPECT_THROW(allowable_misalignment(angles_deg(0, 0, 0), Eigen::Vector3d::Ones()), std::invalid_argument);
  EXPECT_THROW(allowable_misalignment(angles_deg(0, 0, 30), Eigen::Vector3d(1, 0, 1)), std::invalid_argument);
  EXPECT_THROW(evaluate_impact_of_magnitudes(Eigen::Vector3d(-1, 0, 0), angles_deg(0, 0, 30)), std::invalid_argument);
}

}  // namespace
}  // namespace imualign::design
