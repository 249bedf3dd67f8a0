// The one column-unit table (io/column_units.hpp): what each name means, and the header
// checks every log reader shares. Factors are checked against the unit definitions
// (1 deg = pi/180 rad, 1 h = 3600 s, standard gravity 9.80665 m/s^2).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "imualign/core/errors.hpp"
#include "imualign/io/column_units.hpp"

using namespace imualign;
using namespace imualign::io;
using ::testing::HasSubstr;

TEST(ColumnUnits, NamesMapToQuantityUnitAndAxis) {
  const double pi = std::acos(-1.0);
  struct Case {
    const char* name;
    ColumnSensor sensor;
    int axis;
    Quantity quantity;
    double to_si;
  };
  const Case cases[] = {
      {"t_s", ColumnSensor::kTime, -1, Quantity::kTime, 1.0},
      {"t_ms", ColumnSensor::kTime, -1, Quantity::kTime, 1e-3},
      {"timestamp_ns", ColumnSensor::kTime, -1, Quantity::kTime, 1e-9},
      {"gyro_x_dps", ColumnSensor::kGyro, 0, Quantity::kAngularRate, pi / 180},
      {"gyro_y_deg_s", ColumnSensor::kGyro, 1, Quantity::kAngularRate, pi / 180},
      {"gyro2_z_deg_h", ColumnSensor::kGyro, 2, Quantity::kAngularRate, pi / 180 / 3600},
      {"gyro_z_rad_s", ColumnSensor::kGyro, 2, Quantity::kAngularRate, 1.0},
      {"accel_x_m_s2", ColumnSensor::kAccel, 0, Quantity::kSpecificForce, 1.0},
      {"accel_y_g", ColumnSensor::kAccel, 1, Quantity::kSpecificForce, 9.80665},
      {"acc_z_mg", ColumnSensor::kAccel, 2, Quantity::kSpecificForce, 9.80665e-3},
      {"vel_x_m_s", ColumnSensor::kVelocity, 0, Quantity::kVelocity, 1.0},
      {"angle_y_deg", ColumnSensor::kAngle, 1, Quantity::kAngle, pi / 180},
      {"temp_c", ColumnSensor::kTemperature, -1, Quantity::kTemperature, 1.0},
      {"oadev_deg_h", ColumnSensor::kOther, -1, Quantity::kAngularRate, pi / 180 / 3600},
      {"mag_x_g", ColumnSensor::kOther, 0, Quantity::kSpecificForce, 9.80665},
  };
  for (const Case& c : cases) {
    const ColumnName n = classify_column(c.name);
    ASSERT_NE(n.unit, nullptr) << c.name;
    EXPECT_EQ(n.sensor, c.sensor) << c.name;
    EXPECT_EQ(n.axis, c.axis) << c.name;
    EXPECT_EQ(n.unit->quantity, c.quantity) << c.name;
    EXPECT_NEAR(n.unit->to_si, c.to_si, 1e-15 * c.to_si) << c.name;
    EXPECT_TRUE(n.consistent) << c.name;
  }
  EXPECT_EQ(classify_column("gyro_x_dps").base, "gyro_x");
  EXPECT_EQ(classify_column("gyro_x").unit, nullptr);
  EXPECT_EQ(classify_column("gyro_x_mdps").unit, nullptr);
  EXPECT_EQ(classify_column("gyro_x_mdps").unit_text, "mdps");
  EXPECT_FALSE(classify_column("gyro_x_m_s2").consistent);
  EXPECT_FALSE(classify_column("accel_x_dps").consistent);
  EXPECT_FALSE(classify_column("t_dps").consistent);
  EXPECT_TRUE(classify_column("gyro_temp_c").consistent);  // a sensor's own temperature
  EXPECT_EQ(classify_column("gyro_temp_c").unit->quantity, Quantity::kTemperature);
}

TEST(ColumnUnits, EverySuffixIsOnceInTheTableAndLongestFirst) {
  const auto& t = column_units();
  for (std::size_t i = 0; i < t.size(); ++i) {
    for (std::size_t j = i + 1; j < t.size(); ++j) {
      EXPECT_NE(t[i].suffix, t[j].suffix);
      EXPECT_GE(t[i].suffix.size(), t[j].suffix.size());
    }
    EXPECT_EQ(find_column_unit(t[i].suffix), &t[i]);
  }
  EXPECT_EQ(find_column_unit("mdps"), nullptr);
}

namespace {
std::string header_error(const std::vector<std::string>& columns) {
  std::vector<std::size_t> offsets;
  std::size_t at = 0;
  for (const auto& c : columns) {
    offsets.push_back(at);
    at += c.size() + 1;
  }
  try {
    check_log_header(columns, offsets, "log.csv", 1);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST(ColumnUnits, HeaderCheckRefusesRepeatedAndConflictingColumns) {
  EXPECT_EQ(header_error({"t_s", "gyro_x_dps", "gyro_y_dps", "gyro_z_dps", "temp_c", "gyro_x_counts", "note"}), "no error");
  EXPECT_THAT(header_error({"t_s", "gyro_x_dps", "gyro_y_dps", "gyro_z_dps", "gyro_x_dps"}),
              HasSubstr("log.csv:1:38: header: column 'gyro_x_dps' appears twice (fields 2 and 5)"));
  EXPECT_THAT(header_error({"t_s", "gyro_x_dps", "gyro_y_dps", "gyro_z_dps", "gyro_x_rad_s"}),
              HasSubstr("header: channel gyro_x appears twice ('gyro_x_dps' and 'gyro_x_rad_s')"));
  EXPECT_THAT(header_error({"t_s", "t_ms", "gyro_x_dps"}), HasSubstr("header: two time columns, 't_s' and 't_ms'"));
  EXPECT_THAT(header_error({"t_s", "time_s", "gyro_x_dps"}), HasSubstr("two time columns"));
  EXPECT_THAT(header_error({"t_s", "gyro_x_m_s2"}),
              HasSubstr("column 'gyro_x_m_s2' names a gyro channel in a unit of specific force (m/s^2)"));
  EXPECT_THAT(header_error({"t_s", "accel_x_g", "accel_y_g", "accel_z_g", "accel_x_m_s2"}),
              HasSubstr("channel accel_x appears twice"));
}
