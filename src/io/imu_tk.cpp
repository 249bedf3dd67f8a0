#include "imualign/io/imu_tk.hpp"

#include <stdexcept>
#include <string_view>

#include "imualign/core/errors.hpp"
#include "imualign/io/atomic_file.hpp"
#include "imualign/io/csv.hpp"
#include "export_number.hpp"

namespace imualign::io {

ImuTkTriad imu_tk_triad(const TriadEstimate& e) {
  const char* sensor = sensor_kind_name(e.kind);
  if (!e.A.allFinite() || !e.bias_si.allFinite()) {
    throw std::invalid_argument(std::string("imu-tk: the ") + sensor + " A or bias is not finite");
  }
  ImuTkTriad t;
  for (int j = 0; j < 3; ++j) {
    if (!(e.A(j, j) > 0)) {
      throw std::invalid_argument(std::string("imu-tk: the ") + sensor + " A(" + std::to_string(j) + "," + std::to_string(j) +
                                  ") = " + std::to_string(e.A(j, j)) +
                                  " is not positive: imu_tk's scale factors are positive (an axis flipped or swapped "
                                  "cannot be written as T K)");
    }
    t.K(j, j) = e.A(j, j);
  }
  // Column j of A is K_jj times column j of T.
  for (int j = 0; j < 3; ++j) t.T.col(j) = e.A.col(j) / t.K(j, j);
  for (int j = 0; j < 3; ++j) t.T(j, j) = 1.0;  // exactly, as imu_tk's constructor writes it
  t.B = e.bias_si;
  return t;
}

std::string imu_tk_calib_text(const ImuTkTriad& t) {
  std::string s;
  auto row = [&](auto get) {
    for (int j = 0; j < 3; ++j) {
      if (j) s += ' ';
      s += detail::exact_number(get(j), "imu-tk");
    }
    s += "\n";
  };
  for (int i = 0; i < 3; ++i) row([&](int j) { return t.T(i, j); });
  s += "\n";
  for (int i = 0; i < 3; ++i) row([&](int j) { return t.K(i, j); });
  s += "\n";
  for (int i = 0; i < 3; ++i) s += detail::exact_number(t.B(i), "imu-tk") + "\n";
  s += "\n";
  return s;
}

ImuTkTriad parse_imu_tk_calib(const std::string& text, const std::string& file) {
  double v[21];
  int n = 0;
  std::size_t line = 1, col = 1, i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      col = 1;
      ++i;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') {
      ++col;
      ++i;
      continue;
    }
    std::size_t end = i;
    while (end < text.size() && text[end] != ' ' && text[end] != '\t' && text[end] != '\r' && text[end] != '\n') ++end;
    const std::string_view token(text.data() + i, end - i);
    if (n == 21) throw InputError(file, line, col, "unexpected '" + std::string(token) + "' after the 21 numbers of an imu_tk .calib file");
    const char* what = n < 9 ? "misalignment matrix entry" : n < 18 ? "scale matrix entry" : "bias";
    v[n] = parse_finite(token, file, line, col, what);
    ++n;
    col += end - i;
    i = end;
  }
  if (n < 21) {
    throw InputError(file, line, col, "expected 21 numbers (misalignment 3x3, scale 3x3, bias 3), found " + std::to_string(n));
  }
  ImuTkTriad t;
  for (int k = 0; k < 9; ++k) t.T(k / 3, k % 3) = v[k];
  for (int k = 0; k < 9; ++k) t.K(k / 3, k % 3) = v[9 + k];
  for (int k = 0; k < 3; ++k) t.B(k) = v[18 + k];
  return t;
}

ImuTkTriad read_imu_tk_calib(const std::string& path) { return parse_imu_tk_calib(read_file(path), path); }

}  // namespace imualign::io
