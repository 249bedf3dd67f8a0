// Fuzz target: calibration JSON as `apply` reads it (a file that reads must give a model
// whose correction is finite or be refused by make_correction), and the OpenVINS/Kalibr
// intrinsics YAML reader (values or an InputError).
#include <cstdint>

#include "fuzz_input.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/io/calibration_file.hpp"
#include "imualign/io/imu_intrinsics.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  imualign::fuzz::MemFile in(data, size);
  try {
    const auto cal = imualign::io::read_calibration_file(in.path());
    try {
      const auto c = imualign::make_correction(cal.model);
      if (!c.A.allFinite()) __builtin_trap();
    } catch (const imualign::GeometryError&) {
    }
  } catch (const imualign::InputError&) {
  }
  try {
    imualign::io::parse_imu_chain_yaml(std::string(reinterpret_cast<const char*>(data), size), "fuzz.yaml");
  } catch (const imualign::InputError&) {
  }
  return 0;
}
