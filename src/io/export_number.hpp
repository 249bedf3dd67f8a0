#pragma once
// Numbers written by the exporters (io/kalibr_imu, io/imu_intrinsics, io/imu_tk, io/imucal):
// the shortest %g text that reads back to the same double (at most 17 significant digits),
// always with a decimal point or exponent so YAML and JSON readers see a float, and never a
// non-finite value.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace imualign::io::detail {

// The shortest "%.<p>g" text that reads back as v (p <= 17), or as the float v when
// `as_float` (p <= 9); a number of at least 1 keeps all its integer digits rather than an
// exponent ("100", not "1e+02").
inline std::string shortest_round_trip(double v, bool as_float = false) {
  char buf[48];
  int p = 1;
  for (; p < (as_float ? 9 : 17); ++p) {
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (as_float ? std::strtof(buf, nullptr) == static_cast<float>(v) : std::strtod(buf, nullptr) == v) break;
  }
  const double a = std::fabs(v);
  if (a >= 1 && a < 1e17) {
    char digits[48];
    const int n = std::snprintf(digits, sizeof digits, "%.0f", std::floor(a));
    if (n > p) p = n;
  }
  std::snprintf(buf, sizeof buf, "%.*g", p, v);
  return buf;
}

// A '.' in the mantissa ("2e-06" -> "2.0e-06", "3" -> "3.0"): YAML 1.1 (PyYAML, as Kalibr
// reads) takes a number without one for a string.
inline std::string with_decimal_point(std::string s) {
  if (s.find('.') != std::string::npos || s.find_first_of("ni") != std::string::npos) return s;
  const auto e = s.find_first_of("eE");
  if (e == std::string::npos) return s + ".0";
  return s.insert(e, ".0");
}

inline std::string exact_number(double v, const std::string& what) {
  if (!std::isfinite(v)) throw std::invalid_argument(what + ": not a finite number (" + std::to_string(v) + "); nothing written");
  return with_decimal_point(shortest_round_trip(v));
}

// Text as comment lines, each "<prefix><line>\n": split at '\n', every other control
// character (CR, tab, ...) and DEL replaced by '?', so that no comment ends early.
inline std::string comment_lines(const std::string& text, const std::string& prefix) {
  std::string out, line;
  auto flush = [&] {
    out += prefix + line + "\n";
    line.clear();
  };
  for (char c : text) {
    if (c == '\n') {
      flush();
    } else {
      const auto u = static_cast<unsigned char>(c);
      line += (u < 0x20 || u == 0x7f) ? '?' : c;
    }
  }
  if (!line.empty()) flush();
  return out;
}

}  // namespace imualign::io::detail
