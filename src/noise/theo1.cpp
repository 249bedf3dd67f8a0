#include "imualign/noise/theo1.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace imualign::noise {

std::vector<RawDeviation> theo1(const PhaseSeries& p, std::span<const long long> ms) {
  const long long np = p.size;
  const double* x = p.data();
  std::vector<RawDeviation> out;
  out.reserve(ms.size());
  for (const long long m : ms) {
    if (m < 2 || m > np - 1 || m % 2 != 0) {
      throw std::invalid_argument("THEO1: averaging factor " + std::to_string(m) + " must be even and from 2 to " +
                                  std::to_string(np - 1) + " for " + std::to_string(np) + " phase points");
    }
    const long long h = m / 2;
    long double total = 0;
    for (long long i = 0; i + m < np; ++i) {
      long double s = 0;
      for (long long d = 0; d < h; ++d) {
        const long double v = (x[i] - x[i - d + h]) + (x[i + m] - x[i + d + h]);
        s += v * v / static_cast<long double>(h - d);
      }
      total += s;
    }
    const long double mt = static_cast<long double>(m);
    const long double var = total / (0.75L * mt * mt * static_cast<long double>(np - m));
    const double dev = static_cast<double>(std::sqrt(var)) * p.scale / p.tau0_s;
    out.push_back({m, 0.75 * static_cast<double>(m) * p.tau0_s, (np - m) * h, dev});
  }
  return out;
}

}  // namespace imualign::noise
