// Reading gyro logs: good files, and every kind of bad input named in issue 2 with the
// place (file:line[:column]) and what was expected.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/io/gyro_log.hpp"
#include "imualign/io/json.hpp"
#include "temp_dir.hpp"

using namespace imualign;
using ::testing::HasSubstr;

namespace {
std::string read_error(const std::string& text, const io::GyroLogReadOptions& o = {}) {
  test::TempDir dir;
  const std::string p = dir.write("log.csv", text);
  try {
    io::read_gyro_log(p, o);
  } catch (const InputError& e) {
    const std::string what = e.what();
    return what.substr(what.find("log.csv"));
  }
  return "no error";
}
}  // namespace

TEST(GyroLog, ReadsUnitsCommentsExtraColumnsAndCrlf) {
  test::TempDir dir;
  const std::string p = dir.write("log.csv",
                                  "\xEF\xBB\xBF# imualign-log v1 range_dps=450\r\n"
                                  "temp_c,t_s,gyro_z_dps,gyro_y_dps,gyro_x_dps\r\n"
                                  "20.5,0.00,3,2,1\r\n"
                                  "20.5,0.01,6,5,4e0\r\n"  // a leading + is refused (io/number.hpp)
                                  "20.6,0.02,9,8,7\r\n");
  const auto log = io::read_gyro_log(p);
  ASSERT_EQ(log.t_s.size(), 3u);
  EXPECT_EQ(log.layout.comments.size(), 1u);
  EXPECT_NEAR(log.layout.range_rad_s, units::dps_to_rad_s(450), 1e-15);
  EXPECT_NEAR(log.sample_interval_s, 0.01, 1e-15);
  EXPECT_NEAR(log.rate_sensor_rad_s[1](0), units::dps_to_rad_s(4), 1e-15);
  EXPECT_NEAR(log.rate_sensor_rad_s[1](2), units::dps_to_rad_s(6), 1e-15);
  EXPECT_EQ(log.line[2], 5u);
}

TEST(GyroLog, RadPerSecondColumns) {
  test::TempDir dir;
  const auto log = io::read_gyro_log(dir.write("log.csv", "t_s,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s\n0,1,2,3\n1,1,2,3\n"));
  EXPECT_EQ(log.rate_sensor_rad_s[0], Eigen::Vector3d(1, 2, 3));
}

TEST(GyroLogBadInput, MissingColumn) {
  EXPECT_THAT(read_error("t_s,gyro_x_dps,gyro_y_dps\n0,1,2\n"),
              HasSubstr("log.csv:1: header: only 2 of the columns gyro_x_dps, gyro_y_dps, gyro_z_dps present"));
  EXPECT_THAT(read_error("time,gyro_x_dps,gyro_y_dps,gyro_z_dps\n0,1,2,3\n"), HasSubstr("missing column 't_s'"));
}

TEST(GyroLogBadInput, NonNumericAndNaN) {
  EXPECT_THAT(read_error("t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n0,1,2,3\n0.1,1,abc,3\n"),
              HasSubstr("log.csv:3:7: column 'gyro_y_dps': expected a number, found 'abc'"));
  EXPECT_THAT(read_error("t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n0,1,2,3\n0.1,nan,2,3\n"),
              HasSubstr("log.csv:3:5: column 'gyro_x_dps': expected a finite number, found 'nan'"));
  EXPECT_THAT(read_error("t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n0,1,2,3\n0.1,1,2,\n"),
              HasSubstr("log.csv:3:9: column 'gyro_z_dps': empty field"));
  EXPECT_THAT(read_error("t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n0,1,2,3\n0.1,1,2,3,4\n"),
              HasSubstr("log.csv:3: expected 4 comma-separated fields"));
  EXPECT_THAT(read_error("t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n0,1,2,3\n0.1,1e999,2,3\n"), HasSubstr("log.csv:3:5"));
}

TEST(GyroLogBadInput, TimeBackwardsRepeatedAndGap) {
  EXPECT_THAT(read_error("t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n0,1,2,3\n0.1,1,2,3\n0.05,1,2,3\n"),
              HasSubstr("log.csv:4:1: column 't_s': time must increase strictly; 0.05 follows "
                        "0.1 (line 3) (time goes backwards)"));
  EXPECT_THAT(read_error("t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n0,1,2,3\n0,1,2,3\n"), HasSubstr("repeated time stamp"));
  const std::string gap = "t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n0,1,2,3\n0.1,1,2,3\n0.2,1,2,3\n0.5,1,2,3\n0.6,1,2,3\n";
  EXPECT_THAT(read_error(gap), HasSubstr("log.csv:5: column 't_s': gap in time of 0.3 s after t_s = 0.2 (line 4)"));
  io::GyroLogReadOptions allow;
  allow.max_gap_factor = 0;
  EXPECT_EQ(read_error(gap, allow), "no error");
}

TEST(GyroLogBadInput, EmptyFileAndNoRows) {
  EXPECT_THAT(read_error(""), HasSubstr("log.csv:1: empty file: expected a header line 't_s,gyro_x_dps,gyro_y_dps,gyro_z_dps'"));
  EXPECT_THAT(read_error("# only a comment\n"), HasSubstr("empty file"));
  EXPECT_THAT(read_error("t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n0,1,2,3\n"), HasSubstr("at least 2 are needed"));
  EXPECT_THAT(read_error("t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n0,1,2,3\n\n1,1,2,3\n"), HasSubstr("log.csv:3:1: empty line"));
}

TEST(GyroLogBadInput, MissingFile) {
  try {
    io::read_gyro_log("/nonexistent/dir/log.csv");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/dir/log.csv: cannot open file"));
  }
}

// Found by fuzz_schedule: a JSON number beyond double range threw a non-InputError.
TEST(JsonFuzzRegression, NumberOverflowIsAnInputError) {
  test::TempDir dir;
  const std::string p = dir.write("s.json", "\n877E777777777688888888888\n \n \n");
  EXPECT_THROW(io::read_json_file(p), InputError);
  EXPECT_THROW(io::read_json_file(dir.write("t.json", "{\"format\": 1e999}")), InputError);
}
