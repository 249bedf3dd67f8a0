#include "imualign/core/estimate.hpp"

#include <stdexcept>

namespace imualign {

const char* sensor_kind_name(SensorKind kind) {
  return kind == SensorKind::kGyro ? "gyro" : "accelerometer";
}

SensorKind parse_sensor_kind(const std::string& name) {
  if (name == "gyro") return SensorKind::kGyro;
  if (name == "accelerometer") return SensorKind::kAccelerometer;
  throw std::invalid_argument("unknown sensor kind '" + name + "': expected 'gyro' or 'accelerometer'");
}

const char* si_unit(SensorKind kind) { return kind == SensorKind::kGyro ? "rad/s" : "m/s^2"; }

}  // namespace imualign
