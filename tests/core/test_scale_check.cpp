// The scale plausibility check (core/scale_check.hpp, issue 12 item 5): scale factors in
// [0.5, 2] pass; outside, the message names the unit slip whose ratio (180/pi, 1000,
// 9.80665 ...; written out here from their definitions) is within 10 % of the typical scale.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "imualign/core/errors.hpp"
#include "imualign/core/scale_check.hpp"

using namespace imualign;
using ::testing::HasSubstr;

namespace {
const double kDeg = 180.0 / 3.14159265358979323846;  // deg per rad
const double kG = 9.80665;                            // standard gravity, m/s^2 per g
std::string gyro(double s) { return unusual_scale_message(SensorKind::kGyro, Eigen::Vector3d(s, s * 1.001, s * 0.999)); }
std::string accel(double s) { return unusual_scale_message(SensorKind::kAccelerometer, Eigen::Vector3d(s, s, s)); }
}  // namespace

TEST(ScaleCheck, ScalesNearOneAndTheLimitsPass) {
  EXPECT_EQ(gyro(1.0), "");
  EXPECT_EQ(gyro(0.98), "");
  EXPECT_EQ(unusual_scale_message(SensorKind::kGyro, Eigen::Vector3d(0.5, 2.0, 1.0)), "");
  EXPECT_EQ(accel(1.003), "");
}

TEST(ScaleCheck, OneAxisJustOutsideIsRefused) {
  EXPECT_THAT(unusual_scale_message(SensorKind::kGyro, Eigen::Vector3d(1.0, 1.0, 2.001)),
              HasSubstr("gyro scale factors 1, 1, 2.001 are outside [0.5, 2]: raw counts or a wrong scale"));
  EXPECT_NE(unusual_scale_message(SensorKind::kGyro, Eigen::Vector3d(0.4999, 1.0, 1.0)), "");
  EXPECT_NE(unusual_scale_message(SensorKind::kGyro, Eigen::Vector3d(std::nan(""), 1.0, 1.0)), "");
}

TEST(ScaleCheck, GyroSlipsAreNamed) {
  EXPECT_THAT(gyro(kDeg), HasSubstr("deg/s labelled rad/s"));
  EXPECT_THAT(gyro(kDeg * 1.05), HasSubstr("deg/s labelled rad/s"));  // a 5 % scale error on top
  EXPECT_THAT(gyro(1.0 / kDeg), HasSubstr("rad/s labelled deg/s"));
  EXPECT_THAT(gyro(1000.0), HasSubstr("mdps (or mrad/s) labelled deg/s"));
  EXPECT_THAT(gyro(1e-3), HasSubstr("labelled mdps"));
  EXPECT_THAT(gyro(kDeg * 1000.0), HasSubstr("mdps labelled rad/s"));
  // 131 LSB per deg/s (a common 16-bit range) is no unit: raw counts.
  EXPECT_THAT(gyro(131.0), HasSubstr("raw counts or a wrong scale"));
  EXPECT_THAT(gyro(kDeg * 1.2), HasSubstr("raw counts or a wrong scale"));  // 20 % off 180/pi
  EXPECT_THAT(gyro(kDeg), HasSubstr("--allow-unusual-scale"));
}

TEST(ScaleCheck, AccelerometerSlipsAreNamed) {
  EXPECT_THAT(accel(kG), HasSubstr("m/s^2 labelled g"));
  EXPECT_THAT(accel(1.0 / kG), HasSubstr("g labelled m/s^2"));
  EXPECT_THAT(accel(1000.0), HasSubstr("mg labelled g"));
  EXPECT_THAT(accel(1000.0 / kG), HasSubstr("mg labelled m/s^2"));
  EXPECT_THAT(accel(16384.0), HasSubstr("raw counts or a wrong scale"));
}

TEST(ScaleCheck, RefusesWithGeometryErrorOrNotesWhenAllowed) {
  TriadEstimate e;
  e.kind = SensorKind::kGyro;
  e.decomposition.scale = Eigen::Vector3d::Constant(kDeg);
  try {
    check_scale_plausible(e, "rate-table calibration");
    FAIL() << "no exception";
  } catch (const GeometryError& x) {
    EXPECT_THAT(std::string(x.what()), HasSubstr("rate-table calibration: gyro scale factors 57.3, 57.3, 57.3 are outside"));
  }
  ScaleCheckOptions allow;
  allow.allow_unusual = true;
  check_scale_plausible(e, "rate-table calibration", allow);
  ASSERT_EQ(e.notes.size(), 1u);
  EXPECT_THAT(e.notes[0], HasSubstr("deg/s labelled rad/s"));
  EXPECT_THAT(e.notes[0], HasSubstr("(accepted: --allow-unusual-scale)"));
  TriadEstimate ok;
  check_scale_plausible(ok, "x");  // default scale 1
  EXPECT_TRUE(ok.notes.empty());
}
