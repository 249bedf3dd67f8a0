#include "imualign/noise/total_family.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace imualign::noise {

long long mtotdev_max_m(long long phase_points) { return phase_points / 3; }

double mtotvar_bias(int alpha) {
  static constexpr double kBias[5] = {0.94, 0.83, 0.73, 0.70, 0.69};  // alpha = 2 .. -2
  if (alpha < -2 || alpha > 2) throw std::invalid_argument("MTOTVAR bias: noise type alpha must be from -2 to 2");
  return kBias[2 - alpha];
}

namespace {

// Sum over the N - 3m + 1 subsequences of their mean squared cluster second difference,
// in units of x^2 (m-point cluster sums divided by m).
long double mtot_sum(const double* x, long long np, long long m) {
  const long long len = 3 * m;
  std::vector<double> star(static_cast<std::size_t>(9 * m));
  long double total = 0;
  const long long h1 = len / 2, h2 = (len + 1) / 2;  // first half [0, h1), last half [h2, len)
  const double dist = static_cast<double>(len - h1);  // distance between the half centres
  for (long long i = 0; i + len <= np; ++i) {
    const double* xs = x + i;
    long double s1 = 0, s2 = 0;
    for (long long k = 0; k < h1; ++k) s1 += xs[k];
    for (long long k = h2; k < len; ++k) s2 += xs[k];
    const double slope = static_cast<double>((s2 / static_cast<long double>(len - h2) - s1 / static_cast<long double>(h1)) / dist);
    // star = mirror, detrended subsequence, mirror.
    for (long long k = 0; k < len; ++k) {
      const double v = xs[k] - slope * static_cast<double>(k);
      star[static_cast<std::size_t>(len + k)] = v;
      star[static_cast<std::size_t>(len - 1 - k)] = v;
      star[static_cast<std::size_t>(3 * len - 1 - k)] = v;
    }
    long double a = 0, b = 0, c = 0;
    for (long long k = 0; k < m; ++k) {
      a += star[static_cast<std::size_t>(k)];
      b += star[static_cast<std::size_t>(m + k)];
      c += star[static_cast<std::size_t>(2 * m + k)];
    }
    long double sq = 0;
    for (long long j = 0; j < 6 * m; ++j) {
      if (j > 0) {
        a += star[static_cast<std::size_t>(j + m - 1)] - star[static_cast<std::size_t>(j - 1)];
        b += star[static_cast<std::size_t>(j + 2 * m - 1)] - star[static_cast<std::size_t>(j + m - 1)];
        c += star[static_cast<std::size_t>(j + 3 * m - 1)] - star[static_cast<std::size_t>(j + 2 * m - 1)];
      }
      const long double d = (a - 2 * b + c) / static_cast<long double>(m);
      sq += d * d;
    }
    total += sq / static_cast<long double>(6 * m);
  }
  return total;
}

std::vector<RawDeviation> compute(const PhaseSeries& p, std::span<const long long> ms, bool time) {
  const long long np = p.size;
  std::vector<RawDeviation> out;
  out.reserve(ms.size());
  for (const long long m : ms) {
    if (m < 1 || m > mtotdev_max_m(np)) {
      throw std::invalid_argument("MTOTDEV: averaging factor " + std::to_string(m) + " is outside 1.." +
                                  std::to_string(mtotdev_max_m(np)) + " for " + std::to_string(np) + " phase points");
    }
    const long long n = np - 3 * m + 1;
    const long double tau = static_cast<long double>(m) * p.tau0_s;
    const long double var = mtot_sum(p.data(), np, m) / (2 * tau * tau * static_cast<long double>(n));
    double dev = static_cast<double>(std::sqrt(var)) * p.scale;
    if (time) dev *= static_cast<double>(tau) / std::sqrt(3.0);
    out.push_back({m, static_cast<double>(tau), n, dev});
  }
  return out;
}

}  // namespace

long long htotdev_max_m(long long phase_points) { return (phase_points - 1) / 3; }

double htotvar_bias(int alpha) {
  static constexpr double kBias[7] = {1.0, 1.0, 0.995, 0.851, 0.771, 0.717, 0.679};  // alpha = 2 .. -4
  if (alpha < -4 || alpha > 2) throw std::invalid_argument("HTOTVAR bias: noise type alpha must be from -4 to 2");
  return kBias[2 - alpha];
}

std::vector<RawDeviation> htotdev(const PhaseSeries& p, std::span<const long long> ms) {
  const long long np = p.size;
  std::vector<RawDeviation> out;
  out.reserve(ms.size());
  std::vector<double> y;
  for (const long long m : ms) {
    if (m < 1 || m > htotdev_max_m(np)) {
      throw std::invalid_argument("HTOTDEV: averaging factor " + std::to_string(m) + " is outside 1.." +
                                  std::to_string(htotdev_max_m(np)) + " for " + std::to_string(np) + " phase points");
    }
    if (m == 1) {
      const long long one[1] = {1};
      out.push_back(compute_deviations(p, Estimator::kOhdev, one)[0]);
      continue;
    }
    if (y.empty()) {
      y.resize(static_cast<std::size_t>(np - 1));
      for (long long i = 0; i + 1 < np; ++i) y[static_cast<std::size_t>(i)] = p.data()[i + 1] - p.data()[i];
    }
    const long long ny = np - 1, n = ny - 3 * m + 1;
    // mtot_sum gives sum over subsequences of <((a - 2b + c)/m)^2>; HVAR carries 1/6.
    const long double var = mtot_sum(y.data(), ny, m) / (6 * static_cast<long double>(n));
    const double dev = static_cast<double>(std::sqrt(var)) * p.scale / p.tau0_s;
    out.push_back({m, static_cast<double>(m) * p.tau0_s, n, dev});
  }
  return out;
}

std::vector<RawDeviation> mtotdev(const PhaseSeries& phase, std::span<const long long> ms) { return compute(phase, ms, false); }
std::vector<RawDeviation> ttotdev(const PhaseSeries& phase, std::span<const long long> ms) { return compute(phase, ms, true); }

}  // namespace imualign::noise
