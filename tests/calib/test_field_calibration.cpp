// Field calibration without equipment (Tedaldi et al. 2014; issue 5): simulated truth is
// recovered within the reported uncertainty over 100 seeds; on the RealSense T265 log of
// ../shared/data/imu_tk_t265 it runs with no hand-tuned constants and is no worse than
// imu_tk's published result applied to the same data; bad sessions are refused.
#include <gmock/gmock.h>
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <random>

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

// Issue 13 item 6: a low-noise accelerometer (0.003 m/s^2 per sample) whose initial 20 s
// rest is quieter than its 38 later, hand-held poses: each later hold gets extra white
// "vibration" noise of 0.3 to 1.6 times the sensor's (seeded), so at the strictest
// threshold (2 x the rest's variance) only about half the holds count as static. The
// user gives the rest (init_static_s, imu_tk's protocol), which is where the issue arose.
sim::ImuPoseSim quiet_rest_session(std::uint64_t seed, sim::ImuPoseSimOptions& o) {
  o = test::field_truth(39, seed);
  o.first_hold_s = 20.0;
  o.accel_noise.arw_rad_rts = 0.0003;
  auto sim = sim::simulate_imu_poses(o);
  std::mt19937_64 rng(seed * 7919 + 17);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> c(0.3, 1.6);
  for (std::size_t p = 1; p < sim.hold_first.size(); ++p) {
    const double s = c(rng) * 0.003;
    for (std::size_t i = sim.hold_first[p]; i < sim.hold_first[p] + sim.hold_count[p]; ++i)
      sim.log.accel_m_s2[i] += s * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
  }
  return sim;
}

TEST(FieldCalibration, ThresholdKeepsTheMostConsistentPosesWhenTheRestIsQuieter) {
  test::ZBlock za("M_a");
  double ss_new = 0.0, ss_strict = 0.0, worst_z = 0.0;
  int lowest_cost_strictest = 0;
  const int seeds = 10;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    sim::ImuPoseSimOptions o;
    const auto sim = quiet_rest_session(seed, o);
    calib::FieldCalibrationOptions fo;
    fo.accel.gravity_m_s2 = o.gravity_m_s2;
    fo.statics.init_static_s = o.first_hold_s;
    const auto r = calib::field_calibrate(sim.log, fo);
    calib::FieldCalibrationOptions strict = fo;
    strict.statics.threshold_multiplier = 2.0;
    const auto rs = calib::field_calibrate(sim.log, strict);
    // The old rule (lowest rms of |f| - g) and where it would have gone.
    double best = 1e300, best_m = 0.0;
    for (const auto& t : r.trials)
      if (t.rms_norm_error_m_s2 < best) best = t.rms_norm_error_m_s2, best_m = t.multiplier;
    lowest_cost_strictest += best_m == 2.0;
    std::printf("seed %d: chosen x%g poses %s; strictest x2 %s; lowest cost at x%g\n", static_cast<int>(seed),
                r.statics.threshold_multiplier, r.poses.summary().c_str(), rs.poses.summary().c_str(), best_m);
    EXPECT_GE(r.poses.kept, 37) << "seed " << seed << ": " << r.poses.summary();
    EXPECT_EQ(r.poses.found, r.poses.kept + r.poses.too_short + r.poses.not_static + r.poses.inconsistent);
    EXPECT_LT(rs.statics.intervals.size(), 30u) << "the strictest threshold should lose poses in this session";
    // At the strictest threshold the lost holds are accounted for (too short or not static enough).
    EXPECT_GE(rs.poses.found, 37) << rs.poses.summary();
    EXPECT_GT(rs.poses.too_short + rs.poses.not_static, 10) << rs.poses.summary();
    ss_new += (r.accel.estimate.M - o.M_accel).squaredNorm();
    ss_strict += (rs.accel.estimate.M - o.M_accel).squaredNorm();
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) {
        za.add(r.accel.estimate.M(i, j), o.M_accel(i, j), r.accel.estimate.sigma_M(i, j));
        worst_z = std::max(worst_z, std::fabs(r.accel.estimate.M(i, j) - o.M_accel(i, j)) / r.accel.estimate.sigma_M(i, j));
      }
  }
  std::printf("M_a rms error over %d seeds: chosen %.3g, strictest %.3g; lowest cost at the strictest in %d; worst |z| %.2f\n",
              seeds, std::sqrt(ss_new / seeds), std::sqrt(ss_strict / seeds), lowest_cost_strictest, worst_z);
  EXPECT_LT(ss_new, ss_strict);
  EXPECT_LT(worst_z, 3.5);  // within its reported 3 sigma (60 entries: one beyond 3.5 has p 0.03)
  test::expect_coverage(za, 6 * seeds, 0.5, 1.8);
}

// A pose that leans (its accelerometer reads 0.3 % high, 20 times its noise) is dropped as
// residual inconsistent, and the estimate is better without it; with pose_p_value 0 it is kept.
TEST(FieldCalibration, APoseInconsistentWithTheNoiseIsDroppedAndReported) {
  for (int poses : {20, 39}) {
    const auto o = test::field_truth(poses, 8);
    auto sim = sim::simulate_imu_poses(o);
    const std::size_t bad = 7;
    for (std::size_t i = sim.hold_first[bad]; i < sim.hold_first[bad] + sim.hold_count[bad]; ++i)
      sim.log.accel_m_s2[i] = o.b_accel_m_s2 + 1.003 * (sim.log.accel_m_s2[i] - o.b_accel_m_s2);
    calib::FieldCalibrationOptions fo;
    fo.accel.gravity_m_s2 = o.gravity_m_s2;
    const auto r = calib::field_calibrate(sim.log, fo);
    fo.pose_p_value = 0.0;
    const auto keep_all = calib::field_calibrate(sim.log, fo);
    std::printf("%d poses, one leaning: %s; M_a error %.3g (all kept: %.3g)\n", poses, r.poses.summary().c_str(),
                (r.accel.estimate.M - o.M_accel).norm(), (keep_all.accel.estimate.M - o.M_accel).norm());
    EXPECT_EQ(r.poses.inconsistent, 1) << r.poses.summary();
    EXPECT_EQ(r.poses.kept, poses - 1);
    ASSERT_EQ(r.poses.dropped.size(), 1u);
    EXPECT_EQ(r.poses.dropped[0].reason, "residual inconsistent");
    EXPECT_GE(r.poses.dropped[0].t_begin_s, sim.log.t_s[sim.hold_first[bad]] - 0.5);
    EXPECT_LE(r.poses.dropped[0].t_end_s, sim.log.t_s[sim.hold_first[bad] + sim.hold_count[bad] - 1] + 0.5);
    EXPECT_EQ(keep_all.poses.inconsistent, 0);
    EXPECT_TRUE(keep_all.accel.estimate.check.suspect);
    EXPECT_FALSE(r.accel.estimate.check.suspect) << r.accel.estimate.check.summary;
    EXPECT_LT((r.accel.estimate.M - o.M_accel).norm(), (keep_all.accel.estimate.M - o.M_accel).norm());
  }
}

// Issue 13 item 6, gyro bias drift: 39 poses over 117 s with a T265-like gyro (1.4e-3
// rad/s per sample at 100 Hz, so 1e-4 rad/s per 2 s pose mean) whose bias random-walks
// (K = 5e-5 rad/s/sqrt(s) per axis, seeded: about 5e-4 rad/s over the session). The truth
// is known per sample. The reported bias sigma is that of the bias at a time of the
// session (docs/math.md E66), so z^2 = mean over the samples of (b(t) - b_hat)^2 / sigma^2.
struct DriftSession {
  sim::ImuPoseSimOptions o;
  sim::ImuPoseSim sim;
  std::vector<Eigen::Vector3d> bias;  // true bias per sample
};
DriftSession drift_session(std::uint64_t seed, double rrw_rad_s_rts) {
  DriftSession d;
  d.o = test::field_truth(39, seed);
  d.o.gyro_noise.arw_rad_rts = 1.4e-4;
  d.sim = sim::simulate_imu_poses(d.o);
  std::mt19937_64 rng(seed * 104729 + 5);
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  const double step = rrw_rad_s_rts * std::sqrt(d.sim.log.sample_interval_s);
  for (auto& g : d.sim.log.gyro_rad_s) {
    g += w;
    d.bias.push_back(d.o.gyro.b_rad_s + w);
    w += step * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
  }
  return d;
}

TEST(FieldCalibration, GyroBiasDriftIsInItsSigmaAndFlagged) {
  const int seeds = 30;
  double z2 = 0.0, z2_white = 0.0, spread = 0.0;
  int flagged = 0, modelled = 0, n = 0;
  test::ZBlock zg("M_g drift");  // the gyro's M keeps its coverage under drift (moves use the local bias)
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const auto d = drift_session(seed, 5e-5);
    calib::FieldCalibrationOptions fo;
    fo.accel.gravity_m_s2 = d.o.gravity_m_s2;
    const auto r = calib::field_calibrate(d.sim.log, fo);
    for (int a = 0; a < 3; ++a) {
      double ss = 0.0;
      for (const auto& b : d.bias) ss += std::pow(b(a) - r.gyro.estimate.bias_si(a), 2);
      ss /= static_cast<double>(d.bias.size());
      z2 += ss / std::pow(r.gyro.estimate.sigma_bias_si(a), 2);
      z2_white += ss / r.gyro.bias_var_rad2_s2(a);
      ++n;
    }
    zg.add(r.gyro.estimate.M, d.o.gyro.M, r.gyro.estimate.sigma_M);
    spread += r.gyro.bias_spread_rad_s.mean() / seeds;
    flagged += r.gyro.bias_check.suspect && r.gyro.estimate.check.suspect;
    modelled += r.gyro.drift_modelled;
    if (seed == 1) std::printf("drift seed 1: %s\n", r.gyro.estimate.check.summary.c_str());
  }
  std::printf("bias drift, %d seeds: error/sigma rms %.3f (white-noise sigma alone %.3g), interval means spread %.3g rad/s, "
              "drift modelled %d, flagged %d\n",
              seeds, std::sqrt(z2 / n), std::sqrt(z2_white / n), spread, modelled, flagged);
  EXPECT_GT(std::sqrt(z2 / n), 0.7);
  EXPECT_LT(std::sqrt(z2 / n), 1.3);
  EXPECT_GT(std::sqrt(z2_white / n), 3.0) << "the session should drift well beyond the white noise";
  EXPECT_GE(flagged, seeds - 1);
  test::expect_coverage(zg, 9 * seeds, 0.6, 1.5);
  // The same drift accepted as bias model error (1 sigma about the mean: the spread / 3) passes.
  const auto d = drift_session(1, 5e-5);
  calib::FieldCalibrationOptions fo;
  fo.accel.gravity_m_s2 = d.o.gravity_m_s2;
  fo.bias_model_error_rad_s = 3e-4;
  EXPECT_FALSE(calib::field_calibrate(d.sim.log, fo).gyro.bias_check.suspect);
}

TEST(FieldCalibration, NoDriftSessionPassesTheBiasCheckAtItsNominalRate) {
  const int seeds = 30;
  double z2 = 0.0;
  int suspect = 0, modelled = 0, n = 0;
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    const auto d = drift_session(seed, 0.0);
    calib::FieldCalibrationOptions fo;
    fo.accel.gravity_m_s2 = d.o.gravity_m_s2;
    const auto r = calib::field_calibrate(d.sim.log, fo);
    for (int a = 0; a < 3; ++a, ++n) z2 += std::pow((r.gyro.estimate.bias_si(a) - d.o.gyro.b_rad_s(a)) / r.gyro.estimate.sigma_bias_si(a), 2);
    suspect += r.gyro.estimate.check.suspect;
    modelled += r.gyro.drift_modelled;
  }
  std::printf("no drift, %d seeds: bias error/sigma rms %.3f, drift modelled %d, suspect %d\n", seeds, std::sqrt(z2 / n),
              modelled, suspect);
  EXPECT_GT(std::sqrt(z2 / n), 0.7);
  EXPECT_LT(std::sqrt(z2 / n), 1.3);
  EXPECT_LE(suspect, 2);   // about 4 in 1000 expected (move check and three bias axes at p 1e-3)
  EXPECT_LE(modelled, 8);  // 1 - 0.95^3 = 14 % of seeds expected (p 0.05 per axis): 4 of 30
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
// detector finds 43 at the same multiplier (45 before its gyro test, E67), so the interval sets are close, not identical).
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
