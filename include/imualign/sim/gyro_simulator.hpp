#pragma once
// Simulated gyro triad on a rate table: measured = Q(S(M * omega_global + b + noise)),
// with omega_global from TableMotion and noise from GyroNoiseGenerator. Samples at
// t_k = k / sample_rate_hz over the whole schedule, streamed to a callback so that long
// logs need no memory.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "imualign/core/samples.hpp"
#include "imualign/core/sensor_model.hpp"
#include "imualign/sim/gyro_noise.hpp"
#include "imualign/sim/schedule.hpp"

namespace imualign::sim {

// Accepted sample rates (Hz): a MEMS gyro log is sampled at 1 Hz to 1 MHz; anything
// outside is a slip (mHz for Hz, a 1e308) and is refused by simulate_rate_table.
inline constexpr double kMinSampleRateHz = 1.0;
inline constexpr double kMaxSampleRateHz = 1e6;

struct GyroSimOptions {
  TriadModel truth;                     // actual M and bias
  GyroNoiseModel noise;                 // noise, LSB and range
  double sample_rate_hz = 2000.0;       // in [kMinSampleRateHz, kMaxSampleRateHz]
  std::uint64_t seed = 1;
  Eigen::Matrix3d R_actual_commanded = Eigen::Matrix3d::Identity();  // table-axis misalignment
  // Platform vibration: a sinusoidal angular rate per global axis, amplitude (rad/s) at
  // vibration_hz, with phases 0, 2pi/3, 4pi/3 on x, y, z. It is part of the actual rate.
  Eigen::Vector3d vibration_amplitude_rad_s = Eigen::Vector3d::Zero();
  double vibration_hz = 0.0;
};

using imualign::GyroSample;  // lives in core/samples.hpp

void simulate_rate_table(const RateTableSchedule& schedule, const GyroSimOptions& options,
                         const std::function<void(const GyroSample&)>& sink);
std::vector<GyroSample> simulate_rate_table(const RateTableSchedule& schedule, const GyroSimOptions& options);

}  // namespace imualign::sim
