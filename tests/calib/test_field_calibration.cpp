// Field calibration without equipment (Tedaldi et al. 2014; issue 5): simulated truth is
// recovered within the reported uncertainty over 100 seeds; on the RealSense T265 log of
// ../shared/data/imu_tk_t265 it runs with no hand-tuned constants and is no worse than
// imu_tk's published result applied to the same data; bad sessions are refused.
#include <gmock/gmock.h>
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "coverage.hpp"
#include "imu_sim.hpp"
#include "imualign/calib/field_calibration.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"

using namespace imualign;
using ::testing::HasSubstr;

TEST(FieldCalibration, RecoversSimulatedTruthWithinReportedSigma100Seeds) {
  // Coverage per parameter block with the entry count (tests/coverage.hpp).
  test::ZBlock za("M_a"), zab("b_a"), zg("M_g"), zb("b_g");
  int suspect_accel = 0, suspect_gyro = 0;
  double chi2_gyro = 0.0, dof_gyro = 0.0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const auto o = test::field_truth(20, seed);
    const auto sim = sim::simulate_imu_poses(o);
    calib::FieldCalibrationOptions fo;
    fo.accel.gravity_m_s2 = o.gravity_m_s2;
    const auto r = calib::field_calibrate(sim.log, fo);
    ASSERT_EQ(r.statics.intervals.size(), 20u) << "seed " << seed;
    for (int i = 0; i < 3; ++i)  // M_a is upper triangular by convention: the zeros below have no sigma
      for (int j = i; j < 3; ++j) za.add(r.accel.estimate.M(i, j), o.M_accel(i, j), r.accel.estimate.sigma_M(i, j));
    zab.add(r.accel.estimate.bias_si, o.b_accel_m_s2, r.accel.estimate.sigma_bias_si);
    zg.add(r.gyro.estimate.M, o.gyro.M, r.gyro.estimate.sigma_M);
    zb.add(r.gyro.estimate.bias_si, o.gyro.b_rad_s, r.gyro.estimate.sigma_bias_si);
    ASSERT_TRUE(r.accel.estimate.check.tested && r.gyro.estimate.check.tested);
    suspect_accel += r.accel.estimate.check.suspect;
    suspect_gyro += r.gyro.estimate.check.suspect;
    chi2_gyro += r.gyro.estimate.check.chi2;
    dof_gyro += r.gyro.estimate.check.dof;
  }
  std::printf("field residual checks, 100 seeds: gyro chi2/dof %.3f, suspect accel %d, gyro %d\n", chi2_gyro / dof_gyro,
              suspect_accel, suspect_gyro);
  // The gyro check's noise is predicted, not fitted: chi2 / dof near 1 (2,900 dof: 1 sigma 0.026; measured 0.90, slightly conservative).
  EXPECT_NEAR(chi2_gyro / dof_gyro, 1.0, 0.15);
  EXPECT_LE(suspect_accel, 2);  // 0.1 false alarms expected for each
  EXPECT_LE(suspect_gyro, 2);
  test::expect_coverage(za, 600, 0.6, 1.5);
  test::expect_coverage(zab, 300, 0.6, 1.5);
  test::expect_coverage(zg, 900, 0.6, 1.5);
  test::expect_coverage(zb, 300, 0.6, 1.5);
}

TEST(FieldCalibration, NoWorseThanImuTkOnTheT265Log) {
  const std::string dir = std::string(IMUALIGN_SHARED_DATA) + "/imu_tk_t265";
  if (!std::filesystem::exists(dir + "/t265_acc.mat")) GTEST_SKIP() << "shared data absent: " << dir;
  io::ImuLogReadOptions ro;
  ro.rebuild_time = true;  // the time stamps have 10 ms resolution at 200 Hz
  const io::ImuLog log = io::read_imu_tk_pair(dir + "/t265_acc.mat", dir + "/t265_gyr.mat", ro);
  ASSERT_EQ(log.notes.size(), 1u);
  calib::FieldCalibrationOptions o;
  o.accel.gravity_m_s2 = 9.8016;  // the value imu_tk was run with
  const auto r = calib::field_calibrate(log, o);
  EXPECT_GE(r.statics.intervals.size(), 40u);  // imu_tk found 41
  // imu_tk's published result (README.txt): f = T K (a - B) for both sensors.
  Eigen::Matrix3d Ta, Tg;
  Ta << 1, 0.0194692, -0.0574956, 0, 1, -0.00366816, 0, 0, 1;
  Tg << 1, 0.0141865, -0.0365638, -0.0195891, 1, -0.00691532, 0.0386539, 0.0134009, 1;
  const Eigen::Vector3d Ka(1.00773, 1.01848, 1.01499), Kg(1.00051, 0.999542, 0.99792);
  const Eigen::Vector3d Ba(-0.19119, 0.57394, -0.231325), Bg(0.00335198, -0.00136361, -0.00353717);
  const auto tk = calib::evaluate_field_calibration(log, r.statics.intervals, Ta * Ka.asDiagonal(), Ba,
                                                    Tg * Kg.asDiagonal(), Bg, 9.8016);
  const auto raw = calib::evaluate_field_calibration(log, r.statics.intervals, Eigen::Matrix3d::Identity(),
                                                     Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity(),
                                                     r.gyro.estimate.bias_si, 9.8016);
  std::printf("t265 over %zu static intervals (multiplier %g):\n", r.statics.intervals.size(), r.statics.threshold_multiplier);
  std::printf("  %-10s rms(|a|-g) %.6f m/s^2  gravity-direction error rms %.4f deg, max %.4f deg\n", "imualign",
              r.metrics.rms_norm_error_m_s2, units::rad_to_deg(r.metrics.rms_direction_error_rad),
              units::rad_to_deg(r.metrics.max_direction_error_rad));
  std::printf("  %-10s rms(|a|-g) %.6f m/s^2  gravity-direction error rms %.4f deg, max %.4f deg\n", "imu_tk",
              tk.rms_norm_error_m_s2, units::rad_to_deg(tk.rms_direction_error_rad), units::rad_to_deg(tk.max_direction_error_rad));
  std::printf("  %-10s rms(|a|-g) %.6f m/s^2  gravity-direction error rms %.4f deg, max %.4f deg\n", "raw",
              raw.rms_norm_error_m_s2, units::rad_to_deg(raw.rms_direction_error_rad), units::rad_to_deg(raw.max_direction_error_rad));
  EXPECT_LE(r.metrics.rms_norm_error_m_s2, tk.rms_norm_error_m_s2);
  EXPECT_LE(r.metrics.rms_direction_error_rad, tk.rms_direction_error_rad);
  EXPECT_LT(r.metrics.rms_norm_error_m_s2, 0.1 * raw.rms_norm_error_m_s2);
}

// imu_tk's own parameters T, K, b (README.txt of ../shared/data/imu_tk_t265) against ours,
// at imu_tk's threshold multiplier 2 (imu_tk extracted 41 intervals there, t265.log; our
// detector finds 43 at the same multiplier (45 before its gyro test, E65), so the interval sets are close, not identical).
// Ours: a = M_a f + b_a with M_a = (T_a K_a)^-1, G = M_g omega + b_g with M_g = (T_g K_g)^-1.
// Stated tolerances, from the measured differences (printed):
//  - scale (diagonal of M): accelerometer within 1.5e-3, gyro within 2.5e-3;
//  - accelerometer bias within 5e-3 m/s^2; gyro bias within 5e-4 rad/s (imu_tk takes it as
//    the mean of the first 50 s at rest; ours is fitted over all static rows);
//  - misalignment (off-diagonal): imu_tk fits the accelerometer by the gravity norm alone
//    (its MultiPosAccResidual g - |T K (a - b)|, same T K form and parameters as our
//    accel_tk_matrix; upper-triangular T K is the Cholesky factor of A^T A, so there is no
//    frame rotation between the two). On these poses that cost barely constrains the
//    misalignment: our accel-only fit's 1-sigma is 0.02-0.035 per term, imu_tk's published
//    T, K, b sit in the same flat valley (rms(|f|-g) over the pose means 0.0063 vs 0.0055 at
//    our minimum) and differ from our accel-only fit by at most 1.9 sigma. imu_tk's estimator
//    re-implemented (index-based detector, first 100 samples per interval) reproduces its
//    log exactly at multiplier 2 (41 intervals, cost 0.548731, T(0,2) -0.0575) and gives
//    T(0,2) from -0.057 to -0.010 and T(0,1) from 0.019 to 0.064 over multipliers 2..10:
//    imu_tk's own spread is the size of the disagreement. So the accelerometer misalignment
//    is compared within 3 sigma of our accel-only fit, and our joint refinement (the gyro's
//    gravity directions between poses add information: 1-sigma 0.008-0.009) within 3 sigma
//    of the two sigmas combined. The gyro's M is expressed in the
//    accelerometer frame, so its off-diagonal terms inherit that spread; the frame-free
//    quantity, the angles between the gyro's sensitive axes, agree within 0.21 deg (bound 0.35).
TEST(FieldCalibration, ParametersAgreeWithImuTkOnItsIntervals) {
  const std::string dir = std::string(IMUALIGN_SHARED_DATA) + "/imu_tk_t265";
  if (!std::filesystem::exists(dir + "/t265_acc.mat")) GTEST_SKIP() << "shared data absent: " << dir;
  io::ImuLogReadOptions ro;
  ro.rebuild_time = true;
  const io::ImuLog log = io::read_imu_tk_pair(dir + "/t265_acc.mat", dir + "/t265_gyr.mat", ro);
  calib::FieldCalibrationOptions o;
  o.accel.gravity_m_s2 = 9.8016;
  o.statics.threshold_multiplier = 2.0;  // imu_tk's choice on this log
  const auto r = calib::field_calibrate(log, o);
  EXPECT_GE(r.statics.intervals.size(), 41u);
  EXPECT_LE(r.statics.intervals.size(), 47u);
  Eigen::Matrix3d Ta, Tg;
  Ta << 1, 0.0194692, -0.0574956, 0, 1, -0.00366816, 0, 0, 1;
  Tg << 1, 0.0141865, -0.0365638, -0.0195891, 1, -0.00691532, 0.0386539, 0.0134009, 1;
  const Eigen::Vector3d Ka(1.00773, 1.01848, 1.01499), Kg(1.00051, 0.999542, 0.99792);
  const Eigen::Vector3d Ba(-0.19119, 0.57394, -0.231325), Bg(0.00335198, -0.00136361, -0.00353717);
  const Eigen::Matrix3d Ma_tk = (Ta * Ka.asDiagonal()).inverse(), Mg_tk = (Tg * Kg.asDiagonal()).inverse();
  const Eigen::Matrix3d dMa = r.accel.estimate.M - Ma_tk, dMg = r.gyro.estimate.M - Mg_tk;
  const Eigen::Vector3d dba = r.accel.estimate.bias_si - Ba, dbg = r.gyro.estimate.bias_si - Bg;
  Eigen::Matrix3d offa = dMa, offg = dMg;
  offa.diagonal().setZero();
  offg.diagonal().setZero();
  std::printf("vs imu_tk on %zu intervals: scale |d| accel %.2e gyro %.2e; misalignment |d| accel %.2e gyro %.2e; "
              "bias |d| accel %.2e m/s^2 gyro %.2e rad/s\n",
              r.statics.intervals.size(), dMa.diagonal().cwiseAbs().maxCoeff(), dMg.diagonal().cwiseAbs().maxCoeff(),
              offa.cwiseAbs().maxCoeff(), offg.cwiseAbs().maxCoeff(), dba.cwiseAbs().maxCoeff(), dbg.cwiseAbs().maxCoeff());
  EXPECT_LT(dMa.diagonal().cwiseAbs().maxCoeff(), 1.5e-3);
  EXPECT_LT(dMg.diagonal().cwiseAbs().maxCoeff(), 2.5e-3);
  EXPECT_LT(dba.cwiseAbs().maxCoeff(), 5e-3);
  EXPECT_LT(dbg.cwiseAbs().maxCoeff(), 5e-4);
  // Accelerometer misalignment: our accel-only fit (imu_tk's objective) and the joint one.
  calib::FieldCalibrationOptions o_acc = o;
  o_acc.joint_refinement = false;
  const auto r_acc = calib::field_calibrate(log, o_acc);
  const auto rms_on_poses = [&](const Eigen::Matrix3d& A, const Eigen::Vector3d& b) {
    double ss = 0.0;
    for (const auto& s : r.statics.intervals) ss += std::pow((A * (s.mean_accel_m_s2 - b)).norm() - 9.8016, 2);
    return std::sqrt(ss / static_cast<double>(r.statics.intervals.size()));
  };
  const double rms_ours = rms_on_poses(r_acc.accel.estimate.A, r_acc.accel.estimate.bias_si);
  const double rms_tk = rms_on_poses(Ta * Ka.asDiagonal(), Ba);
  std::printf("gravity norm over the pose means: ours (accel only) %.5f, imu_tk %.5f m/s^2\n", rms_ours, rms_tk);
  EXPECT_LE(rms_ours, rms_tk);        // our fit is the minimum of imu_tk's objective on these poses
  EXPECT_LT(rms_tk, 1.25 * rms_ours);  // and imu_tk's result lies in the same valley
  for (int i = 0; i < 3; ++i) {
    for (int j = i + 1; j < 3; ++j) {
      const double s_acc = r_acc.accel.estimate.sigma_M(i, j), s_joint = r.accel.estimate.sigma_M(i, j);
      const double d_acc = r_acc.accel.estimate.M(i, j) - Ma_tk(i, j);
      std::printf("  M_a(%d,%d): imu_tk %+.4f, accel-only %+.4f (sigma %.4f), joint %+.4f (sigma %.4f)\n", i, j,
                  Ma_tk(i, j), r_acc.accel.estimate.M(i, j), s_acc, r.accel.estimate.M(i, j), s_joint);
      EXPECT_LT(std::fabs(d_acc), 3.0 * s_acc) << i << j;  // measured: at most 1.9 sigma
      EXPECT_LT(std::fabs(dMa(i, j)), 3.0 * std::hypot(s_acc, s_joint)) << i << j;
    }
  }
  // Gyro: angles between the sensitive axes (rows of M_g), independent of the frame.
  const auto axis_angles_deg = [](const Eigen::Matrix3d& M) {
    Eigen::Vector3d a;
    for (int k = 0; k < 3; ++k) {
      const int i = k < 2 ? 0 : 1, j = k == 0 ? 1 : 2;
      a(k) = units::rad_to_deg(std::acos(M.row(i).normalized().dot(M.row(j).normalized())));
    }
    return a;
  };
  const Eigen::Vector3d ang_ours = axis_angles_deg(r.gyro.estimate.M), ang_tk = axis_angles_deg(Mg_tk);
  std::printf("gyro axis angles xy xz yz: ours %.3f %.3f %.3f, imu_tk %.3f %.3f %.3f deg\n", ang_ours(0), ang_ours(1),
              ang_ours(2), ang_tk(0), ang_tk(1), ang_tk(2));
  EXPECT_LT((ang_ours - ang_tk).cwiseAbs().maxCoeff(), 0.35);
}

TEST(FieldCalibration, AShockDuringAMoveIsFlaggedSuspect) {
  const auto o = test::field_truth(20, 3);
  auto sim = sim::simulate_imu_poses(o);
  calib::FieldCalibrationOptions fo;
  fo.accel.gravity_m_s2 = o.gravity_m_s2;
  EXPECT_FALSE(calib::field_calibrate(sim.log, fo).gyro.estimate.check.suspect);
  // A knock during the move after pose 10: 0.1 rad/s on x for 0.1 s (0.6 deg of false rotation).
  const std::size_t i0 = sim.hold_first[10] + sim.hold_count[10] + 20;
  for (std::size_t i = i0; i < i0 + 10; ++i) sim.log.gyro_rad_s[i].x() += 0.1;
  const auto r = calib::field_calibrate(sim.log, fo);
  EXPECT_TRUE(r.gyro.estimate.check.suspect) << r.gyro.estimate.check.summary;
  EXPECT_THAT(r.gyro.estimate.notes.back(), HasSubstr("a move may hold a shock"));
  fo.model_error_rad = units::deg_to_rad(1.0);
  EXPECT_FALSE(calib::field_calibrate(sim.log, fo).gyro.estimate.check.suspect) << "accepted as model error";
}

TEST(FieldCalibration, RefusesTooFewPoses) {
  const auto o = test::field_truth(6, 2);
  const auto sim = sim::simulate_imu_poses(o);
  try {
    calib::field_calibrate(sim.log);
    FAIL() << "six poses accepted";
  } catch (const GeometryError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no threshold gave enough usable static poses"));
    EXPECT_THAT(e.what(), HasSubstr("Record more static poses"));
  }
}

TEST(FieldCalibration, RefusesSaturatedAccelerometer) {
  auto o = test::field_truth(20, 3);
  o.accel_noise.range_rad_s = 9.0;  // m/s^2
  const auto sim = sim::simulate_imu_poses(o);
  try {
    calib::field_calibrate(sim.log);
    FAIL() << "saturated session accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("saturated accelerometer sample"));
  }
}

TEST(FieldCalibration, RefusesTurnsAboutTheVerticalOnly) {
  // Twelve headings, one tilt: gravity never changes direction in the body frame.
  auto o = test::field_truth(12, 4);
  o.R_nav_body.clear();
  for (int k = 0; k < 12; ++k) {
    o.R_nav_body.push_back(rotation_from_vector(Eigen::Vector3d(0, 0, 0.5 * k)) * rotation_from_vector(Eigen::Vector3d(0.3, 0.2, 0)));
  }
  const auto sim = sim::simulate_imu_poses(o);
  EXPECT_THROW(calib::field_calibrate(sim.log), GeometryError);
}
