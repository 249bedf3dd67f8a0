#include "imualign/noise/time_error.hpp"

#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>

namespace imualign::noise {

namespace {

void check(std::span<const double> x, double tau0_s, std::span<const long long> ms, const char* what) {
  const long long n = static_cast<long long>(x.size());
  if (n < 2) throw std::invalid_argument(std::string(what) + ": need at least 2 phase points");
  if (!(tau0_s > 0) || !std::isfinite(tau0_s)) throw std::invalid_argument(std::string(what) + ": tau0 must be positive");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i])) {
      throw std::invalid_argument(std::string(what) + ": phase point " + std::to_string(i) + " is not a finite number");
    }
  }
  for (const long long m : ms) {
    if (m < 1 || m > n - 1) {
      throw std::invalid_argument(std::string(what) + ": averaging factor " + std::to_string(m) + " is outside 1.." +
                                  std::to_string(n - 1) + " for " + std::to_string(n) + " phase points");
    }
  }
}

// Largest max - min over the N - m windows of m + 1 consecutive points (index deques of the
// running maximum and minimum, each index pushed and popped once).
double mtie_one(std::span<const double> x, long long m) {
  const long long n = static_cast<long long>(x.size());
  std::deque<long long> hi, lo;
  double worst = 0;
  for (long long i = 0; i < n; ++i) {
    const double v = x[static_cast<std::size_t>(i)];
    while (!hi.empty() && x[static_cast<std::size_t>(hi.back())] <= v) hi.pop_back();
    while (!lo.empty() && x[static_cast<std::size_t>(lo.back())] >= v) lo.pop_back();
    hi.push_back(i);
    lo.push_back(i);
    if (hi.front() <= i - m - 1) hi.pop_front();
    if (lo.front() <= i - m - 1) lo.pop_front();
    if (i >= m) {
      const double range = x[static_cast<std::size_t>(hi.front())] - x[static_cast<std::size_t>(lo.front())];
      if (range > worst) worst = range;
    }
  }
  return worst;
}

}  // namespace

std::vector<TimeErrorPoint> mtie(std::span<const double> x, double tau0_s, std::span<const long long> ms) {
  check(x, tau0_s, ms, "MTIE");
  std::vector<TimeErrorPoint> out;
  out.reserve(ms.size());
  const long long n = static_cast<long long>(x.size());
  for (const long long m : ms) out.push_back({m, static_cast<double>(m) * tau0_s, n - m, mtie_one(x, m)});
  return out;
}

std::vector<TimeErrorPoint> tie_rms(std::span<const double> x, double tau0_s, std::span<const long long> ms) {
  check(x, tau0_s, ms, "TIE rms");
  std::vector<TimeErrorPoint> out;
  out.reserve(ms.size());
  const long long n = static_cast<long long>(x.size());
  for (const long long m : ms) {
    long double s = 0;
    for (long long k = 0; k + m < n; ++k) {
      const long double d = static_cast<long double>(x[static_cast<std::size_t>(k + m)]) - x[static_cast<std::size_t>(k)];
      s += d * d;
    }
    out.push_back({m, static_cast<double>(m) * tau0_s, n - m, static_cast<double>(std::sqrt(s / static_cast<long double>(n - m)))});
  }
  return out;
}

}  // namespace imualign::noise
