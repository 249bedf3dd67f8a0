// IMU log reading (issue 5): imualign CSV with units in the names, imu_tk pairs, imucal
// sessions; coarse time stamps are an error unless time is rebuilt, and the rebuild is
// checked and reported.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "imualign/core/errors.hpp"
#include "imualign/io/imu_log.hpp"
#include "temp_dir.hpp"

using namespace imualign;
using ::testing::HasSubstr;

TEST(ImuLog, ReadsUnitsFromTheHeader) {
  test::TempDir dir;
  const auto path = dir.write("a.csv",
                              "# imualign-imu v1 range_g=2\n"
                              "t_s,accel_x_g,accel_y_g,accel_z_g,gyro_x_dps,gyro_y_dps,gyro_z_dps\n"
                              "0.00,0,0,1,180,0,0\n0.01,0,0,1,0,0,0\n");
  const auto log = io::read_imu_csv(path);
  ASSERT_EQ(log.t_s.size(), 2u);
  EXPECT_DOUBLE_EQ(log.accel_m_s2[0](2), 9.80665);
  EXPECT_NEAR(log.gyro_rad_s[0](0), 3.141592653589793, 1e-15);
  EXPECT_DOUBLE_EQ(log.accel_range_m_s2, 2 * 9.80665);
}

TEST(ImuLog, MissingAccelColumnsNamed) {
  test::TempDir dir;
  const auto path = dir.write("b.csv", "t_s,accel_x_m_s2,gyro_x_dps,gyro_y_dps,gyro_z_dps\n0,1,2,3,4\n");
  try {
    io::read_imu_csv(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("b.csv:1: header: only 1 of the columns accel_x_m_s2"));
  }
}

TEST(ImuLog, CoarseTimeStampsNeedAnExplicitRebuild) {
  test::TempDir dir;
  std::string text = "t_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s\n";
  for (int i = 0; i < 20; ++i) {
    char line[100];
    std::snprintf(line, sizeof line, "%.2f,0,0,9.8,0,0,0\n", 0.005 * i - 1e-9);  // 200 Hz printed to 10 ms
    text += line;
  }
  const auto path = dir.write("c.csv", text);
  try {
    io::read_imu_csv(path);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("repeated time stamp"));
    EXPECT_THAT(e.what(), HasSubstr("--rebuild-time"));
  }
  io::ImuLogReadOptions o;
  o.rebuild_time = true;
  const auto log = io::read_imu_csv(path, o);
  EXPECT_NEAR(log.sample_interval_s, 0.09 / 19, 1e-12);  // span of the printed stamps / (N - 1)
  ASSERT_EQ(log.notes.size(), 1u);
  EXPECT_THAT(log.notes[0], HasSubstr("time rebuilt as uniform"));
  // A dropped stretch cannot be rebuilt: error at the sample where time departs.
  std::string gap = "t_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s\n";
  for (int i = 0; i < 40; ++i) {
    char line[100];
    std::snprintf(line, sizeof line, "%.2f,0,0,9.8,0,0,0\n", 0.005 * (i < 20 ? i : i + 30));
    gap += line;
  }
  try {
    io::read_imu_csv(dir.write("d.csv", gap), o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("samples were dropped or the rate changed"));
  }
}

TEST(ImuLog, ImuTkPairOfTheT265) {
  const std::string d = std::string(IMUALIGN_SHARED_DATA) + "/imu_tk_t265";
  if (!std::filesystem::exists(d + "/t265_acc.mat")) GTEST_SKIP() << "shared data absent: " << d;
  EXPECT_THROW(io::read_imu_tk_pair(d + "/t265_acc.mat", d + "/t265_gyr.mat"), InputError);
  io::ImuLogReadOptions o;
  o.rebuild_time = true;
  const auto log = io::read_imu_tk_pair(d + "/t265_acc.mat", d + "/t265_gyr.mat", o);
  EXPECT_EQ(log.t_s.size(), 64797u);
  EXPECT_NEAR(1.0 / log.sample_interval_s, 199.8, 0.1);
}

// Found by fuzz_imu_log (seed fuzz/corpus/fuzz_imu_log/regression_sample_index_overflow.csv):
// a sample index of 1e19 was cast to long long (undefined behaviour) instead of refused.
TEST(ImuLog, ImucalSampleIndexOutOfRangeIsAnInputError) {
  test::TempDir dir;
  const std::string header = "part,samples,acc_x,acc_y,acc_z,gyr_x,gyr_y,gyr_z\n";
  for (const char* index : {"10000000000000000000", "1.5", "nan"}) {
    const std::string p = dir.write("s.csv", header + "x_p," + index + ",1,2,3,4,5,6\nx_p,1,1,2,3,4,5,6\n");
    try {
      io::read_imucal_annotated(p);
      FAIL() << index;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("s.csv:2:5: column 'samples'")) << index;
    }
  }
  EXPECT_NO_THROW(io::read_imucal_annotated(dir.write("ok.csv", header + "x_p,0,1,2,3,4,5,6\n")));
}
