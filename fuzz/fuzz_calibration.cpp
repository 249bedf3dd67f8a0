// Fuzz target: calibration JSON as `apply` reads it (a file that reads must give a model
// whose correction is finite or be refused by make_correction), and the OpenVINS/Kalibr
// intrinsics YAML reader, and the readers of the other exports (Kalibr imu.yaml, imu_tk
// .calib, imucal JSON): values or an InputError.
#include <cstdint>

#include "fuzz_input.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/io/calibration_file.hpp"
#include "imualign/io/imu_intrinsics.hpp"
#include "imualign/io/imu_tk.hpp"
#include "imualign/io/imucal.hpp"
#include "imualign/io/json.hpp"
#include "imualign/io/kalibr_imu.hpp"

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
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    imualign::io::parse_imu_chain_yaml(text, "fuzz.yaml");
  } catch (const imualign::InputError&) {
  }
  try {
    imualign::io::parse_kalibr_imu_yaml(text, "fuzz.yaml");
  } catch (const imualign::InputError&) {
  }
  try {
    const auto t = imualign::io::parse_imu_tk_calib(text, "fuzz.calib");
    if (!t.T.allFinite() || !t.K.allFinite() || !t.B.allFinite()) __builtin_trap();
  } catch (const imualign::InputError&) {
  }
  try {
    imualign::io::imucal_from_json(imualign::io::parse_json(text, "fuzz.json"), "fuzz.json");
  } catch (const imualign::InputError&) {
  }
  return 0;
}
