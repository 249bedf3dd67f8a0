#pragma once
// Numbers written by the exporters (io/kalibr_imu, io/imu_intrinsics, io/imu_tk, io/imucal):
// shortest text that reads back to the same double (%.17g), always with a decimal point or
// exponent so YAML and JSON readers see a float, and never a non-finite value.
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace imualign::io::detail {

inline std::string exact_number(double v, const std::string& what) {
  if (!std::isfinite(v)) throw std::invalid_argument(what + ": not a finite number (" + std::to_string(v) + "); nothing written");
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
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
