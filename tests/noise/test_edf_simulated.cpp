// Greenhall's EDF against its definition (issue 18): edf = 2 E[s^2]^2 / Var[s^2] of the
// variance estimate s^2, measured over many simulated records of a known noise type. This
// reaches the branches that the Stable32 tables (flicker / random-walk data) do not: white
// phase noise (alpha = 2) at large averaging factors, where greenhall_edf uses Greenhall's
// table 1 (modified variances) and the closed form of case 4 (unmodified, white phase).
// The measured edf has a relative 1-sigma of about sqrt(2 / K) for K records (1.6 % here);
// the tolerance is 6 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "imualign/noise/allan.hpp"
#include "imualign/noise/edf.hpp"

using namespace imualign::noise;

namespace {

double measured_edf(Estimator e, long long m, int records, long long n, std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::normal_distribution<double> w(0.0, 1.0);
  std::vector<double> x(static_cast<std::size_t>(n));
  AllanOptions o;
  o.estimator = e;
  o.taus = parse_tau_grid(std::to_string(m));
  o.intervals = false;
  double s1 = 0, s2 = 0;
  for (int k = 0; k < records; ++k) {
    for (auto& v : x) v = w(g);  // white phase (angle) noise, alpha = 2
    const AllanCurve c = allan(x, DataType::kAngle, 1.0, o);
    EXPECT_EQ(c.points.size(), 1u);
    const double v = c.points[0].dev * c.points[0].dev;
    s1 += v;
    s2 += v * v;
  }
  const double mean = s1 / records, var = (s2 - records * mean * mean) / (records - 1);
  return 2 * mean * mean / var;
}

TEST(EdfSimulated, WhitePhaseModifiedAllanUsesTable1) {
  // MDEV (d = 2, modified) at m = 64 on 4096 points: J = 3 m > 100, r = M / m = 61 > 3.
  const long long n = 4096, m = 64;
  const double model = equivalent_dof(Estimator::kMdev, {2, m, n});
  const double meas = measured_edf(Estimator::kMdev, m, 8000, n, 31);
  std::printf("MDEV white PM m=%lld: greenhall %.1f, measured %.1f\n", m, model, meas);
  EXPECT_NEAR(meas / model, 1.0, 0.06);
}

TEST(EdfSimulated, WhitePhaseOverlappingAllanUsesCase4) {
  // OADEV (d = 2, unmodified, overlapping) at m = 64 on 4096 points: case 4 closed form.
  const long long n = 4096, m = 64;
  const double model = equivalent_dof(Estimator::kOadev, {2, m, n});
  const double meas = measured_edf(Estimator::kOadev, m, 8000, n, 32);
  std::printf("OADEV white PM m=%lld: greenhall %.1f, measured %.1f\n", m, model, meas);
  EXPECT_NEAR(meas / model, 1.0, 0.06);
}

}  // namespace
