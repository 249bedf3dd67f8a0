#include "imualign/calib/segment_outliers.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace imualign::calib {
namespace {

double median_of(std::vector<double>& v) {
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  if (v.size() % 2 == 1) return *mid;
  const double hi = *mid;
  return 0.5 * (hi + *std::max_element(v.begin(), mid));
}

// Median of the up to 8 neighbours of sample k inside [first, first + count), axis ch.
double neighbour_median(const std::vector<Eigen::Vector3d>& g, std::size_t first, std::size_t count, std::size_t k,
                        int ch, std::vector<double>& buf) {
  buf.clear();
  const std::size_t lo = k >= first + 4 ? k - 4 : first;
  const std::size_t hi = std::min(first + count, k + 5);
  for (std::size_t i = lo; i < hi; ++i) {
    if (i != k) buf.push_back(g[i](ch));
  }
  return median_of(buf);
}

}  // namespace

OutlierReport reject_segment_outliers(const io::GyroLog& log, std::vector<Segment>& segments, const OutlierOptions& o) {
  const auto& g = log.rate_sensor_rad_s;
  OutlierReport rep;
  rep.threshold_sigma = o.threshold_sigma;
  std::vector<double> d, buf;
  const double spread = std::sqrt(1.0 + std::numbers::pi / 16.0);
  for (Segment& s : segments) {
    s.outliers = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    std::size_t kept = 0;
    Eigen::Vector3d sigma = Eigen::Vector3d::Zero();
    const bool test = o.enabled && s.count >= 9;
    if (test) {
      for (int ch = 0; ch < 3; ++ch) {
        d.resize(s.count - 1);
        for (std::size_t k = 0; k + 1 < s.count; ++k) d[k] = g[s.first + k + 1](ch) - g[s.first + k](ch);
        const double dmed = median_of(d);
        for (double& x : d) x = std::fabs(x - dmed);
        sigma(ch) = median_of(d) / (0.6745 * std::sqrt(2.0)) * spread;
      }
    }
    for (std::size_t k = s.first; k < s.first + s.count; ++k) {
      bool bad = false;
      for (int ch = 0; test && ch < 3 && !bad; ++ch) {
        // sigma 0: no noise to judge against (noise-free or coarsely quantised data).
        if (!(sigma(ch) > 0)) continue;
        const double m = neighbour_median(g, s.first, s.count, k, ch, buf);
        bad = std::fabs(g[k](ch) - m) > o.threshold_sigma * sigma(ch);
      }
      if (bad) {
        ++s.outliers;
        rep.rejected.push_back(k);
      } else {
        sum += g[k];
        ++kept;
      }
    }
    if (kept > 0) s.mean_measured_rad_s = sum / static_cast<double>(kept);
    rep.per_segment.push_back(s.outliers);
    rep.total += s.outliers;
  }
  return rep;
}

std::vector<Eigen::Vector3d> cleaned_rates(const io::GyroLog& log, const OutlierReport& report) {
  std::vector<Eigen::Vector3d> out = log.rate_sensor_rad_s;
  const auto& g = log.rate_sensor_rad_s;
  std::vector<double> buf;
  std::vector<char> bad(g.size(), 0);
  for (std::size_t k : report.rejected) bad[k] = 1;
  for (std::size_t k : report.rejected) {
    for (int ch = 0; ch < 3; ++ch) {
      buf.clear();
      for (std::size_t i = k >= 4 ? k - 4 : 0; i < std::min(g.size(), k + 5); ++i) {
        if (!bad[i]) buf.push_back(g[i](ch));
      }
      if (!buf.empty()) out[k](ch) = median_of(buf);
    }
  }
  return out;
}

}  // namespace imualign::calib
