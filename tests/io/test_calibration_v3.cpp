// The version-3 calibration file (io/calibration_file.hpp): every field of an
// ImuCalibration survives a write and a read; bad files are refused with their JSON path.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "imualign/core/decomposition.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/io/calibration_file.hpp"

using namespace imualign;
using ::testing::HasSubstr;

namespace {

TriadEstimate random_estimate(SensorKind kind, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  TriadEstimate e;
  e.kind = kind;
  e.M = compose(Eigen::Vector3d(1.0 + 1e-3 * n(rng), 1.0 + 1e-3 * n(rng), 1.0 + 1e-3 * n(rng)),
                Eigen::Vector3d(1e-3 * n(rng), 1e-3 * n(rng), 1e-3 * n(rng)),
                rotation_from_vector(Eigen::Vector3d(1e-2 * n(rng), 1e-2 * n(rng), 1e-2 * n(rng))));
  e.bias_si = Eigen::Vector3d(n(rng), n(rng), n(rng)) * 1e-2;
  Eigen::Matrix<double, 12, 12> L;
  for (int i = 0; i < 12; ++i)
    for (int k = 0; k < 12; ++k) L(i, k) = 1e-5 * n(rng);
  e.covariance = L * L.transpose();
  e.condition_number = 1.73;
  e.check = chi2_check(10.0, 8, 1e-3, "the noise");
  e.notes = {"a note", "another"};
  e.provenance = {"least-squares", {{"log", "a.csv", "00ff"}}, "0.1.0"};
  complete_estimate(e);
  return e;
}

void expect_same(const TriadEstimate& a, const TriadEstimate& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_LT((a.M - b.M).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((a.bias_si - b.bias_si).cwiseAbs().maxCoeff(), 1e-17);
  EXPECT_LT((a.covariance - b.covariance).cwiseAbs().maxCoeff(), 1e-24);
  EXPECT_LT((a.sigma_A - b.sigma_A).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(a.condition_number, b.condition_number);
  EXPECT_EQ(a.check.chi2, b.check.chi2);
  EXPECT_EQ(a.check.dof, b.check.dof);
  EXPECT_EQ(a.check.suspect, b.check.suspect);
  EXPECT_EQ(a.notes, b.notes);
  EXPECT_EQ(a.provenance.method, b.provenance.method);
  ASSERT_EQ(a.provenance.inputs.size(), b.provenance.inputs.size());
  EXPECT_EQ(a.provenance.inputs[0].sha256, b.provenance.inputs[0].sha256);
}

ImuCalibration full() {
  ImuCalibration c;
  c.frame = "fixture";
  c.gyro = random_estimate(SensorKind::kGyro, 1);
  c.accel = random_estimate(SensorKind::kAccelerometer, 2);
  GSensitivity g;
  g.K_ga_rad_s_per_m_s2 << 1e-4, 2e-5, -3e-5, 0, 1e-4, 1e-6, 5e-6, -2e-6, 3e-4;
  g.covariance = Eigen::Matrix<double, 9, 9>::Identity() * 1e-12;
  c.gyro_g_sensitivity = g;
  return c;
}

}  // namespace

TEST(CalibrationV3, RoundTripKeepsEveryField) {
  const ImuCalibration c = full();
  io::CalibrationExtras x;
  x.gyro["segments"] = io::Json::array({1, 2});
  const io::Json j = io::imu_calibration_to_json(c, x);
  EXPECT_EQ(j["version"], 3);
  EXPECT_EQ(j["gyro"]["segments"].size(), 2u);
  const ImuCalibration r = io::imu_calibration_from_json(io::parse_json(io::dump(j), "c.json"), "c.json");
  EXPECT_EQ(r.frame, "fixture");
  ASSERT_TRUE(r.gyro && r.accel && r.gyro_g_sensitivity);
  expect_same(*c.gyro, *r.gyro);
  expect_same(*c.accel, *r.accel);
  EXPECT_EQ(r.gyro_g_sensitivity->K_ga_rad_s_per_m_s2, c.gyro_g_sensitivity->K_ga_rad_s_per_m_s2);
  EXPECT_EQ(r.gyro_g_sensitivity->covariance, c.gyro_g_sensitivity->covariance);
}

TEST(CalibrationV3, RefusesWhatItCannotMean) {
  const io::Json good = io::imu_calibration_to_json(full());
  const auto refused = [&](io::Json j, const std::string& what) {
    try {
      (void)io::imu_calibration_from_json(j, "c.json");
      ADD_FAILURE() << "accepted, expected: " << what;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(what));
    }
  };
  io::Json j = good;
  j["temperature"] = io::Json::object();
  refused(j, "temperature: is reserved for temperature terms");
  j = good;
  j["gyro"]["temperature"] = io::Json::object();
  refused(j, "gyro.temperature: is reserved");
  j = good;
  j.erase("gyro");
  refused(j, "gyro_g_sensitivity: needs both a gyro and an accelerometer block");
  j = good;
  j.erase("gyro");
  j.erase("accelerometer");
  j.erase("gyro_g_sensitivity");
  refused(j, "gyro: missing");
  j = good;
  j["gyro"]["covariance_M_bias_rad_s"][0][1] = 1.0;
  refused(j, "gyro.covariance_M_bias_rad_s: is not symmetric");
  j = good;
  j["accelerometer"]["bias_dps"] = j["accelerometer"]["bias_m_s2"];
  refused(j, "accelerometer.bias_dps: an accelerometer bias is in m/s^2");
  j = good;
  j["accelerometer"]["sensor"] = "gyro";
  refused(j, "accelerometer.sensor: expected \"accelerometer\"");
}

TEST(CalibrationV3, WriterRefusesAnExtraThatRedefinesAKey) {
  io::CalibrationExtras x;
  x.gyro["M"] = 1;
  EXPECT_THROW((void)io::imu_calibration_to_json(full(), x), std::logic_error);
}
