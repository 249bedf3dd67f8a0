// Segment noise against closed forms (issue 18): the IEEE 952 coefficients of
// noise_fit_from_terms written here as literals (3 Q^2, N^2, (2 ln 2 / pi) B^2 =
// 0.4412712003053032 B^2, K^2 / 3), and fit_segment_noise on simulated white rate noise of
// standard deviation s, whose Allan variance is s^2 dt / tau.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "imualign/calib/segment_noise.hpp"

using namespace imualign;

namespace {

TEST(SegmentNoiseClosedForm, FromTermsUsesTheIeee952Coefficients) {
  const double Q = 2e-5, N = 3e-4, B = 5e-5, K = 7e-6;
  const auto f = calib::noise_fit_from_terms(Q, N, B, K);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(f.q(i), 3 * Q * Q, 1e-15 * 3 * Q * Q);
    EXPECT_NEAR(f.w(i), N * N, 1e-15 * N * N);
    EXPECT_NEAR(f.f(i), 0.4412712003053032 * B * B, 1e-14 * B * B);
    EXPECT_NEAR(f.r(i), K * K / 3, 1e-15 * K * K);
  }
  // and the variance at tau is their sum
  const double tau = 2.5;
  EXPECT_NEAR(f.variance_rad2_s2(tau)(0),
              3 * Q * Q / (tau * tau) + N * N / tau + 0.4412712003053032 * B * B + K * K * tau / 3, 1e-20);
}

std::vector<calib::Segment> segments_of(std::size_t total, std::size_t per) {
  std::vector<calib::Segment> segs;
  for (std::size_t first = 0; first + per <= total; first += per) {
    calib::Segment s;
    s.first = first;
    s.count = per;
    segs.push_back(s);
  }
  return segs;
}

void set_means(const std::vector<Eigen::Vector3d>& x, std::vector<calib::Segment>& segs) {
  for (auto& s : segs) {
    s.mean_measured_rad_s.setZero();
    for (std::size_t k = s.first; k < s.first + s.count; ++k) s.mean_measured_rad_s += x[k];
    s.mean_measured_rad_s /= static_cast<double>(s.count);
  }
}

TEST(SegmentNoiseClosedForm, WhiteRateNoise) {
  // Six segments of 20 s at 200 Hz, white noise s = 0.01 rad/s: w = s^2 dt = 5e-7 rad^2/s.
  const double dt = 0.005, s = 0.01;
  std::mt19937_64 g(21);
  std::normal_distribution<double> n(0.0, s);
  std::vector<Eigen::Vector3d> x(6 * 4000);
  for (auto& v : x) v = Eigen::Vector3d(n(g), n(g), n(g));
  auto segs = segments_of(x.size(), 4000);
  set_means(x, segs);
  const auto f = calib::fit_segment_noise(x, segs, dt);
  for (int i = 0; i < 3; ++i) {
    // Within the fitted range (cluster sizes 1 .. 1000 samples): s^2 dt / tau. At tau = dt
    // the estimate rests on 24,000 terms (1 sigma 1 %), at 0.1 s on 1,200 clusters (3 %).
    EXPECT_NEAR(f.variance_rad2_s2(dt)(i) / (s * s), 1.0, 0.05) << i;
    EXPECT_NEAR(f.variance_rad2_s2(0.1)(i) / (s * s * dt / 0.1), 1.0, 0.12) << i;
    EXPECT_NEAR(f.w(i) / (s * s * dt), 1.0, 0.05) << i;
  }
}

}  // namespace
