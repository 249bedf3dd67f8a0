#include "imualign/noise/kalibr.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace imualign::noise {

std::string kalibr_imu_yaml(const KalibrImu& imu, const std::string& comment) {
  std::string s;
  if (!comment.empty()) {
    // One comment line whatever the text (a path may hold a newline): control bytes as \xNN.
    std::string line;
    for (char ch : comment) {
      const auto u = static_cast<unsigned char>(ch);
      line += u < 0x20 || u == 0x7f ? fmt::format("\\x{:02x}", u) : std::string(1, ch);
    }
    s += fmt::format("# {}\n", line);
  }
  s += fmt::format("rostopic: {}\n", imu.rostopic);
  if (!std::isfinite(imu.update_rate_hz)) throw std::invalid_argument("Kalibr update_rate is not finite; refusing to write it");
  s += fmt::format("update_rate: {:.6g}  # Hz\n", imu.update_rate_hz);
  const auto line = [&](const char* key, const std::optional<double>& v, const char* unit) {
    if (v && !std::isfinite(*v)) {
      throw std::invalid_argument(std::string("Kalibr ") + key + " is not finite; refusing to write it");
    }
    if (v) s += fmt::format("{}: {:.6e}  # {}\n", key, *v, unit);
  };
  line("accelerometer_noise_density", imu.accelerometer_noise_density, "m/s^2/sqrt(Hz)");
  line("accelerometer_random_walk", imu.accelerometer_random_walk, "m/s^3/sqrt(Hz)");
  line("gyroscope_noise_density", imu.gyroscope_noise_density, "rad/s/sqrt(Hz)");
  line("gyroscope_random_walk", imu.gyroscope_random_walk, "rad/s^2/sqrt(Hz)");
  return s;
}

}  // namespace imualign::noise
