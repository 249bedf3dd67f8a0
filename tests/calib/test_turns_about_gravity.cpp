// Turns about gravity (issue 13, item 4; docs/math.md E67). A turn about the vertical
// leaves gravity fixed in the sensor frame, so the accelerometer's variance test alone calls
// it static and the turn's rate corrupts the gyro bias. Simulate-then-recover with a seeded
// truth (tests/imu_sim.hpp turn_log, general gyro M and bias):
//  - a turntable log of yaw turns +90, -90, 180 deg (and a constant-rate +90) about the
//    vertical mixed with 90-deg tilts: every turn is a motion segment containing the turn,
//    the bias is the truth's within 4 sigma, and every turn's angle (the angle method's
//    rotation, bias removed) is the true |M u| theta within 3 reported sigma;
//    the accelerometer-only detector (use_gyro = false) misses the yaw turns and its rotation
//    check names the interval whose hidden turns do not cancel;
//  - a slow constant-rate yaw turn (5 deg/s for 18 s) is not static;
//  - a 600 s rest of a navigation-grade gyro with Earth rate (45 deg latitude) between
//    tilts is one static interval with no warning; with the rate floor removed, Earth rate
//    (which differs between attitudes by more than the noise of such a gyro) splits the rests;
//  - the turntable checks and a creep under the gyro test's floor, over 100 seeds.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <numbers>

#include "imu_sim.hpp"
#include "imualign/calib/angle_rigid_session.hpp"
#include "imualign/calib/static_detection.hpp"
#include "imualign/core/units.hpp"

using namespace imualign;
using calib::SegmentKind;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kSigmaGyro = 0.003;  // rad/s per sample at 100 Hz (ARW 3e-4 rad/sqrt(s))
constexpr double kSigmaAccel = 0.02;  // m/s^2 per sample

using Session = test::TurnSession;
Session turntable_session() { return test::turntable_yaw_session(); }

// The non-static segments that overlap [first, end) of the log.
std::vector<const calib::MotionSegment*> moving_over(const calib::MotionSegmentation& m, std::size_t first, std::size_t end) {
  std::vector<const calib::MotionSegment*> out;
  for (const auto& s : m.segments) {
    if (s.kind != SegmentKind::kStatic && s.first < end && s.first + s.count > first) out.push_back(&s);
  }
  return out;
}

}  // namespace

TEST(TurnsAboutGravity, EveryTurnFoundAndItsAngleWithin3Sigma) {
  const Session ses = turntable_session();
  const TriadModel g = test::general_gyro();
  const test::TurnLog sim = test::turn_log(ses.steps, g, kSigmaGyro, kSigmaAccel, 2026);
  const calib::MotionSegmentation m = calib::segment_motion(sim.log);
  EXPECT_TRUE(m.warnings.empty()) << m.warnings.front();
  // Every turn (step k odd) lies inside exactly one rotation / constant-rate segment.
  std::vector<calib::MotionSegment> table = m.segments;  // the segment table, reference angles filled in
  std::size_t turn = 0, rows = 0;
  for (std::size_t k = 1; k < ses.steps.size(); k += 2, ++turn) {
    const std::size_t first = sim.step_first[k], end = sim.step_first[k + 1];
    const auto over = moving_over(m, first, end);
    ASSERT_EQ(over.size(), 1u) << "turn " << turn + 1 << (ses.yaw[turn] ? " (about the vertical)" : " (tilt)");
    const calib::MotionSegment& s = *over.front();
    EXPECT_TRUE(s.kind == SegmentKind::kRotation || s.kind == SegmentKind::kConstantRate) << "turn " << turn + 1;
    EXPECT_LE(s.first, first) << "turn " << turn + 1;
    EXPECT_GE(s.first + s.count, end) << "turn " << turn + 1;
    for (auto& row : table) {
      if (row.first == s.first) {
        row.reference_axis = sim.turn_rad[turn].normalized();
        row.reference_angle_rad = sim.turn_rad[turn].norm();
        row.label = "turn" + std::to_string(turn + 1);
        ++rows;
      }
    }
  }
  ASSERT_EQ(rows, sim.turn_rad.size());
  std::size_t moving = 0;  // no other moving segment but the log's two edges (half a window each)
  for (const auto& s : m.segments) moving += s.kind != SegmentKind::kStatic && s.count > 30 ? 1 : 0;
  EXPECT_EQ(moving, sim.turn_rad.size());
  // The angle method's rotations: bias and noise from the static rows.
  const calib::AngleRigidSession a = calib::calibrate_angle_rigid_log(sim.log, table, {}, "simulated table");
  ASSERT_EQ(a.rotations.size(), sim.turn_rad.size());
  const Eigen::Vector3d sb = a.noise.sigma_bias_rad_s;
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::fabs(a.noise.bias_rad_s(i) - g.b_rad_s(i)), 4.0 * sb(i)) << "bias axis " << i;
  for (std::size_t k = 0; k < a.rotations.size(); ++k) {
    const calib::AngleRotation& r = a.rotations[k];
    const double T = r.duration_s();
    const Eigen::Vector3d measured = r.integrated_rad - a.noise.bias_rad_s * T;
    const Eigen::Vector3d truth = g.M * sim.turn_rad[k];
    // Variance per axis: angle random walk N^2 T and the bias's (sigma_b T)^2; along the turn axis.
    const Eigen::Vector3d var = r.noise_var_rad2 + (sb * T).cwiseAbs2();
    const Eigen::Vector3d u = truth.normalized();
    const double sigma = std::sqrt(u.dot(var.cwiseProduct(u)));
    std::printf("turn %zu%s: %.4f deg, truth %.4f deg, sigma %.4f deg\n", k + 1, ses.yaw[k] ? " (yaw)" : "",
                units::rad_to_deg(measured.norm()), units::rad_to_deg(truth.norm()), units::rad_to_deg(sigma));
    EXPECT_LT(std::fabs(measured.norm() - truth.norm()), 3.0 * sigma) << "turn " << k + 1;
  }
  // The calibration from these rotations recovers M within 4 sigma per element.
  const Eigen::Matrix3d z = (a.estimate.M - g.M).cwiseQuotient(a.estimate.sigma_M);
  EXPECT_LT(z.cwiseAbs().maxCoeff(), 4.0) << z;
}

TEST(TurnsAboutGravity, TheAccelerometerAloneMissesThemAndTheRotationCheckSaysSo) {
  const Session ses = turntable_session();
  const TriadModel g = test::general_gyro();
  const test::TurnLog sim = test::turn_log(ses.steps, g, kSigmaGyro, kSigmaAccel, 2026);
  calib::StaticDetectionOptions accel_only;
  accel_only.use_gyro = false;
  const calib::StaticDetection d = calib::detect_static_intervals(sim.log, accel_only);
  // Tilts separate the rests (3 tilts: 4 groups); the yaw turns hide inside them.
  EXPECT_EQ(d.intervals.size(), 4u);
  ASSERT_EQ(d.rotation.size(), d.intervals.size());
  // The rotation check (bias from the densest quiet windows) sees each group's net angle:
  // +90 then -90 cancel in groups 2 and 4, the 180-deg turn in group 3 does not.
  std::vector<bool> rotates;
  for (const auto& c : d.rotation) rotates.push_back(c.rotates);
  EXPECT_EQ(rotates, (std::vector<bool>{false, false, true, false}));
  EXPECT_EQ(d.warnings.size(), 1u);
  const std::size_t i180 = sim.step_first[9];  // the 180-deg turn's first sample
  EXPECT_LE(d.intervals[2].first, i180);
  EXPECT_GT(d.intervals[2].first + d.intervals[2].count, i180);
  EXPECT_NEAR(d.rotation[2].angle_rad, (g.M * sim.turn_rad[4]).norm(), 1.0 * kDeg);
  // The gyro test finds them: 1 interval per rest.
  const calib::StaticDetection both = calib::detect_static_intervals(sim.log);
  EXPECT_EQ(both.intervals.size(), (ses.steps.size() + 1) / 2);
  EXPECT_TRUE(both.warnings.empty());
  EXPECT_GT(both.gyro_rejected_s, 5.0);  // the yaw turns: 9 s, less the windows' edges
  EXPECT_LT((both.gyro_bias_estimate_rad_s - g.b_rad_s).norm(), 0.1 * both.gyro_rate_threshold_rad_s);
}

TEST(TurnsAboutGravity, ASlowConstantRateYawTurnIsNotStatic) {
  // 5 deg/s for 18 s (ramps of 0.5 s), 90 deg in all: a steady accelerometer and a steady
  // gyro (its variance is a rest's); the rate against the bias estimate gives it away.
  Session ses;
  ses.rest(10.0);
  ses.yaw_turn(90, 18.5, 0.5);
  ses.rest(10.0);
  const TriadModel g = test::general_gyro();
  const test::TurnLog sim = test::turn_log(ses.steps, g, kSigmaGyro, kSigmaAccel, 13);
  const calib::MotionSegmentation m = calib::segment_motion(sim.log);
  const auto over = moving_over(m, sim.step_first[1], sim.step_first[2]);
  ASSERT_EQ(over.size(), 1u);
  // A rotation (the angle method takes both kinds; at 0.087 rad/s the per-sample noise of
  // 0.003 rad/s spreads |rate| beyond the constant-rate label's 5 %).
  EXPECT_TRUE(over.front()->kind == SegmentKind::kRotation || over.front()->kind == SegmentKind::kConstantRate);
  EXPECT_LE(over.front()->first, sim.step_first[1]);
  EXPECT_GE(over.front()->first + over.front()->count, sim.step_first[2]);
  EXPECT_NEAR(over.front()->angle_rad, (g.M * sim.turn_rad[0]).norm(), 0.5 * kDeg);
  EXPECT_TRUE(m.warnings.empty());
  // Accelerometer only: one static interval over all, and the rotation check names it.
  calib::StaticDetectionOptions accel_only;
  accel_only.use_gyro = false;
  const calib::StaticDetection d = calib::detect_static_intervals(sim.log, accel_only);
  ASSERT_EQ(d.intervals.size(), 1u);
  // The rests (20 s) outnumber the turn's windows (17.5 s at one rate), so the bias estimate
  // is theirs and the check sees the 90 deg (the segmentation's sanity check, mean rate
  // against 20 deg/s, does not: 2.3 deg/s).
  ASSERT_EQ(d.rotation.size(), 1u);
  EXPECT_TRUE(d.rotation.front().rotates);
  EXPECT_NEAR(d.rotation.front().angle_rad, (g.M * sim.turn_rad[0]).norm(), 1.0 * kDeg);
  ASSERT_EQ(d.warnings.size(), 1u);
}

TEST(TurnsAboutGravity, ALongRestWithEarthRateIsOneStaticInterval) {
  // Navigation-grade gyro: 3e-5 rad/s per sample at 100 Hz (ARW 3e-6 rad/sqrt(s), 0.01
  // deg/sqrt(h)). Earth rate at 45 deg latitude, nav frame east-north-up.
  const double we = 7.292115e-5, lat = 45 * kDeg;
  const Eigen::Vector3d earth(0.0, we * std::cos(lat), we * std::sin(lat));
  Session ses;
  ses.rest(600.0);
  ses.turn(Eigen::Vector3d::UnitX(), 180, 2.0);
  ses.rest(20.0);
  ses.turn(Eigen::Vector3d::UnitY(), 90, 1.5);
  ses.rest(20.0);
  const TriadModel g = test::general_gyro();
  const double sigma_gyro = 3e-5;
  const test::TurnLog sim = test::turn_log(ses.steps, g, sigma_gyro, kSigmaAccel, 99, 100.0, earth);
  const calib::StaticDetection d = calib::detect_static_intervals(sim.log);
  ASSERT_EQ(d.intervals.size(), 3u);
  EXPECT_LE(d.intervals[0].first, 30u);  // the long rest, edges within half a window (and a sample)
  EXPECT_GE(d.intervals[0].first + d.intervals[0].count, sim.step_first[1] - 30);
  EXPECT_TRUE(d.warnings.empty()) << d.warnings.front();
  for (const auto& c : d.rotation) EXPECT_FALSE(c.rotates);
  // Earth rate differs between the three attitudes by about 1e-4 rad/s, far above this
  // gyro's windowed noise (5 sigma = 4e-5 rad/s): without the floor the gyro test would call
  // the later rests turns.
  calib::StaticDetectionOptions no_floor;
  no_floor.gyro_rate_floor_rad_s = 0.0;
  const calib::StaticDetection split = calib::detect_static_intervals(sim.log, no_floor);
  EXPECT_LT(split.gyro_rate_threshold_rad_s, 1e-4);
  EXPECT_LT(split.intervals.size(), 3u);
}

// The single-seed checks above as batteries over 100 seeds: segmentation finds every turn
// in every seed, no static interval is flagged, the bias stays within 4 sigma, and the turn
// angles' z = (measured - truth) / sigma have mean z^2 within 4 standard errors of 1 (800
// turns: 1 +- 0.2) and at most 8 beyond 3 sigma (expected 2.2). A creep of 0.1 deg/s about
// the vertical for 30 s, under the gyro test's floor, is named by the rotation check in at
// least 95 seeds, and the rests around it in at most 1.
TEST(TurnsAboutGravity, EveryTurnWithinItsReportedSigmaOver100Seeds) {
  const Session ses = turntable_session();
  const TriadModel g = test::general_gyro();
  int found = 0, warned = 0, bias_beyond = 0, beyond3 = 0, turns = 0;
  double z2 = 0.0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const test::TurnLog sim = test::turn_log(ses.steps, g, kSigmaGyro, kSigmaAccel, seed);
    const calib::MotionSegmentation m = calib::segment_motion(sim.log);
    warned += m.warnings.empty() ? 0 : 1;
    std::vector<calib::MotionSegment> table = m.segments;
    bool ok = true;
    for (std::size_t k = 1, turn = 0; k < ses.steps.size(); k += 2, ++turn) {
      const auto over = moving_over(m, sim.step_first[k], sim.step_first[k + 1]);
      if (over.size() != 1 || over.front()->kind == SegmentKind::kMotion || over.front()->first > sim.step_first[k] ||
          over.front()->first + over.front()->count < sim.step_first[k + 1]) {
        ok = false;
        continue;
      }
      for (auto& row : table) {
        if (row.first != over.front()->first) continue;
        row.reference_axis = sim.turn_rad[turn].normalized();
        row.reference_angle_rad = sim.turn_rad[turn].norm();
      }
    }
    if (!ok) continue;
    ++found;
    const calib::AngleRigidSession a = calib::calibrate_angle_rigid_log(sim.log, table, {}, "simulated table");
    const Eigen::Vector3d sb = a.noise.sigma_bias_rad_s;
    for (int i = 0; i < 3; ++i) bias_beyond += std::fabs(a.noise.bias_rad_s(i) - g.b_rad_s(i)) > 4.0 * sb(i) ? 1 : 0;
    for (std::size_t k = 0; k < a.rotations.size(); ++k) {
      const calib::AngleRotation& r = a.rotations[k];
      const double T = r.duration_s();
      const Eigen::Vector3d truth = g.M * sim.turn_rad[k], u = truth.normalized();
      const Eigen::Vector3d var = r.noise_var_rad2 + (sb * T).cwiseAbs2();
      const double z = ((r.integrated_rad - a.noise.bias_rad_s * T).norm() - truth.norm()) / std::sqrt(u.dot(var.cwiseProduct(u)));
      z2 += z * z;
      beyond3 += std::fabs(z) > 3.0 ? 1 : 0;
      ++turns;
    }
  }
  std::printf("100 seeds: every turn found in %d, warnings in %d, bias axes beyond 4 sigma %d; %d turns, mean z^2 %.3f, "
              "%d beyond 3 sigma\n",
              found, warned, bias_beyond, turns, z2 / turns, beyond3);
  EXPECT_EQ(found, 100);
  EXPECT_EQ(warned, 0);
  EXPECT_LE(bias_beyond, 1);
  EXPECT_EQ(turns, 800);
  EXPECT_NEAR(z2 / turns, 1.0, 0.2);
  EXPECT_LE(beyond3, 8);

  int named = 0, false_alarms = 0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    Session s;
    s.rest(5.0);
    s.turn(Eigen::Vector3d::UnitX(), 90, 1.5);
    s.rest(5.0);
    s.yaw_turn(3.0, 31.0, 0.5);  // 0.1 deg/s
    s.rest(5.0);
    s.turn(Eigen::Vector3d::UnitY(), 90, 1.5);
    s.rest(5.0);
    const test::TurnLog sim = test::turn_log(s.steps, g, kSigmaGyro, kSigmaAccel, seed);
    const calib::StaticDetection d = calib::detect_static_intervals(sim.log);
    ASSERT_EQ(d.intervals.size(), 3u) << "seed " << seed;
    named += d.rotation[1].rotates ? 1 : 0;
    false_alarms += (d.rotation[0].rotates ? 1 : 0) + (d.rotation[2].rotates ? 1 : 0);
  }
  std::printf("creep of 3 deg in 40 s: named in %d of 100 seeds, rests flagged %d times\n", named, false_alarms);
  EXPECT_GE(named, 95);
  EXPECT_LE(false_alarms, 1);
}
