#include "imualign/io/column_units.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"

namespace imualign::io {
namespace {

std::vector<ColumnUnit> make_table() {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<ColumnUnit> t = {
      {"s", Quantity::kTime, 1.0, "s"},
      {"ms", Quantity::kTime, 1e-3, "ms"},
      {"us", Quantity::kTime, 1e-6, "us"},
      {"ns", Quantity::kTime, 1e-9, "ns"},
      {"rad_s", Quantity::kAngularRate, 1.0, "rad/s"},
      {"deg_s", Quantity::kAngularRate, units::kRadPerDeg, "deg/s"},
      {"dps", Quantity::kAngularRate, units::kRadPerDeg, "deg/s"},
      {"deg_h", Quantity::kAngularRate, units::kRadPerDeg / units::kSecondsPerHour, "deg/h"},
      {"m_s2", Quantity::kSpecificForce, 1.0, "m/s^2"},
      {"g", Quantity::kSpecificForce, units::kStandardGravity_m_s2, "g (standard gravity)"},
      {"mg", Quantity::kSpecificForce, units::kStandardGravity_m_s2 * 1e-3, "mg"},
      {"rad", Quantity::kAngle, 1.0, "rad"},
      {"deg", Quantity::kAngle, units::kRadPerDeg, "deg"},
      {"m_s", Quantity::kVelocity, 1.0, "m/s"},
      {"c", Quantity::kTemperature, 1.0, "deg C"},
      {"degc", Quantity::kTemperature, 1.0, "deg C"},
      {"counts", Quantity::kCounts, nan, "raw counts"},
      {"lsb", Quantity::kCounts, nan, "raw counts"},
  };
  std::stable_sort(t.begin(), t.end(), [](const ColumnUnit& a, const ColumnUnit& b) { return a.suffix.size() > b.suffix.size(); });
  return t;
}

ColumnSensor sensor_of(std::string_view word) {
  while (!word.empty() && word.back() >= '0' && word.back() <= '9') word.remove_suffix(1);
  if (word == "t" || word == "time" || word == "timestamp") return ColumnSensor::kTime;
  if (word == "gyro" || word == "omega") return ColumnSensor::kGyro;
  if (word == "accel" || word == "acc") return ColumnSensor::kAccel;
  if (word == "angle" || word == "theta" || word == "dtheta") return ColumnSensor::kAngle;
  if (word == "vel" || word == "dv" || word == "velocity") return ColumnSensor::kVelocity;
  if (word == "temp" || word == "temperature") return ColumnSensor::kTemperature;
  return ColumnSensor::kOther;
}

bool agrees(ColumnSensor s, Quantity q) {
  // A sensor's temperature (gyro_temp_c) and its raw counts belong to it.
  if ((q == Quantity::kTemperature || q == Quantity::kCounts) && s != ColumnSensor::kTime) return true;
  switch (s) {
    case ColumnSensor::kTime:
      return q == Quantity::kTime;
    case ColumnSensor::kGyro:
      return q == Quantity::kAngularRate || q == Quantity::kAngle || q == Quantity::kCounts;
    case ColumnSensor::kAccel:
      return q == Quantity::kSpecificForce || q == Quantity::kVelocity || q == Quantity::kCounts;
    case ColumnSensor::kAngle:
      return q == Quantity::kAngle;
    case ColumnSensor::kVelocity:
      return q == Quantity::kVelocity;
    case ColumnSensor::kTemperature:
      return q == Quantity::kTemperature;
    case ColumnSensor::kOther:
      return true;
  }
  return true;
}

const char* sensor_text(ColumnSensor s) {
  switch (s) {
    case ColumnSensor::kTime: return "time";
    case ColumnSensor::kGyro: return "gyro";
    case ColumnSensor::kAccel: return "accelerometer";
    case ColumnSensor::kAngle: return "angle";
    case ColumnSensor::kVelocity: return "velocity";
    case ColumnSensor::kTemperature: return "temperature";
    case ColumnSensor::kOther: return "other";
  }
  return "other";
}

}  // namespace

const std::vector<ColumnUnit>& column_units() {
  static const std::vector<ColumnUnit> table = make_table();
  return table;
}

const ColumnUnit* find_column_unit(std::string_view suffix) {
  for (const ColumnUnit& u : column_units()) {
    if (u.suffix == suffix) return &u;
  }
  return nullptr;
}

std::string_view quantity_name(Quantity q) {
  switch (q) {
    case Quantity::kTime: return "time";
    case Quantity::kAngularRate: return "angular rate";
    case Quantity::kSpecificForce: return "specific force";
    case Quantity::kAngle: return "angle";
    case Quantity::kVelocity: return "velocity";
    case Quantity::kTemperature: return "temperature";
    case Quantity::kCounts: return "raw counts";
  }
  return "unknown";
}

ColumnName classify_column(std::string_view name) {
  ColumnName c;
  c.name = std::string(name);
  c.base = c.name;
  const std::size_t first_sep = name.find('_');
  c.sensor = sensor_of(name.substr(0, first_sep));
  // <sensor>_<axis>_<unit>: the unit is everything after the axis.
  if (first_sep != std::string_view::npos && first_sep + 2 < name.size() && name[first_sep + 2] == '_' &&
      (name[first_sep + 1] == 'x' || name[first_sep + 1] == 'y' || name[first_sep + 1] == 'z')) {
    c.axis = name[first_sep + 1] - 'x';
    c.base = std::string(name.substr(0, first_sep + 2));
    c.unit_text = std::string(name.substr(first_sep + 3));
    c.unit = find_column_unit(c.unit_text);
  } else {
    for (const ColumnUnit& u : column_units()) {
      if (name.size() > u.suffix.size() + 1 && name.substr(name.size() - u.suffix.size()) == u.suffix &&
          name[name.size() - u.suffix.size() - 1] == '_') {
        c.unit = &u;
        c.unit_text = std::string(u.suffix);
        c.base = std::string(name.substr(0, name.size() - u.suffix.size() - 1));
        break;
      }
    }
  }
  c.consistent = c.unit == nullptr || agrees(c.sensor, c.unit->quantity);
  return c;
}

void check_log_header(const std::vector<std::string>& columns, const std::vector<std::size_t>& offsets,
                      const std::string& file, std::size_t line) {
  const auto col = [&](std::size_t i) { return i < offsets.size() ? offsets[i] + 1 : 0; };
  std::map<std::string, std::size_t> seen_name;
  std::map<std::string, std::size_t> seen_channel;  // base/quantity of axis channels -> index
  std::ptrdiff_t time = -1;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const std::string& name = columns[i];
    const auto [it, fresh] = seen_name.emplace(name, i);
    if (!fresh) {
      throw InputError(file, line, col(i),
                       "header: column '" + name + "' appears twice (fields " + std::to_string(it->second + 1) + " and " +
                           std::to_string(i + 1) + "); a log names each column once");
    }
    const ColumnName c = classify_column(name);
    if (c.sensor == ColumnSensor::kTime) {
      if (time >= 0) {
        throw InputError(file, line, col(i),
                         "header: two time columns, '" + columns[static_cast<std::size_t>(time)] + "' and '" + name +
                             "'; a log has one time column, t_s (seconds)");
      }
      time = static_cast<std::ptrdiff_t>(i);
    }
    if (!c.consistent) {
      throw InputError(file, line, col(i),
                       "header: column '" + name + "' names a " + sensor_text(c.sensor) + " channel in a unit of " +
                           std::string(quantity_name(c.unit->quantity)) + " (" + std::string(c.unit->text) +
                           "); rename it to its quantity's unit or to a name that is not a " + sensor_text(c.sensor) +
                           " channel");
    }
    if (c.axis >= 0 && (c.sensor == ColumnSensor::kGyro || c.sensor == ColumnSensor::kAccel) && c.unit != nullptr &&
        c.unit->quantity != Quantity::kCounts) {
      // One channel of one quantity in two units; raw counts beside converted values are kept.
      const auto [ch, new_channel] = seen_channel.emplace(c.base + "/" + std::string(quantity_name(c.unit->quantity)), i);
      if (!new_channel) {
        throw InputError(file, line, col(i),
                         "header: channel " + c.base + " appears twice ('" + columns[ch->second] + "' and '" + name +
                             "'); keep one triad of " + (c.sensor == ColumnSensor::kGyro ? "gyro" : "accelerometer") +
                             " columns in one unit");
      }
    }
  }
}

}  // namespace imualign::io
