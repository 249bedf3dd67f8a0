// Noise terms recovered from simulated gyros with known N, B, K (issue 3 item 3), the fit on
// closed-form curves, the slope read-outs, and the averaging time of docs/math.md worked case 3.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "imualign/core/units.hpp"
#include "imualign/noise/allan.hpp"
#include "imualign/noise/averaging_time.hpp"
#include "imualign/noise/noise_terms.hpp"
#include "imualign/sim/gyro_noise.hpp"

using namespace imualign;
using namespace imualign::noise;

namespace {

// A curve that is exactly the model (no noise), with plausible edf, for the fitter alone.
AllanCurve model_curve(const NoiseTerms& t, double tau0, long long samples) {
  AllanCurve c;
  c.estimator = Estimator::kOadev;
  c.tau0_s = tau0;
  c.samples = samples;
  for (double tau = tau0; tau < samples * tau0 / 4; tau *= std::pow(10.0, 0.1)) {
    AllanPoint p;
    p.tau_s = tau;
    p.dev = model_deviation(t, tau);
    p.edf = samples * tau0 / tau;
    c.points.push_back(p);
  }
  return c;
}

NoiseTerms terms(double q, double n, double b, double k, double r) {
  NoiseTerms t;
  t.Q.value = q;
  t.N.value = n;
  t.B.value = b;
  t.K.value = k;
  t.R.value = r;
  return t;
}

}  // namespace

TEST(NoiseTerms, Fit_recovers_exact_model_curves) {
  const NoiseTerms truth = terms(2e-6, 8.7e-5, 3e-5, 5e-7, 1e-9);
  const NoiseTerms fit = fit_noise_terms(model_curve(truth, 0.01, 10000000));
  EXPECT_NEAR(fit.Q.value / truth.Q.value, 1.0, 1e-6);
  EXPECT_NEAR(fit.N.value / truth.N.value, 1.0, 1e-6);
  EXPECT_NEAR(fit.B.value / truth.B.value, 1.0, 1e-6);
  EXPECT_NEAR(fit.K.value / truth.K.value, 1.0, 1e-6);
  EXPECT_NEAR(fit.R.value / truth.R.value, 1.0, 1e-6);
}

TEST(NoiseTerms, Absent_terms_stay_at_zero) {
  const NoiseTerms truth = terms(0, 8.7e-5, 3e-5, 0, 0);
  const NoiseTerms fit = fit_noise_terms(model_curve(truth, 0.01, 1000000));
  EXPECT_NEAR(fit.N.value / truth.N.value, 1.0, 1e-6);
  EXPECT_NEAR(fit.B.value / truth.B.value, 1.0, 1e-6);
  EXPECT_LT(fit.K.value, 1e-6 * truth.N.value);
  EXPECT_LT(fit.Q.value, 1e-6 * truth.N.value);
  EXPECT_GE(fit.Q.value, 0.0);
}

TEST(NoiseTerms, Slope_readouts_on_pure_lines) {
  // ARW alone: sigma(1 s) = N; RRW alone: sigma(3 s) = K; flicker alone: min = 0.664 B.
  for (const auto& [t, which] : {std::pair{terms(0, 1e-4, 0, 0, 0), 0}, std::pair{terms(0, 0, 0, 1e-6, 0), 1},
                                 std::pair{terms(0, 0, 2e-5, 0, 0), 2}}) {
    const SlopeReadouts r = slope_readouts(model_curve(t, 0.01, 1000000));
    if (which == 0) {
      ASSERT_TRUE(r.N.has_value());
      EXPECT_NEAR(*r.N / 1e-4, 1.0, 1e-9);
    } else if (which == 1) {
      ASSERT_TRUE(r.K.has_value());
      EXPECT_NEAR(*r.K / 1e-6, 1.0, 1e-9);
    } else {
      ASSERT_TRUE(r.B.has_value());
      EXPECT_NEAR(*r.B / 2e-5, 1.0, 1e-9);
      EXPECT_FALSE(r.N.has_value());
    }
  }
}

// docs/math.md worked case 3 (E50): ARW 0.3 deg/sqrt(h) gives 56.9 deg/h at tau = 0.1 s, below a
// 62.8 deg/h target; the crossing itself is at (0.3 * 60 / 62.8)^2 s.
TEST(AveragingTime, Spec_worked_case_3) {
  const NoiseTerms t = terms(0, units::deg_rthr_to_rad_rts(0.3), 0, 0, 0);
  EXPECT_NEAR(units::rad_s_to_deg_h(model_deviation(t, 0.1)), 56.92, 0.01);
  const auto a = averaging_time(t, units::deg_h_to_rad_s(62.8), 0.01, 100.0);
  ASSERT_TRUE(a.has_value());
  EXPECT_NEAR(a->tau_s, std::pow(18.0 / 62.8, 2), 1e-9);
  EXPECT_NEAR(a->grid_tau_s, 0.09, 1e-12);
  EXPECT_LE(a->dev_at_grid, units::deg_h_to_rad_s(62.8));
  EXPECT_FALSE(averaging_time(t, units::deg_h_to_rad_s(1.0), 0.01, 100.0).has_value());
}

// Simulate-then-recover with the simulator's generator: N, B, K known, fitted to the OADEV
// curve of each of the three axes. Record: 48 h at 10 Hz (1.73e6 samples per axis).
TEST(NoiseTerms, Recovers_simulated_gyro_terms) {
  const double fs = 10.0, hours = 48.0;
  sim::GyroNoiseModel m;
  m.arw_rad_rts = units::deg_rthr_to_rad_rts(0.3);            // N = 0.3 deg/sqrt(h)
  m.bias_instability_rad_s = units::deg_h_to_rad_s(5.0);       // B = 5 deg/h
  m.rrw_rad_s_rts = units::deg_h_rthr_to_rad_s_rts(20.0);      // K = 20 deg/h/sqrt(h)
  const auto t0 = std::chrono::steady_clock::now();
  const long long n = static_cast<long long>(hours * 3600 * fs);
  sim::GyroNoiseGenerator gen(m, fs, 20260101, hours * 3600);
  std::vector<std::vector<double>> axes(3, std::vector<double>(static_cast<std::size_t>(n)));
  for (long long i = 0; i < n; ++i) {
    const Eigen::Vector3d v = gen.next();
    for (int a = 0; a < 3; ++a) axes[static_cast<std::size_t>(a)][static_cast<std::size_t>(i)] = v(a);
  }
  AllanOptions o;
  o.taus = parse_tau_grid("10/decade");
  o.threads = 2;
  NoiseFitOptions f;
  f.fit_quantization = false;
  f.fit_rate_ramp = false;
  for (int a = 0; a < 3; ++a) {
    const AllanCurve c = allan(axes[static_cast<std::size_t>(a)], DataType::kRate, fs, o);
    const NoiseTerms t = fit_noise_terms(c, f);
    const double N = units::rad_rts_to_deg_rthr(t.N.value), B = units::rad_s_to_deg_h(t.B.value),
                 K = units::rad_s_rts_to_deg_h_rthr(t.K.value);
    std::printf("axis %d: N %.4f deg/sqrt(h) (+-%.4f), B %.3f deg/h (+-%.3f), K %.3f deg/h/sqrt(h) (+-%.3f), chi2/dof %.2f\n",
                a, N, units::rad_rts_to_deg_rthr(t.N.sigma), B, units::rad_s_to_deg_h(t.B.sigma), K,
                units::rad_s_rts_to_deg_h_rthr(t.K.sigma), t.reduced_chi2);
    EXPECT_NEAR(N / 0.3, 1.0, 0.10) << "axis " << a;
    EXPECT_NEAR(B / 5.0, 1.0, 0.25) << "axis " << a;
    EXPECT_NEAR(K / 20.0, 1.0, 0.10) << "axis " << a;
  }
  std::printf("simulate + analyse 3 x %lld samples: %.1f s\n", n,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
}
