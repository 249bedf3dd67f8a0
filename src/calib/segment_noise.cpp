#include "imualign/calib/segment_noise.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace imualign::calib {

SegmentNoiseFit fit_segment_noise(const std::vector<Eigen::Vector3d>& rate, const std::vector<Segment>& segments,
                                  double dt, bool robust) {
  SegmentNoiseFit fit;
  // Pooled sums of squared differences of adjacent cluster means, per cluster size.
  std::vector<std::size_t> sizes;
  for (std::size_t m = 1;; m *= 2) {
    bool any = false;
    for (const auto& s : segments) any = any || 3 * m <= s.count;
    if (!any) break;
    sizes.push_back(m);
  }
  if (sizes.empty()) return fit;
  std::vector<Eigen::Vector3d> sum_sq(sizes.size(), Eigen::Vector3d::Zero());
  std::vector<double> terms(sizes.size(), 0.0);
  std::vector<double> independent(sizes.size(), 0.0);
  std::vector<std::array<std::vector<double>, 3>> pooled(robust ? sizes.size() : 0);
  std::vector<Eigen::Vector3d> cum;
  for (const auto& s : segments) {
    if (s.count < 8) continue;
    // Cumulative sums of the segment's samples about its mean (keeps the sums small).
    cum.assign(s.count + 1, Eigen::Vector3d::Zero());
    for (std::size_t k = 0; k < s.count; ++k) cum[k + 1] = cum[k] + (rate[s.first + k] - s.mean_measured_rad_s);
    for (std::size_t a = 0; a < sizes.size(); ++a) {
      const std::size_t m = sizes[a];
      if (3 * m > s.count) continue;
      // Overlapping Allan variance: (ybar_{j+m} - ybar_j)^2 over all j (docs/math.md E51).
      for (std::size_t j = 0; j + 2 * m <= s.count; ++j) {
        const Eigen::Vector3d d = (cum[j + 2 * m] - 2.0 * cum[j + m] + cum[j]) / static_cast<double>(m);
        sum_sq[a] += d.cwiseAbs2();
        if (robust) {
          for (int ch = 0; ch < 3; ++ch) pooled[a][static_cast<std::size_t>(ch)].push_back(d(ch) * d(ch));
        }
      }
      terms[a] += static_cast<double>(s.count - 2 * m + 1);
      independent[a] += static_cast<double>(s.count) / static_cast<double>(m);
    }
  }
  // Weighted non-negative least squares, by trying every subset of the four terms.
  const auto n = static_cast<Eigen::Index>(sizes.size());
  for (int ch = 0; ch < 3; ++ch) {
    Eigen::VectorXd tau(n), avar(n), wgt(n);
    bool any_noise = false;
    for (Eigen::Index a = 0; a < n; ++a) {
      tau(a) = static_cast<double>(sizes[static_cast<std::size_t>(a)]) * dt;
      avar(a) = sum_sq[static_cast<std::size_t>(a)](ch) / (2.0 * terms[static_cast<std::size_t>(a)]);
      if (robust) {
        std::vector<double>& v = pooled[static_cast<std::size_t>(a)][static_cast<std::size_t>(ch)];
        if (!v.empty()) {
          auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
          std::nth_element(v.begin(), mid, v.end());
          avar(a) = *mid / (2.0 * 0.454936423119572);  // median of chi2_1 = 0.4549
        }
      }
      any_noise = any_noise || avar(a) > 0;
    }
    if (!any_noise) continue;
    for (Eigen::Index a = 0; a < n; ++a) {
      // Relative error of an Allan variance ~ 1/sqrt(number of independent clusters).
      const double rel2 = 1.0 / std::max(1.0, independent[static_cast<std::size_t>(a)]);
      wgt(a) = 1.0 / (rel2 * std::max(avar(a), 1e-300) * std::max(avar(a), 1e-300));
    }
    Eigen::MatrixXd basis(n, 4);
    for (Eigen::Index a = 0; a < n; ++a) basis.row(a) << 1.0 / (tau(a) * tau(a)), 1.0 / tau(a), 1.0, tau(a);
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector4d best_c = Eigen::Vector4d::Zero();
    // Only white noise and the flicker floor are fitted (masks over bits 1 and 2): within
    // segments of seconds the quantisation and random-walk terms are not separable from
    // them, and letting them in makes the extrapolation to the segment length unstable.
    for (int mask : {2, 4, 6}) {
      std::vector<int> cols;
      for (int c = 0; c < 4; ++c) {
        if (mask & (1 << c)) cols.push_back(c);
      }
      if (static_cast<Eigen::Index>(cols.size()) > n) continue;
      Eigen::MatrixXd B(n, static_cast<Eigen::Index>(cols.size()));
      for (std::size_t c = 0; c < cols.size(); ++c) B.col(static_cast<Eigen::Index>(c)) = basis.col(cols[c]);
      const Eigen::VectorXd sw = wgt.cwiseSqrt();
      const Eigen::VectorXd x = (sw.asDiagonal() * B).colPivHouseholderQr().solve(sw.cwiseProduct(avar));
      if ((x.array() < 0).any() || !x.allFinite()) continue;
      const double cost = (sw.cwiseProduct(B * x - avar)).squaredNorm();
      if (cost < best) {
        best = cost;
        best_c.setZero();
        for (std::size_t c = 0; c < cols.size(); ++c) best_c(cols[c]) = x(static_cast<Eigen::Index>(c));
      }
    }
    fit.q(ch) = best_c(0);
    fit.w(ch) = best_c(1);
    fit.f(ch) = best_c(2);
    fit.r(ch) = best_c(3);
  }
  fit.points = static_cast<int>(n);
  return fit;
}

SegmentNoiseFit noise_fit_from_terms(double Q, double N, double B, double K) {
  SegmentNoiseFit fit;
  fit.q.setConstant(3.0 * Q * Q);
  fit.w.setConstant(N * N);
  fit.f.setConstant(2.0 * std::log(2.0) / std::numbers::pi * B * B);  // docs/math.md E54 model
  fit.r.setConstant(K * K / 3.0);
  return fit;
}

void assign_segment_noise(const SegmentNoiseFit& fit, double dt, std::vector<Segment>& segments) {
  for (auto& s : segments) s.noise_var_rad2_s2 = fit.variance_rad2_s2(static_cast<double>(s.count) * dt);
}

}  // namespace imualign::calib
