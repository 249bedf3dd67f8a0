#pragma once
// The one table of quantities and units for columns of logs and channel files (issue 11
// item 4, issue 12 item 4). Every reader that finds meaning in a column name - the gyro
// log, the IMU log, apply's streaming reader, the Allan channel reader and the planner's
// Allan-curve reader - asks this table, so a name means the same thing everywhere.
//
// A column name is <sensor>[_<axis>]_<unit>:
//   sensor  the first word, trailing digits ignored (gyro2_x_dps is a gyro):
//           t, time, timestamp                    time
//           gyro, omega                           angular rate (or its integral, angle)
//           accel, acc                            specific force (or its integral, velocity)
//           angle, theta, dtheta                  angle (gyro increments)
//           vel, dv, velocity                     velocity (accelerometer increments)
//           temp, temperature                     temperature
//           anything else (mag, baro, ...)        not an inertial channel: never analysed
//   axis    x, y or z
//   unit    one entry of column_units() below (rad_s, dps, deg_s, deg_h, m_s2, g, mg, rad,
//           deg, m_s, s, ms, us, ns, c, degc, counts, lsb)
// A sensor word with a unit of another quantity (gyro_x_m_s2, accel_x_dps) is a
// contradiction, refused by check_log_header.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace imualign::io {

enum class Quantity { kTime, kAngularRate, kSpecificForce, kAngle, kVelocity, kTemperature, kCounts };

struct ColumnUnit {
  std::string_view suffix;  // "dps"
  Quantity quantity;
  double to_si;             // SI value = file value * to_si (s, rad/s, m/s^2, rad, m/s, deg C); NaN for counts
  std::string_view text;    // "deg/s", for messages
};

// The whole table, longest suffix first.
const std::vector<ColumnUnit>& column_units();
// The entry whose suffix is exactly `suffix`, or nullptr.
const ColumnUnit* find_column_unit(std::string_view suffix);

enum class ColumnSensor { kOther, kTime, kGyro, kAccel, kAngle, kVelocity, kTemperature };

struct ColumnName {
  std::string name;
  ColumnSensor sensor = ColumnSensor::kOther;
  int axis = -1;                      // 0, 1, 2 for x, y, z; -1 none
  std::string base;                   // name without its unit ("gyro_x"); the name when no unit is known
  std::string unit_text;              // the text after base ("dps", or "mdps" when unknown)
  const ColumnUnit* unit = nullptr;   // nullptr: no known unit
  // The sensor word and the unit's quantity agree (gyro with rate or angle, accel with
  // specific force or velocity, ...). False for gyro_x_m_s2; true when either is unknown.
  bool consistent = true;
};

ColumnName classify_column(std::string_view name);

// Name of a quantity for messages ("angular rate").
std::string_view quantity_name(Quantity q);

// Refuses, with file, line and the column of the offending name (offsets[i] is the
// 0-based character offset of columns[i]):
//  - a name that appears twice;
//  - two time columns (t_s and time_s, or t_s and t_ms);
//  - one channel in two units (gyro_x_dps and gyro_x_rad_s), or in any unit twice;
//  - a gyro or accelerometer channel whose unit is of another quantity (gyro_x_m_s2).
void check_log_header(const std::vector<std::string>& columns, const std::vector<std::size_t>& offsets,
                      const std::string& file, std::size_t line);

}  // namespace imualign::io
