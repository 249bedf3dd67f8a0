// One battery over every rate-table method (issue 2, point 1): noise-free simulated data
// is recovered to 1e-9, with and without Earth rate; geometry that cannot determine M is
// refused with a message that names what is missing.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <cmath>
#include <random>

#include "imualign/calib/rate_table_session.hpp"
#include "imualign/core/decomposition.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "sim_log.hpp"

using namespace imualign;
using calib::RateTableMethod;
using ::testing::HasSubstr;

namespace {

sim::GyroSimOptions noise_free_truth() {
  sim::GyroSimOptions o;
  o.sample_rate_hz = 200;
  o.truth.M = compose(Eigen::Vector3d(1.003, 0.998, 1.0007), Eigen::Vector3d(0.0012, -0.0008, 0.0005),
                      rotation_from_vector(Eigen::Vector3d(0.011, -0.017, 0.023)));
  o.truth.b_rad_s = Eigen::Vector3d(0.004, -0.002, 0.003);
  return o;
}

// Six-position schedule plus a static step, so that the single-axis method has its bias.
sim::RateTableSchedule schedule_with_static() {
  auto s = test::six_position(100.0, 5.0);
  sim::ScheduleStep st;
  st.rate_rad_s = 0.0;
  st.dwell_s = 5.0;
  st.label = "static";
  s.steps.insert(s.steps.begin(), st);
  return s;
}

class EveryMethod : public ::testing::TestWithParam<RateTableMethod> {};

}  // namespace

TEST_P(EveryMethod, RecoversNoiseFreeTruthTo1e9) {
  const auto schedule = schedule_with_static();
  const auto o = noise_free_truth();
  const auto log = test::simulate_log(schedule, o);
  calib::RateTableSessionOptions opt;
  opt.calibration.method = GetParam();
  const auto s = calib::calibrate_rate_table_log(log, schedule, opt);
  EXPECT_LT((s.result.estimate.M - o.truth.M).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((s.result.estimate.bias_si - o.truth.b_rad_s).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((s.result.estimate.A * o.truth.M - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-9);
  for (const auto& r : s.result.residuals) EXPECT_LT(r.residual_rad_s.norm(), 1e-9) << r.label;
}

TEST_P(EveryMethod, RecoversWithEarthRateCompensated) {
  auto schedule = schedule_with_static();
  schedule.earth.enabled = true;
  schedule.earth.latitude_rad = units::deg_to_rad(48.0);
  schedule.earth.R_enu_global_initial = rotation_from_vector(Eigen::Vector3d(0.1, -0.2, 0.7));
  const auto o = noise_free_truth();
  const auto log = test::simulate_log(schedule, o);
  calib::RateTableSessionOptions opt;
  opt.calibration.method = GetParam();
  opt.segmentation.earth_rate = true;
  const auto s = calib::calibrate_rate_table_log(log, schedule, opt);
  EXPECT_LT((s.result.estimate.M - o.truth.M).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((s.result.estimate.bias_si - o.truth.b_rad_s).cwiseAbs().maxCoeff(), 1e-9);
  // Without compensation the same data gives errors of the order of Earth rate / table rate.
  opt.segmentation.earth_rate = false;
  const auto u = calib::calibrate_rate_table_log(log, schedule, opt);
  const double err = std::max((u.result.estimate.M - o.truth.M).cwiseAbs().maxCoeff(),
                              (u.result.estimate.bias_si - o.truth.b_rad_s).cwiseAbs().maxCoeff() / units::dps_to_rad_s(100));
  EXPECT_GT(err, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(RateTable, EveryMethod,
                         ::testing::Values(RateTableMethod::kSingleAxis, RateTableMethod::kOppositePairs,
                                           RateTableMethod::kLeastSquares),
                         [](const auto& info) {
                           std::string n = calib::method_name(info.param);
                           n.erase(std::remove(n.begin(), n.end(), '-'), n.end());
                           return n;
                         });

TEST(RateTable, ArticleColumnMethodIsExactOnAxisAlignedRates) {
  // (E19-E27): rotating about global axis j at w, column j of M = G / w (no bias).
  std::vector<calib::Segment> segs(3);
  Eigen::Matrix3d M;
  M << 1.01, 0.02, -0.01, -0.015, 0.99, 0.03, 0.005, -0.02, 1.02;
  const double w = units::dps_to_rad_s(100);
  for (int j = 0; j < 3; ++j) {
    segs[static_cast<std::size_t>(j)].omega_global_rad_s = w * Eigen::Vector3d::Unit(j);
    segs[static_cast<std::size_t>(j)].mean_measured_rad_s = M * segs[static_cast<std::size_t>(j)].omega_global_rad_s;
    segs[static_cast<std::size_t>(j)].label = std::to_string(j);
  }
  calib::RateTableOptions o;
  o.method = RateTableMethod::kSingleAxis;
  const auto r = calib::calibrate_rate_table(segs, o);
  for (int j = 0; j < 3; ++j) EXPECT_LT((r.estimate.M.col(j) - segs[static_cast<std::size_t>(j)].mean_measured_rad_s / w).norm(), 1e-15);
  EXPECT_THAT(r.estimate.notes.front(), HasSubstr("bias is not estimated"));
}

TEST(RateTable, OppositePairsMatchArticleFormulas) {
  // (E28-E30): M_ij = (G+ - G-) / (2 w), b = (G+ + G-) / 2, checked against the formulas directly.
  Eigen::Matrix3d M;
  M << 1.01, 0.02, -0.01, -0.015, 0.99, 0.03, 0.005, -0.02, 1.02;
  const Eigen::Vector3d b(0.01, -0.02, 0.03);
  const double w = 1.5;
  std::vector<calib::Segment> segs;
  for (int j = 0; j < 3; ++j) {
    for (double sign : {1.0, -1.0}) {
      calib::Segment s;
      s.omega_global_rad_s = sign * w * Eigen::Vector3d::Unit(j);
      s.mean_measured_rad_s = M * s.omega_global_rad_s + b;
      segs.push_back(s);
    }
  }
  // Perturb one measurement: the formula's answer moves by exactly delta / (2 w).
  segs[2].mean_measured_rad_s(0) += 1e-3;
  calib::RateTableOptions o;
  o.method = RateTableMethod::kOppositePairs;
  const auto r = calib::calibrate_rate_table(segs, o);
  EXPECT_NEAR(r.estimate.M(0, 1), M(0, 1) + 1e-3 / (2 * w), 1e-15);
  EXPECT_NEAR(r.estimate.bias_si(0), b(0) + 1e-3 / 6.0, 1e-15);  // mean of the three pair sums
}

TEST(RateTable, LeastSquaresOnGeneralAxes) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0, 1);
  Eigen::Matrix3d M = compose(Eigen::Vector3d(1.02, 0.97, 1.01), Eigen::Vector3d(0.01, -0.02, 0.015),
                              rotation_from_vector(Eigen::Vector3d(0.1, 0.2, -0.3)));
  const Eigen::Vector3d b(0.1, 0.2, -0.1);
  std::vector<calib::Segment> segs;
  for (int k = 0; k < 9; ++k) {
    calib::Segment s;
    s.omega_global_rad_s = Eigen::Vector3d(n(rng), n(rng), n(rng));
    s.mean_measured_rad_s = M * s.omega_global_rad_s + b;
    segs.push_back(s);
  }
  const auto r = calib::calibrate_rate_table(segs);
  EXPECT_LT((r.estimate.M - M).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((r.estimate.bias_si - b).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(r.dof, 5);
}

TEST(RateTable, CovarianceMatchesClosedFormForPairs) {
  // Opposite pairs with segment noise variance v: var(M_ij) = 2 v / (2 w)^2 (E28).
  std::vector<calib::Segment> segs;
  const double w = 2.0, v = 1e-6;
  for (int j = 0; j < 3; ++j) {
    for (double sign : {1.0, -1.0}) {
      calib::Segment s;
      s.omega_global_rad_s = sign * w * Eigen::Vector3d::Unit(j);
      s.mean_measured_rad_s = s.omega_global_rad_s;
      s.noise_var_rad2_s2.setConstant(v);
      segs.push_back(s);
    }
  }
  for (auto method : {RateTableMethod::kOppositePairs, RateTableMethod::kLeastSquares}) {
    calib::RateTableOptions o;
    o.method = method;
    const auto r = calib::calibrate_rate_table(segs, o);
    EXPECT_NEAR(r.estimate.sigma_M(1, 2), std::sqrt(2 * v) / (2 * w), 1e-15);
    EXPECT_NEAR(r.estimate.sigma_bias_si(0), std::sqrt(v / 6.0), 1e-15);
  }
}

TEST(RateTableGeometry, RefusesWhatCannotDetermineM) {
  const auto seg = [](Eigen::Vector3d w) {
    calib::Segment s;
    s.omega_global_rad_s = w;
    s.mean_measured_rad_s = w;
    return s;
  };
  // Coplanar: rotations about x and y only.
  std::vector<calib::Segment> xy = {seg({1, 0, 0}), seg({-1, 0, 0}), seg({0, 1, 0}), seg({0, -1, 0}), seg({0.7, 0.7, 0})};
  try {
    calib::calibrate_rate_table(xy);
    FAIL() << "coplanar rates accepted";
  } catch (const GeometryError& e) {
    EXPECT_THAT(e.what(), HasSubstr("lie in a plane"));
    EXPECT_THAT(e.what(), HasSubstr("add a step about +z or -z"));
  }
  // Too few for M and b.
  std::vector<calib::Segment> three = {seg({1, 0, 0}), seg({0, 1, 0}), seg({0, 0, 1})};
  EXPECT_THROW(calib::calibrate_rate_table(three), GeometryError);
  // Single-axis without z; pairs without -z.
  calib::RateTableOptions o;
  o.method = RateTableMethod::kSingleAxis;
  try {
    calib::calibrate_rate_table(xy, o);
    FAIL();
  } catch (const GeometryError& e) {
    EXPECT_THAT(e.what(), HasSubstr("no segment rotates about the z axis"));
  }
  o.method = RateTableMethod::kOppositePairs;
  std::vector<calib::Segment> no_minus_z = {seg({1, 0, 0}), seg({-1, 0, 0}), seg({0, 1, 0}), seg({0, -1, 0}), seg({0, 0, 1})};
  try {
    calib::calibrate_rate_table(no_minus_z, o);
    FAIL();
  } catch (const GeometryError& e) {
    EXPECT_THAT(e.what(), HasSubstr("-z"));
  }
  // Nearly parallel axes: ill-conditioned.
  std::vector<calib::Segment> near = {seg({1, 0, 0}), seg({-1, 0, 0}), seg({1, 1e-8, 0}), seg({1, 0, 1e-8}), seg({0, 0, 0})};
  EXPECT_THROW(calib::calibrate_rate_table(near), GeometryError);
}

TEST(RateTableDisturbances, TableAxisMisalignmentIsAbsorbedIntoM) {
  // The calibration trusts the table's axes: with actual axes R * commanded, the estimate
  // is M R exactly (noise-free), i.e. the table's error becomes the IMU's misalignment.
  const auto schedule = test::six_position(100.0, 5.0);
  auto o = noise_free_truth();
  o.R_actual_commanded = rotation_from_vector(Eigen::Vector3d(0.002, -0.001, 0.003));
  const auto s = calib::calibrate_rate_table_log(test::simulate_log(schedule, o), schedule);
  EXPECT_LT((s.result.estimate.M - o.truth.M * o.R_actual_commanded).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(RateTableDisturbances, VibrationAveragesOutOverWholeCycles) {
  // 10 Hz vibration, 5 s windows starting at whole seconds: every window holds 50 whole
  // cycles plus one sample at the same phase, so the vibration adds the same vector to
  // every window mean; that goes into the bias and M stays exact. At 10.1 Hz it does not.
  const auto schedule = test::six_position(100.0, 5.0);
  auto o = noise_free_truth();
  o.vibration_amplitude_rad_s = units::dps_to_rad_s(1.0) * Eigen::Vector3d(1.0, 0.5, 2.0);
  o.vibration_hz = 10.0;
  auto s = calib::calibrate_rate_table_log(test::simulate_log(schedule, o), schedule);
  EXPECT_LT((s.result.estimate.M - o.truth.M).cwiseAbs().maxCoeff(), 1e-9);
  o.vibration_hz = 10.1;
  s = calib::calibrate_rate_table_log(test::simulate_log(schedule, o), schedule);
  EXPECT_GT((s.result.estimate.M - o.truth.M).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(RateTableHonesty, DisturbedSegmentIsFlaggedSuspect) {
  // Twelve segments (each axis twice), noise known; one segment bumped by 20 sigma.
  std::vector<calib::Segment> segs;
  const double w = 1.0, v = 1e-10;
  for (int rep = 0; rep < 2; ++rep) {
    for (int j = 0; j < 3; ++j) {
      for (double sign : {1.0, -1.0}) {
        calib::Segment s;
        s.omega_global_rad_s = sign * w * Eigen::Vector3d::Unit(j);
        s.mean_measured_rad_s = s.omega_global_rad_s;
        s.noise_var_rad2_s2.setConstant(v);
        segs.push_back(s);
      }
    }
  }
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0, std::sqrt(v));
  for (auto& s : segs) s.mean_measured_rad_s += Eigen::Vector3d(n(rng), n(rng), n(rng));
  const auto clean = calib::calibrate_rate_table(segs);
  EXPECT_FALSE(clean.suspect());
  EXPECT_EQ(clean.dof, 8);
  segs[7].mean_measured_rad_s(1) += 20 * std::sqrt(v);
  const auto bumped = calib::calibrate_rate_table(segs);
  EXPECT_TRUE(bumped.suspect());
  EXPECT_LT(bumped.chi2_p_value(1), 1e-3);
  EXPECT_GT(bumped.chi2_p_value(0), 1e-3);
  EXPECT_THAT(bumped.estimate.notes.back(), HasSubstr("SUSPECT: the residuals on gyro y"));
}
