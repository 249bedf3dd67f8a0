// Exchange formats: the OpenVINS/Kalibr intrinsics block (exact split of M, round trip
// through the YAML text, OpenVINS's own correction equation), and calibration JSON
// versions 1 and 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "imualign/core/decomposition.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/io/calibration_file.hpp"
#include "imualign/io/imu_intrinsics.hpp"
#include "temp_dir.hpp"

using namespace imualign;
using ::testing::HasSubstr;

namespace {

Eigen::Matrix3d random_M(std::mt19937_64& rng, double angle_rad) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return compose(Eigen::Vector3d(1 + 0.01 * u(rng), 1 + 0.01 * u(rng), 1 + 0.01 * u(rng)),
                 Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.002,
                 rotation_from_vector(Eigen::Vector3d(u(rng), u(rng), u(rng)) * angle_rad));
}

}  // namespace

TEST(ImuIntrinsics, SplitIsLowerTriangularTimesRotationAndExact) {
  std::mt19937_64 rng(3);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Matrix3d M = random_M(rng, 0.05);
    const io::ImuIntrinsics in = io::intrinsics_from_models(M);
    EXPECT_EQ(in.Tw(0, 1), 0.0);
    EXPECT_EQ(in.Tw(0, 2), 0.0);
    EXPECT_EQ(in.Tw(1, 2), 0.0);
    EXPECT_GT(in.Tw.diagonal().minCoeff(), 0.0);
    EXPECT_TRUE((in.R_IMUtoGYRO * in.R_IMUtoGYRO.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-12));
    EXPECT_NEAR(in.R_IMUtoGYRO.determinant(), 1.0, 1e-12);
    EXPECT_LT((io::gyro_M_from_intrinsics(in) - M).cwiseAbs().maxCoeff(), 1e-15);
    // Closed form: Tw = diag(scale) L and R_IMUtoGYRO = R_ortho_global of the decomposition.
    const MisalignmentDecomposition d = decompose(M);
    EXPECT_LT((in.R_IMUtoGYRO - d.R_ortho_global).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_NEAR(in.Tw.row(0).norm(), d.scale(0), 1e-15);
  }
}

TEST(ImuIntrinsics, OpenVinsCorrectionEquationGivesOurCorrection) {
  // OpenVINS: w_I = R_GYROtoIMU Dw (w_m - b) with Dw = Tw^-1, R_GYROtoIMU = R_IMUtoGYRO^T.
  std::mt19937_64 rng(4);
  const Eigen::Matrix3d M = random_M(rng, 0.03);
  const io::ImuIntrinsics in = io::intrinsics_from_models(M);
  const Eigen::Vector3d b(0.003, -0.002, 0.001), w_m(1.0, -0.5, 0.25);
  const Eigen::Vector3d ours = M.inverse() * (w_m - b);
  const Eigen::Vector3d openvins = in.R_IMUtoGYRO.transpose() * in.Tw.inverse() * (w_m - b);
  EXPECT_LT((ours - openvins).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_TRUE(in.Tw.inverse().isLowerTriangular(1e-15));  // OpenVINS "kalibr" model: Dw lower triangular
}

TEST(ImuIntrinsics, YamlRoundTripWithAccelerometer) {
  std::mt19937_64 rng(6);
  const Eigen::Matrix3d Mg = random_M(rng, 0.02), Ma = random_M(rng, 0.02);
  const io::ImuIntrinsics in = io::intrinsics_from_models(Mg, Ma);
  EXPECT_TRUE(in.Ta.isLowerTriangular(0.0));
  EXPECT_TRUE(in.R_IMUtoACC.isIdentity(0.0));
  io::ImuChainFields f;
  f.update_rate_hz = 2000;
  f.gyroscope_noise_density_rad_s_rthz = units::deg_rthr_to_rad_rts(0.3);
  f.accelerometer_random_walk_m_s3_rthz = 1e-4;
  const std::string text = io::imu_chain_yaml(in, f, "test\nsecond line");
  EXPECT_THAT(text, HasSubstr("%YAML:1.0\n# test\n# second line\n"));
  EXPECT_THAT(text, HasSubstr("model: \"kalibr\""));
  const io::ImuChainFile back = io::parse_imu_chain_yaml(text, "chain.yaml");
  EXPECT_LT((io::gyro_M_from_intrinsics(back.intrinsics) - Mg).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((io::accel_M_from_intrinsics(back.intrinsics) - Ma).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(back.fields.update_rate_hz, 2000.0);
  EXPECT_EQ(*back.fields.gyroscope_noise_density_rad_s_rthz, *f.gyroscope_noise_density_rad_s_rthz);
  EXPECT_EQ(*back.fields.accelerometer_random_walk_m_s3_rthz, 1e-4);
  EXPECT_FALSE(back.fields.gyroscope_random_walk_rad_s2_rthz.has_value());
  EXPECT_EQ(back.fields.rostopic, "/imu0");
}

TEST(ImuIntrinsics, ReaderErrorsNameLineAndKey) {
  const std::string good = io::imu_chain_yaml(io::ImuIntrinsics{}, {});
  std::string bad = good;
  bad.replace(bad.find("- [1.0, 0.0, 0.0]"), 17, "- [1.0, x, 0.0]");
  try {
    io::parse_imu_chain_yaml(bad, "c.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("c.yaml:"));
    EXPECT_THAT(e.what(), HasSubstr("expected a number, found 'x'"));
  }
  std::string no_tw = good;
  no_tw.replace(no_tw.find("  Tw:"), 5, "  Tx:");
  EXPECT_THROW(io::parse_imu_chain_yaml(no_tw, "c.yaml"), InputError);
  EXPECT_THROW(io::parse_imu_chain_yaml("foo: 1\n", "c.yaml"), InputError);
  std::string not_rotation = good;
  const auto at = not_rotation.find("- [1.0, 0.0, 0.0]", not_rotation.find("  R_IMUtoGYRO:"));
  not_rotation.replace(at, 17, "- [2.0, 0.0, 0.0]");
  EXPECT_THROW(io::parse_imu_chain_yaml(not_rotation, "c.yaml"), InputError);
}

TEST(CalibrationFile, ReadsVersionsOneToThreeAndRejectsFour) {
  test::TempDir dir;
  const io::CalibrationFile v1 = io::read_calibration_file(IMUALIGN_SOURCE_DIR "/tests/runtime/data/cal_v1.json");
  EXPECT_EQ(v1.version, 1);
  EXPECT_EQ(v1.method, "least-squares");
  EXPECT_FALSE(v1.accel.has_value());

  io::CalibrationFile c = v1;
  io::AccelModel a;
  a.M = compose(Eigen::Vector3d(1.001, 0.998, 1.0), Eigen::Vector3d(0.001, 0.0, -0.001),
                rotation_from_vector(Eigen::Vector3d(0.01, 0.0, 0.02)));
  a.b_m_s2 = Eigen::Vector3d(0.05, -0.02, 0.1);
  // Version 2: the version-1 keys plus an "accel" block with M and bias_m_s2.
  io::Json j2 = io::read_json_file(IMUALIGN_SOURCE_DIR "/tests/runtime/data/cal_v1.json");
  j2["version"] = 2;
  j2["accel"] = {{"M", io::to_json(a.M)}, {"bias_m_s2", io::to_json(a.b_m_s2)}};
  const io::CalibrationFile v2 = io::calibration_from_json(j2, "v2.json");
  EXPECT_EQ(v2.version, 2);
  ASSERT_TRUE(v2.accel.has_value());
  EXPECT_EQ(v2.accel->M, a.M);

  c.accel = a;
  const std::string path = dir.write("cal_v3.json", io::dump(io::calibration_file_to_json(c)));
  const io::CalibrationFile v3 = io::read_calibration_file(path);
  EXPECT_EQ(v3.version, 3);
  EXPECT_LT((v3.model.M - v1.model.M).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((v3.model.b_rad_s - v1.model.b_rad_s).cwiseAbs().maxCoeff(), 1e-15);
  ASSERT_TRUE(v3.accel.has_value());
  EXPECT_LT((v3.accel->M - a.M).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(v3.accel->b_m_s2, a.b_m_s2);

  io::Json j = io::calibration_file_to_json(c);
  j["version"] = 4;
  EXPECT_THROW(io::calibration_from_json(j, "v4.json"), InputError);
  j["version"] = 3;
  j["accelerometer"]["A"][0][0] = 5.0;
  try {
    io::calibration_from_json(j, "edited.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("accelerometer.A: is not the inverse of M"));
  }
}
