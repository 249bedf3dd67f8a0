// Fuzz target: IMU CSV logs (accelerometer + gyro), imu_tk matrix-file pairs (the input as
// both files) and imucal annotated sessions. Either a consistent log or an InputError.
#include <cmath>
#include <cstdint>

#include "fuzz_input.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/io/imu_log.hpp"

namespace {

void check_log(const imualign::io::ImuLog& log) {
  if (log.t_s.size() != log.accel_m_s2.size() || log.t_s.size() != log.gyro_rad_s.size()) __builtin_trap();
  for (std::size_t k = 1; k < log.t_s.size(); ++k) {
    if (!(log.t_s[k] > log.t_s[k - 1])) __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  imualign::fuzz::MemFile in(data, size);
  for (bool rebuild : {false, true}) {
    imualign::io::ImuLogReadOptions o;
    o.rebuild_time = rebuild;
    try {
      check_log(imualign::io::read_imu_csv(in.path(), o));
    } catch (const imualign::InputError&) {
    }
    try {
      check_log(imualign::io::read_imu_tk_pair(in.path(), in.path(), o));
    } catch (const imualign::InputError&) {
    }
  }
  try {
    const auto s = imualign::io::read_imucal_annotated(in.path());
    if (s.part.size() != s.accel_raw.size() || s.part.size() != s.gyro_raw.size()) __builtin_trap();
  } catch (const imualign::InputError&) {
  }
  return 0;
}
