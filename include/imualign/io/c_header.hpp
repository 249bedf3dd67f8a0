#pragma once
// C header generated from a calibration, for firmware (docs/format_c_header.md):
//
//   static const float <name>_A[3][3]          correction matrix A = M^-1, row-major
//   static const float <name>_bias_<unit>[3]   bias in the raw samples' unit (dps or rad_s)
//   #define <NAME>_CALIBRATION_F { A, bias }    initializer of imualign_calibration_f
//
// to be used with include/imualign/runtime/correct.hpp: corrected = A (raw - bias).
// Floats are written with 9 significant digits, which round-trip every float exactly.
#include <string>
#include <string_view>

#include "imualign/core/sensor_model.hpp"

namespace imualign::io {

enum class HeaderRateUnit { kDegPerSecond, kRadPerSecond };

struct CHeaderOptions {
  std::string name = "imualign_gyro";  // C identifier prefix: [A-Za-z_][A-Za-z0-9_]*
  HeaderRateUnit unit = HeaderRateUnit::kDegPerSecond;
  std::string source;                  // e.g. "cal.json (sha256 ...)", written in the comment
};

// Text made safe inside a C comment: control characters, non-ASCII bytes, backslashes and
// the second character of "*/", "/*" and "??" are written as \xNN, so no string (a path, a
// method, a note) can end the comment, open a nested one or splice lines.
std::string c_comment_text(std::string_view text);

// Throws std::invalid_argument for a name that is not a C identifier or a number that is
// not finite or beyond the range of float (nothing is written), GeometryError for a
// singular M.
std::string calibration_c_header(const TriadModel& model, const CHeaderOptions& options = {});

}  // namespace imualign::io
