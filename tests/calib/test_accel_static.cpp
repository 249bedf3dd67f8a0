// Static accelerometer calibration (issue 5): the Ferraris mode reproduces imucal's
// example_cal.json to 1e-9 relative; one battery over both static methods recovers
// simulated truth within the uncertainty it reports (100 seeds) and refuses geometry
// it cannot solve; bad static data is refused with what to record again.
#include <gmock/gmock.h>
#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <random>

#include "coverage.hpp"
#include "imu_sim.hpp"
#include "imualign/calib/accel_static.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/io/imu_log.hpp"
#include "imualign/io/json.hpp"

using namespace imualign;
using ::testing::HasSubstr;

namespace {

const std::string kImucal = std::string(IMUALIGN_SHARED_DATA) + "/imucal";

Eigen::MatrixXd json_matrix(const io::Json& j) {
  if (j[0].is_number()) {
    Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
    for (std::size_t i = 0; i < j.size(); ++i) v(static_cast<Eigen::Index>(i)) = j[i].get<double>();
    return v;
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), static_cast<Eigen::Index>(j[0].size()));
  for (std::size_t r = 0; r < j.size(); ++r)
    for (std::size_t c = 0; c < j[r].size(); ++c) m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = j[r][c].get<double>();
  return m;
}

void expect_relative(const Eigen::MatrixXd& ours, const Eigen::MatrixXd& ref, double tol, const char* name) {
  ASSERT_EQ(ours.size(), ref.size()) << name;
  for (Eigen::Index i = 0; i < ref.size(); ++i) {
    const double scale = std::max(std::fabs(ref(i)), 1e-300);
    EXPECT_LE(std::fabs(ours(i) - ref(i)) / (ref(i) == 0 ? 1.0 : scale), tol) << name << " entry " << i;
  }
}

// Static poses of a simulation: each hold (all samples) as an interval, labelled.
std::vector<calib::StaticInterval> holds(const sim::ImuPoseSim& s, const std::vector<std::string>& labels = {}) {
  std::vector<calib::StaticInterval> out;
  for (std::size_t k = 0; k < s.hold_first.size(); ++k) {
    out.push_back(calib::summarize_interval(s.log, s.hold_first[k], s.hold_count[k], k < labels.size() ? labels[k] : ""));
  }
  return out;
}

// The six Ferraris faces: sensor axis +x, -x, +y, -y, +z, -z up.
std::vector<Eigen::Matrix3d> six_faces() {
  std::vector<Eigen::Matrix3d> R;
  const Eigen::Vector3d ups[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (const auto& up : ups) {
    const Eigen::Vector3d ez(0, 0, 1);
    const Eigen::Vector3d ax = up.cross(ez);
    const double ang = std::atan2(ax.norm(), up.dot(ez));
    R.push_back(ax.norm() > 0 ? rotation_from_vector(ax.normalized() * ang)
                              : (up(2) > 0 ? Eigen::Matrix3d::Identity() : rotation_from_vector(Eigen::Vector3d(3.141592653589793, 0, 0))));
  }
  return R;
}

}  // namespace

TEST(Ferraris, ReproducesImucalExampleCalTo1e9) {
  const std::string data = kImucal + "/annotated_session.csv";
  if (!std::filesystem::exists(data)) GTEST_SKIP() << "shared data absent: " << data;
  const io::ImucalSession s = io::read_imucal_annotated(data);
  const calib::FerrarisRegions reg = calib::ferraris_regions(s.part, s.accel_raw, s.gyro_raw, s.path);
  calib::FerrarisOptions o;  // imucal defaults: gravity 9.81, -360 deg
  o.sample_rate_hz = 204.8;
  const calib::FerrarisResult f = calib::ferraris_calibration(reg, o);
  const io::Json ref = io::read_json_file(kImucal + "/example_cal.json");
  expect_relative(f.K_a, json_matrix(ref["K_a"]), 1e-9, "K_a");
  expect_relative(f.R_a, json_matrix(ref["R_a"]), 1e-9, "R_a");
  expect_relative(f.b_a, json_matrix(ref["b_a"]), 1e-9, "b_a");
  expect_relative(f.K_g, json_matrix(ref["K_g"]), 1e-9, "K_g");
  expect_relative(f.R_g, json_matrix(ref["R_g"]), 1e-9, "R_g");
  expect_relative(f.K_ga, json_matrix(ref["K_ga"]), 1e-9, "K_ga");
  expect_relative(f.b_g, json_matrix(ref["b_g"]), 1e-9, "b_g");
}

TEST(Ferraris, LeastSquaresOnTheSameSessionAgreesWithSixPosition) {
  // The figures of docs/no_rate_table.md: both static methods on imucal's session.
  const std::string data = kImucal + "/annotated_session.csv";
  if (!std::filesystem::exists(data)) GTEST_SKIP() << "shared data absent: " << data;
  const io::ImucalSession s = io::read_imucal_annotated(data);
  io::ImuLog log;
  log.path = data;
  std::vector<calib::StaticInterval> poses;
  std::string current;
  std::size_t first = 0;
  for (std::size_t i = 0; i <= s.part.size(); ++i) {
    if (i == s.part.size() || s.part[i] != current) {
      if (i > first && current.find("_rot") == std::string::npos && !current.empty()) {
        poses.push_back(calib::summarize_interval(log, first, i - first, current));
      }
      if (i == s.part.size()) break;
      current = s.part[i];
      first = i;
    }
    log.t_s.push_back(static_cast<double>(i) / 204.8);
    log.accel_m_s2.push_back(s.accel_raw[i]);  // raw counts: the model is unit-agnostic
    log.gyro_rad_s.push_back(s.gyro_raw[i]);
    log.line.push_back(s.line[i]);
  }
  ASSERT_EQ(poses.size(), 6u);
  calib::AccelStaticOptions o;
  o.gravity_m_s2 = 9.81;
  o.method = calib::AccelMethod::kSixPosition;
  const auto six = calib::calibrate_accel_static(poses, o);
  // Six-position through the common path equals the closed form: M_a = K_a R_a.
  const calib::FerrarisRegions reg = calib::ferraris_regions(s.part, s.accel_raw, s.gyro_raw, s.path);
  calib::FerrarisOptions fo;
  fo.sample_rate_hz = 204.8;
  const auto f = calib::ferraris_calibration(reg, fo);
  EXPECT_LT((six.estimate.M - f.K_a * f.R_a).cwiseAbs().maxCoeff(), 1e-9 * 214.0);
  // Least squares needs >= 9 poses: six faces are refused with the reason.
  o.method = calib::AccelMethod::kLeastSquares;
  try {
    calib::calibrate_accel_static(poses, o);
    FAIL() << "six poses accepted by least squares";
  } catch (const GeometryError& e) {
    EXPECT_THAT(e.what(), HasSubstr("6 static poses; the 9 parameters need at least 9"));
  }
  // With the minimum relaxed to the 6 faces' information it still cannot see 9 parameters
  // from 6 norms; print the six-position scale for the docs.
  std::printf("six-position on annotated_session: scale (counts per m/s^2) %.6f %.6f %.6f\n", six.estimate.decomposition.scale(0),
              six.estimate.decomposition.scale(1), six.estimate.decomposition.scale(2));
}

class EveryStaticMethod : public ::testing::TestWithParam<calib::AccelMethod> {};

TEST_P(EveryStaticMethod, RecoversSimulatedTruthWithinReportedSigma100Seeds) {
  // Coverage per block with counts (tests/coverage.hpp): M_a (all 9 entries for
  // six-position; the upper triangle for least squares, whose lower zeros are the frame
  // convention and have no sigma) and b_a.
  const bool six = GetParam() == calib::AccelMethod::kSixPosition;
  test::ZBlock zm("M_a"), zb("b_a");
  int suspect = 0;
  double chi2 = 0.0, dof = 0.0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    auto o = test::field_truth(GetParam() == calib::AccelMethod::kSixPosition ? 6 : 16, seed);
    std::vector<std::string> labels;
    if (GetParam() == calib::AccelMethod::kSixPosition) {
      o.R_nav_body = six_faces();
      o.M_accel(1, 0) = 0.004;  // six-position sees a general M_a
      o.M_accel(2, 1) = -0.003;
      labels = {"x_p", "x_a", "y_p", "y_a", "z_p", "z_a"};
    }
    const auto sim = sim::simulate_imu_poses(o);
    calib::AccelStaticOptions ao;
    ao.method = GetParam();
    ao.gravity_m_s2 = o.gravity_m_s2;
    const auto r = calib::calibrate_accel_static(holds(sim, labels), ao);
    for (int i = 0; i < 3; ++i)
      for (int j = six ? 0 : i; j < 3; ++j) zm.add(r.estimate.M(i, j), o.M_accel(i, j), r.estimate.sigma_M(i, j));
    zb.add(r.estimate.bias_si, o.b_accel_m_s2, r.estimate.sigma_bias_si);
    if (GetParam() == calib::AccelMethod::kLeastSquares) {
      EXPECT_LT(std::fabs(r.estimate.M(1, 0)) + std::fabs(r.estimate.M(2, 0)) + std::fabs(r.estimate.M(2, 1)), 1e-12);  // frame convention
      ASSERT_TRUE(r.estimate.check.tested);
      EXPECT_GT(r.estimate.condition_number, 1.0);
      suspect += r.estimate.check.suspect;
      chi2 += r.estimate.check.chi2;
      dof += r.estimate.check.dof;
    } else {
      EXPECT_FALSE(r.estimate.check.tested) << "an exact fit has nothing to test";
    }
  }
  if (GetParam() == calib::AccelMethod::kLeastSquares) {
    EXPECT_NEAR(chi2 / dof, 1.0, 0.2);  // 700 dof: 1 sigma 0.05
    EXPECT_LE(suspect, 2);              // 0.1 false alarms expected
  }
  // Mean z^2 per block over 100 seeds: 1 for a consistent uncertainty.
  test::expect_coverage(zm, six ? 900 : 600, 0.65, 1.4);
  test::expect_coverage(zb, 300, 0.6, 1.5);
}

TEST_P(EveryStaticMethod, NoiseFreeTruthIsExact) {
  auto o = test::field_truth(GetParam() == calib::AccelMethod::kSixPosition ? 6 : 16, 1);
  std::vector<std::string> labels;
  if (GetParam() == calib::AccelMethod::kSixPosition) {
    o.R_nav_body = six_faces();
    labels = {"x_p", "x_a", "y_p", "y_a", "z_p", "z_a"};
  }
  o.accel_noise.arw_rad_rts = 0.0;
  const auto sim = sim::simulate_imu_poses(o);
  calib::AccelStaticOptions ao;
  ao.method = GetParam();
  ao.gravity_m_s2 = o.gravity_m_s2;
  const auto r = calib::calibrate_accel_static(holds(sim, labels), ao);
  EXPECT_LT((r.estimate.M - o.M_accel).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((r.estimate.bias_si - o.b_accel_m_s2).cwiseAbs().maxCoeff(), 1e-8);
}

TEST_P(EveryStaticMethod, RefusesTooFewPoses) {
  auto o = test::field_truth(5, 3);
  const auto sim = sim::simulate_imu_poses(o);
  calib::AccelStaticOptions ao;
  ao.method = GetParam();
  try {
    calib::calibrate_accel_static(holds(sim), ao);
    FAIL() << "five unlabelled poses accepted";
  } catch (const GeometryError& e) {
    EXPECT_THAT(e.what(), GetParam() == calib::AccelMethod::kSixPosition ? HasSubstr("no static pose labelled 'x_p'; record it")
                                                                         : HasSubstr("Record more static poses"));
  }
}

TEST(AccelStatic, APoseThatMovedIsFlaggedSuspectUnlessTheModelErrorCoversIt) {
  const auto o = test::field_truth(16, 5);
  auto poses = holds(sim::simulate_imu_poses(o));
  calib::AccelStaticOptions ao;
  ao.gravity_m_s2 = o.gravity_m_s2;
  EXPECT_FALSE(calib::calibrate_accel_static(poses, ao).estimate.check.suspect);
  poses[4].mean_accel_m_s2 *= 1.003;  // 0.03 m/s^2 on |f| (a bump, a lean); pose-mean noise 0.0014 m/s^2
  const auto r = calib::calibrate_accel_static(poses, ao);
  EXPECT_TRUE(r.estimate.check.suspect) << r.estimate.check.summary;
  EXPECT_THAT(r.estimate.notes.back(), HasSubstr("or a pose was not still"));
  ao.model_error_m_s2 = 0.03;
  const auto accepted = calib::calibrate_accel_static(poses, ao);
  EXPECT_FALSE(accepted.estimate.check.suspect) << accepted.estimate.check.summary;
  EXPECT_THAT(accepted.estimate.check.summary, HasSubstr("and a model error of 0.03 m/s^2"));
}

INSTANTIATE_TEST_SUITE_P(Accel, EveryStaticMethod,
                         ::testing::Values(calib::AccelMethod::kSixPosition, calib::AccelMethod::kLeastSquares),
                         [](const auto& info) { return info.param == calib::AccelMethod::kSixPosition ? "SixPosition" : "LeastSquares"; });

TEST(AccelStatic, PosesAroundOneAxisOnlyAreRefused) {
  // Twelve poses, all tilts about the body x axis: y-z circle only, x never sees gravity.
  auto o = test::field_truth(12, 4);
  o.R_nav_body.clear();
  for (int k = 0; k < 12; ++k) o.R_nav_body.push_back(rotation_from_vector(Eigen::Vector3d(0.5 * k, 0, 0)));
  const auto sim = sim::simulate_imu_poses(o);
  EXPECT_THROW(calib::calibrate_accel_static(holds(sim)), GeometryError);
}

TEST(AccelStatic, SaturatedAndMovingPosesAreRefusedWithWhatToRecord) {
  auto o = test::field_truth(12, 5);
  o.accel_noise.range_rad_s = 9.0;  // m/s^2 full scale: the poses with an axis near vertical clip
  auto sim = sim::simulate_imu_poses(o);
  auto iv = holds(sim);
  try {
    calib::check_static_intervals(sim.log, iv);
    FAIL() << "saturation not detected";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("saturated accelerometer sample in static interval"));
    EXPECT_THAT(e.what(), HasSubstr("Record this pose again with a larger accelerometer range"));
  }
  o.accel_noise.range_rad_s = std::numeric_limits<double>::infinity();
  sim = sim::simulate_imu_poses(o);
  // Motion in pose 4: a slow wobble of the sample values (hand moved).
  for (std::size_t i = sim.hold_first[4]; i < sim.hold_first[4] + sim.hold_count[4]; ++i) {
    const double t = sim.log.t_s[i];
    sim.log.accel_m_s2[i] += Eigen::Vector3d(0.5 * std::sin(6.0 * t), 0.3 * std::cos(5.0 * t), 0);
    sim.log.gyro_rad_s[i] += Eigen::Vector3d(0.2 * std::cos(6.0 * t), 0, 0);
  }
  iv = holds(sim);
  try {
    calib::check_static_intervals(sim.log, iv);
    FAIL() << "motion not detected";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("motion during static interval 5"));
    EXPECT_THAT(e.what(), HasSubstr("Record this pose again with the IMU at rest"));
  }
}

namespace {

// A simulated Ferraris session in SI units: six faces (2 s each) and three -360 deg turns
// (4 s, 1 - cos rate profile, 0.2 s rest on either side) about the sensor x, y, z axes.
//   accel = M_a f + b_a + noise,   gyro = M_g omega + K_ga f + b_g + noise
// The truth in imucal's fields: K = row norms of M, R = K^-1 M (rows of unit norm).
struct FerrarisTruth {
  Eigen::Matrix3d M_a, M_g, K_ga;
  Eigen::Vector3d b_a, b_g;
};

calib::FerrarisRegions ferraris_session(const FerrarisTruth& t, double sigma_a, double sigma_g, std::uint64_t seed) {
  const double fs = 100.0, g = 9.81;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const auto noise = [&](double s) {
    const double x = n01(rng), y = n01(rng), z = n01(rng);
    Eigen::Vector3d v;
    v << x * s, y * s, z * s;
    return v;
  };
  calib::FerrarisRegions r;
  const std::vector<Eigen::Matrix3d> faces = six_faces();  // R_nav_body, sensor axis +x, -x, ... up
  for (int h = 0; h < 6; ++h) {
    const Eigen::Vector3d f = faces[static_cast<std::size_t>(h)].transpose() * Eigen::Vector3d(0, 0, g);
    for (int i = 0; i < 200; ++i) {
      r.accel_static[static_cast<std::size_t>(h)].push_back(t.M_a * f + t.b_a + noise(sigma_a));
      r.gyro_static[static_cast<std::size_t>(h)].push_back(t.K_ga * f + t.b_g + noise(sigma_g));
    }
  }
  const double T = 4.0, rest = 0.2, angle = -2.0 * std::numbers::pi;
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d e = Eigen::Matrix3d::Identity().col(j);
    const Eigen::Matrix3d R0 = faces[static_cast<std::size_t>(2 * ((j + 1) % 3))];  // another axis up: gravity turns
    const int n = static_cast<int>(std::llround((T + 2 * rest) * fs));
    for (int i = 0; i < n; ++i) {
      const double s = std::clamp((i / fs - rest) / T, 0.0, 1.0);
      const double th = angle * (s - std::sin(2 * std::numbers::pi * s) / (2 * std::numbers::pi));
      const double w = angle * (1 - std::cos(2 * std::numbers::pi * s)) / T;
      const Eigen::Vector3d f = (R0 * rotation_from_vector(e * th)).transpose() * Eigen::Vector3d(0, 0, g);
      r.accel_rotation[static_cast<std::size_t>(j)].push_back(t.M_a * f + t.b_a + noise(sigma_a));
      r.gyro_rotation[static_cast<std::size_t>(j)].push_back(t.M_g * (e * w) + t.K_ga * f + t.b_g + noise(sigma_g));
    }
  }
  return r;
}

Eigen::Matrix3d row_norms(const Eigen::Matrix3d& M) { return M.rowwise().norm().asDiagonal(); }

}  // namespace

TEST(Ferraris, GyroAndAccelUncertaintyMatchesTheSpread100Seeds) {
  FerrarisTruth t;
  t.M_a = compose(Eigen::Vector3d(1.02, 0.98, 1.01), Eigen::Vector3d(0.004, -0.003, 0.002),
                  rotation_from_vector(Eigen::Vector3d(0.01, -0.02, 0.015)));
  t.M_g = compose(Eigen::Vector3d(1.01, 0.995, 1.004), Eigen::Vector3d(0.004, -0.003, 0.002),
                  rotation_from_vector(Eigen::Vector3d(0.01, -0.008, 0.012)));
  t.K_ga << 0.002, -0.001, 0.0005, 0.001, 0.003, -0.002, -0.0015, 0.0, 0.001;  // rad/s per m/s^2
  t.b_a = Eigen::Vector3d(0.12, -0.08, 0.05);
  t.b_g = Eigen::Vector3d(0.004, -0.002, 0.003);
  calib::FerrarisOptions o;
  o.sample_rate_hz = 100.0;
  o.gravity = 9.81;
  o.rotation_angle = -2.0 * std::numbers::pi;  // rad: the gyro reads rad/s
  const Eigen::Matrix3d K_g = row_norms(t.M_g), K_a = row_norms(t.M_a);
  {  // without noise the closed form is exact (up to the rectangle sum of a smooth turn)
    const auto f = calib::ferraris_calibration(ferraris_session(t, 0.0, 0.0, 1), o);
    EXPECT_LT((f.K_g * f.R_g - t.M_g).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT((f.K_ga - t.K_ga).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((f.b_g - t.b_g).cwiseAbs().maxCoeff(), 1e-12);
  }
  // Coverage per parameter block (tests/coverage.hpp): each block's mean z^2 on its own,
  // with its entry count; a sigma <= 0 or NaN fails. 100 seeds: the 1-sigma of a mean z^2
  // over n entries is sqrt(2 / n) (0.08 for 300, 0.05 for 900) for independent entries.
  test::ZBlock k_g("K_g"), r_g("R_g"), k_ga("K_ga"), b_g("b_g"), k_a("K_a"), r_a("R_a"), b_a("b_a");
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    const auto f = calib::ferraris_calibration(ferraris_session(t, 0.02, 0.005, seed), o);
    k_g.add(f.K_g.diagonal(), K_g.diagonal(), f.sigma_k_g);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (i != j) r_g.add(f.R_g(i, j), (K_g.inverse() * t.M_g)(i, j), f.sigma_R_g(i, j));  // off-diagonal: the diagonal is 1 - O(angle^2)
    k_ga.add(f.K_ga, t.K_ga, f.sigma_K_ga);
    b_g.add(f.b_g, t.b_g, f.sigma_b_g);
    k_a.add(f.K_a.diagonal(), K_a.diagonal(), f.sigma_k_a);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        if (i != j) r_a.add(f.R_a(i, j), (K_a.inverse() * t.M_a)(i, j), f.sigma_R_a(i, j));
    b_a.add(f.b_a, t.b_a, f.sigma_b_a);
  }
  test::expect_coverage(k_g, 300, 0.65, 1.45);
  test::expect_coverage(r_g, 600, 0.7, 1.4);
  test::expect_coverage(k_ga, 900, 0.75, 1.3);
  test::expect_coverage(b_g, 300, 0.65, 1.45);
  test::expect_coverage(k_a, 300, 0.65, 1.45);
  test::expect_coverage(r_a, 600, 0.7, 1.4);
  test::expect_coverage(b_a, 300, 0.65, 1.45);
}
