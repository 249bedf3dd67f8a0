// Coefficients of every IEEE 952 noise term of the fit (issue 18). Two independent checks
// per term:
//  1. a curve written from the IEEE Std 952 closed forms with the coefficients as literals
//     here (3 Q^2/tau^2, N^2/tau, (2 ln 2/pi) B^2 = 0.4412712003053032 B^2, K^2 tau/3,
//     R^2 tau^2/2), not with noise_terms.cpp's constants or model_deviation();
//  2. a simulation that contains that term with a known value, generated here from its
//     definition (not with the library's simulator), fitted from its OADEV curve; the
//     tolerance is a multiple of the fit's own sigma.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "imualign/noise/allan.hpp"
#include "imualign/noise/noise_terms.hpp"

using namespace imualign::noise;

namespace {

constexpr double kFlickerIeee = 0.4412712003053032;  // 2 ln 2 / pi, IEEE Std 952-1997 Annex C

AllanCurve ieee_curve(double Q, double N, double B, double K, double R) {
  AllanCurve c;
  c.estimator = Estimator::kOadev;
  c.tau0_s = 0.01;
  c.samples = 10'000'000;
  for (double tau = 0.01; tau < 1e4; tau *= std::pow(10.0, 0.1)) {
    AllanPoint p;
    p.tau_s = tau;
    const double v = 3 * Q * Q / (tau * tau) + N * N / tau + kFlickerIeee * B * B + K * K * tau / 3 + R * R * tau * tau / 2;
    p.dev = std::sqrt(v);
    p.edf = 1e5 / tau;
    c.points.push_back(p);
  }
  return c;
}

// Present terms within rel of their value; absent ones below a level whose contribution to
// the variance is < 1e-6 of the ARW term's over the whole tau range (0.01 s to 1e4 s).
void expect_terms(const NoiseTerms& t, double Q, double N, double B, double K, double R, double rel) {
  EXPECT_NEAR(t.Q.value, Q, Q > 0 ? rel * Q : 1e-10) << "Q";
  EXPECT_NEAR(t.N.value, N, N > 0 ? rel * N : 1e-10) << "N";
  EXPECT_NEAR(t.B.value, B, B > 0 ? rel * B : 1e-10) << "B";
  EXPECT_NEAR(t.K.value, K, K > 0 ? rel * K : 1e-12) << "K";
  EXPECT_NEAR(t.R.value, R, R > 0 ? rel * R : 1e-14) << "R";
}

TEST(NoiseCoefficientsIeee952, EachTermWithArw) {
  // Each term with a white-noise (ARW) floor, so every coefficient is pinned on its own.
  const double N = 1e-4;
  expect_terms(fit_noise_terms(ieee_curve(0, N, 0, 0, 0)), 0, N, 0, 0, 0, 1e-6);
  expect_terms(fit_noise_terms(ieee_curve(2e-4, N, 0, 0, 0)), 2e-4, N, 0, 0, 0, 1e-6);
  expect_terms(fit_noise_terms(ieee_curve(0, N, 3e-5, 0, 0)), 0, N, 3e-5, 0, 0, 1e-6);
  expect_terms(fit_noise_terms(ieee_curve(0, N, 0, 2e-6, 0)), 0, N, 0, 2e-6, 0, 1e-6);
  expect_terms(fit_noise_terms(ieee_curve(0, N, 0, 0, 1e-7)), 0, N, 0, 0, 1e-7, 1e-6);
  expect_terms(fit_noise_terms(ieee_curve(2e-4, N, 3e-5, 2e-6, 1e-7)), 2e-4, N, 3e-5, 2e-6, 1e-7, 1e-6);
}

TEST(NoiseCoefficientsIeee952, ModelDeviationIsTheClosedForm) {
  NoiseTerms t;
  t.Q.value = 2e-4;
  t.N.value = 1e-4;
  t.B.value = 3e-5;
  t.K.value = 2e-6;
  t.R.value = 1e-7;
  for (double tau : {0.01, 1.0, 100.0, 5000.0}) {
    const double v = 3 * 4e-8 / (tau * tau) + 1e-8 / tau + kFlickerIeee * 9e-10 + 4e-12 * tau / 3 + 1e-14 * tau * tau / 2;
    EXPECT_NEAR(model_deviation(t, tau), std::sqrt(v), 1e-12 * std::sqrt(v)) << tau;
  }
  // The slope read-out of B is the floor over sqrt(2 ln 2 / pi) = 0.664.
  const SlopeReadouts r = slope_readouts(ieee_curve(0, 0, 3e-5, 0, 0));
  ASSERT_TRUE(r.B.has_value());
  EXPECT_NEAR(*r.B, 3e-5, 1e-9);
}

// ---- simulations: each term generated from its definition --------------------------------

struct Sim {
  double fs = 10.0;
  std::vector<double> rate;
};

AllanCurve curve_of(const Sim& s) {
  AllanOptions o;
  o.taus = parse_tau_grid("10/decade");
  o.threads = 2;
  return allan(s.rate, DataType::kRate, s.fs, o);
}

// |fit - truth| within k sigma of the fit (the fit's sigma must be positive and finite).
void expect_within_sigma(const NoiseTerm& t, double truth, double k, const char* what) {
  std::printf("%s: fit %.6g +- %.3g, truth %.6g, (fit - truth) / sigma = %.2f\n", what, t.value, t.sigma, truth,
              (t.value - truth) / t.sigma);
  ASSERT_TRUE(t.sigma > 0 && std::isfinite(t.sigma)) << what << " sigma " << t.sigma;
  EXPECT_FALSE(t.at_bound) << what;
  EXPECT_LT(std::abs(t.value - truth), k * t.sigma) << what;
  EXPECT_LT(t.sigma, 0.05 * truth) << what << ": the fit's sigma must be small enough to tell the coefficient";
}

TEST(NoiseCoefficientsSimulated, WhiteRateIsArw) {
  // White rate noise of standard deviation s at fs: N = s / sqrt(fs).
  Sim s;
  std::mt19937_64 g(11);
  std::normal_distribution<double> w(0.0, 1e-3);
  s.rate.resize(2'000'000);
  for (auto& x : s.rate) x = w(g);
  NoiseFitOptions f;
  f.fit_rate_ramp = false;
  const NoiseTerms t = fit_noise_terms(curve_of(s), f);
  expect_within_sigma(t.N, 1e-3 / std::sqrt(s.fs), 4.0, "N");
}

TEST(NoiseCoefficientsSimulated, WhiteAngleIsQuantisation) {
  // Rate = difference of a white angle noise of standard deviation q: sigma^2 = 3 q^2 / tau^2, Q = q.
  Sim s;
  std::mt19937_64 g(12);
  const double q = 2e-4;
  std::normal_distribution<double> w(0.0, q);
  s.rate.resize(2'000'000);
  double prev = w(g);
  for (auto& x : s.rate) {
    const double cur = w(g);
    x = (cur - prev) * s.fs;
    prev = cur;
  }
  NoiseFitOptions f;
  f.fit_rate_ramp = false;
  f.max_tau_s = 10.0;
  const NoiseTerms t = fit_noise_terms(curve_of(s), f);
  expect_within_sigma(t.Q, q, 4.0, "Q");
}

TEST(NoiseCoefficientsSimulated, RandomWalkRateIsRrw) {
  // Rate random walk with increments of standard deviation K sqrt(dt) plus white rate noise.
  Sim s;
  std::mt19937_64 g(13);
  const double K = 1e-5, N = 1e-4;
  std::normal_distribution<double> w(0.0, 1.0);
  s.rate.resize(2'000'000);
  double walk = 0;
  const double dt = 1 / s.fs;
  for (auto& x : s.rate) {
    walk += K * std::sqrt(dt) * w(g);
    x = walk + N * std::sqrt(s.fs) * w(g);
  }
  NoiseFitOptions f;
  f.fit_rate_ramp = false;
  f.fit_quantization = false;
  const NoiseTerms t = fit_noise_terms(curve_of(s), f);
  expect_within_sigma(t.K, K, 4.0, "K");
  expect_within_sigma(t.N, N, 4.0, "N");
}

TEST(NoiseCoefficientsSimulated, LinearRateIsRateRamp) {
  // rate = R t + white noise: sigma^2 = R^2 tau^2 / 2 exactly for the ramp.
  Sim s;
  std::mt19937_64 g(14);
  const double R = 1e-7, N = 1e-4;
  std::normal_distribution<double> w(0.0, 1.0);
  s.rate.resize(2'000'000);
  for (std::size_t i = 0; i < s.rate.size(); ++i) s.rate[i] = R * static_cast<double>(i) / s.fs + N * std::sqrt(s.fs) * w(g);
  NoiseFitOptions f;
  f.fit_quantization = false;
  const NoiseTerms t = fit_noise_terms(curve_of(s), f);
  expect_within_sigma(t.R, R, 4.0, "R");
}

TEST(NoiseCoefficientsSimulated, FlickerBankIsBiasInstability) {
  // Flicker (1/f) rate noise as a bank of first-order Gauss-Markov processes with time
  // constants T_k = T0 r^k, each of variance s^2: the one-sided PSD is sum 4 s^2 T_k /
  // (1 + (2 pi f T_k)^2) ~= s^2 / (f ln r) between the extreme corners, i.e. h_-1 = s^2 / ln r,
  // and sigma^2 = 2 ln 2 h_-1 (Barnes et al. 1971) = (2 ln 2 / pi) B^2 gives B^2 = pi s^2 / ln r.
  Sim s;
  std::mt19937_64 g(15);
  std::normal_distribution<double> w(0.0, 1.0);
  const double sd = 1e-5, r = 2.0, dt = 1 / s.fs;
  std::vector<double> T;
  for (double t = 0.05; t < 2e5; t *= r) T.push_back(t);
  std::vector<double> x(T.size(), 0.0), phi(T.size()), q(T.size());
  for (std::size_t k = 0; k < T.size(); ++k) {
    phi[k] = std::exp(-dt / T[k]);
    q[k] = sd * std::sqrt(1 - phi[k] * phi[k]);
    x[k] = sd * w(g);  // stationary start
  }
  s.rate.resize(2'000'000);
  for (auto& v : s.rate) {
    double sum = 0;
    for (std::size_t k = 0; k < T.size(); ++k) {
      x[k] = phi[k] * x[k] + q[k] * w(g);
      sum += x[k];
    }
    v = sum;
  }
  const double B = std::sqrt(M_PI * sd * sd / std::log(r));
  NoiseFitOptions f;
  f.fit_quantization = false;
  f.fit_rate_ramp = false;
  f.min_tau_s = 1.0;
  f.max_tau_s = 2000.0;
  const AllanCurve c = curve_of(s);
  // The simulated curve sits on the IEEE floor sqrt(2 ln 2 / pi) B in the middle of the band.
  int checked = 0;
  for (const auto& p : c.points) {
    if (p.tau_s < 3 || p.tau_s > 300) continue;
    EXPECT_NEAR(p.dev / (std::sqrt(kFlickerIeee) * B), 1.0, 0.06) << p.tau_s;
    ++checked;
  }
  EXPECT_GE(checked, 15);
  const NoiseTerms t = fit_noise_terms(c, f);
  // The bank is a 1/f line only up to its ripple and its band edges: the fitted B may sit
  // 1 % off the ideal line on top of 4 of the fit's sigma (measured: -0.35 %, -5.4 sigma);
  // the flicker-coefficient mutant 0.5 for 2 ln 2 / pi moves B by 6 %.
  std::printf("B: fit %.6g +- %.3g, truth %.6g (%.2f %%)\n", t.B.value, t.B.sigma, B, 100 * (t.B.value / B - 1));
  ASSERT_TRUE(t.B.sigma > 0 && std::isfinite(t.B.sigma));
  EXPECT_LT(std::abs(t.B.value - B), 4.0 * t.B.sigma + 0.01 * B);
}

}  // namespace
