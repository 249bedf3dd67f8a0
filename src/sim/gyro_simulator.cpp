#include <Eigen/Dense>
#include "imualign/sim/gyro_simulator.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

#include "imualign/sim/table_motion.hpp"

namespace imualign::sim {

void simulate_rate_table(const RateTableSchedule& schedule, const GyroSimOptions& options,
                         const std::function<void(const GyroSample&)>& sink) {
  if (!(options.sample_rate_hz >= kMinSampleRateHz && options.sample_rate_hz <= kMaxSampleRateHz)) {
    char msg[160];
    std::snprintf(msg, sizeof msg, "simulate: sample_rate_hz %g is outside [%g, %g] Hz", options.sample_rate_hz,
                  kMinSampleRateHz, kMaxSampleRateHz);
    throw std::invalid_argument(msg);
  }
  TableMotion motion(schedule, options.R_actual_commanded);
  const double total_s = motion.timeline().back().t_end_s;
  // The sample count must be a finite integer that a long long and a double index hold
  // exactly (a cast of inf or of more than 2^63 is undefined: it gave a header-only log).
  const double count = std::floor(total_s * options.sample_rate_hz) + 1.0;
  if (!(count >= 2.0 && count <= 9007199254740992.0)) {
    char msg[200];
    std::snprintf(msg, sizeof msg, "simulate: %.6g s at %g Hz gives %.4g samples; expected 2 to 2^53", total_s,
                  options.sample_rate_hz, count);
    throw std::invalid_argument(msg);
  }
  GyroNoiseGenerator noise(options.noise, options.sample_rate_hz, options.seed, total_s);
  const auto n = static_cast<long long>(count);
  GyroSample s;
  for (long long k = 0; k < n; ++k) {
    s.t_s = static_cast<double>(k) / options.sample_rate_hz;
    s.actual_omega_global_rad_s = motion.omega_global_rad_s(s.t_s);
    if (options.vibration_hz > 0.0) {
      for (int i = 0; i < 3; ++i) {
        s.actual_omega_global_rad_s(i) += options.vibration_amplitude_rad_s(i) *
                                          std::sin(2.0 * std::numbers::pi * options.vibration_hz * s.t_s + 2.0 * std::numbers::pi * i / 3.0);
      }
    }
    const Eigen::Vector3d raw = options.truth.measure(s.actual_omega_global_rad_s) + noise.next();
    s.measured_rad_s = quantize_and_saturate(raw, options.noise, s.saturated);
    sink(s);
  }
}

std::vector<GyroSample> simulate_rate_table(const RateTableSchedule& schedule, const GyroSimOptions& options) {
  std::vector<GyroSample> out;
  simulate_rate_table(schedule, options, [&](const GyroSample& s) { out.push_back(s); });
  return out;
}

}  // namespace imualign::sim
