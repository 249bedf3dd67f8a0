#pragma once
// C header generated from an IMU calibration, for firmware (docs/format_c_header.md).
// Version 2 of the header: only macros (no objects, so no unused-variable warning in C),
// for include/imualign/runtime/correct.hpp:
//
//   #define <NAME>_FORMAT_VERSION 2
//   #define <NAME>_HAS_GYRO 0|1, <NAME>_HAS_ACCEL 0|1, <NAME>_HAS_G_SENSITIVITY 0|1
//   #define <NAME>_GYRO_A {{..},{..},{..}}          A_g = M_g^-1, row-major, dimensionless
//   #define <NAME>_GYRO_BIAS_<DPS|RAD_S> {..}       gyro bias in the raw rate unit
//   #define <NAME>_ACCEL_A {{..},{..},{..}}         A_a = M_a^-1
//   #define <NAME>_ACCEL_BIAS_M_S2 {..}             accelerometer bias, m/s^2
//   #define <NAME>_K_GA_<DPS|RAD_S>_PER_M_S2 {{..}} gyro g-sensitivity K_ga
//   #define <NAME>_IMU_CALIBRATION_<D|F> {..}       initializer of imualign_imu_calibration_d/_f
//
// Correction (docs/firmware.md): a_c = A_a (a - b_a);  w_c = A_g (w - b_g - K_ga a_c).
// A sensor the calibration lacks is written as A = I, b = 0 with HAS_... 0 (the runtime
// passes it through). Every number is the shortest text that reads back exactly (a double:
// at most 17 significant digits; a float: at most 9).
#include <string>
#include <string_view>

#include "imualign/core/estimate.hpp"
#include "imualign/core/sensor_model.hpp"

namespace imualign::io {

enum class HeaderRateUnit { kDegPerSecond, kRadPerSecond };
enum class HeaderScalar { kDouble, kFloat };

struct CHeaderOptions {
  std::string name = "imualign_imu";   // C identifier prefix: [A-Za-z_][A-Za-z0-9_]*
  HeaderRateUnit unit = HeaderRateUnit::kDegPerSecond;  // of the raw gyro samples, the bias and K_ga
  std::string source;                  // e.g. "cal.json (sha256 ...)", written in the comment (escaped)
  HeaderScalar scalar = HeaderScalar::kDouble;  // double: bit for bit with `apply`
};

// Text safe inside a C block comment: control characters, non-ASCII bytes, backslashes and
// the second character of "*/", "/*" and "??" are written as \xNN, so no string (a path, a
// method, a note) can end the comment, open a nested one, form a trigraph or splice lines.
std::string c_comment_text(const std::string& text);

// Throws std::invalid_argument for a name that is not a C identifier, for a non-finite
// number or, with HeaderScalar::kFloat, a number outside the float range; nothing is
// returned then.
std::string imu_calibration_c_header(const ImuCalibration& cal, const CHeaderOptions& options = {});

// A gyro-only calibration from a TriadModel (kept for the Python module): the same writer.
std::string calibration_c_header(const TriadModel& model, const CHeaderOptions& options = {});

}  // namespace imualign::io
