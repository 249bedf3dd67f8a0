// noise::analyse_allan (what `imualign allan` computes, as the result file holds it):
// simulate-then-recover on seeded white rate noise of known density N: the fitted ARW is
// N, the measured averaging time to reach a target is (N / target)^2 (docs/math.md
// section 4: sigma(tau) = N / sqrt(tau)), and the file reads back with the same values.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "imualign/io/allan_json.hpp"
#include "imualign/noise/allan_file.hpp"

using namespace imualign;

TEST(AllanAnalysis, WhiteNoiseGivesItsDensityAndAveragingTime) {
  const double N = 2e-3, fs = 100.0;  // rad/sqrt(s), Hz
  const std::size_t n = 200000;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss(0.0, N * std::sqrt(fs));
  noise::ChannelCsv csv;
  csv.path = "white.csv";
  csv.columns = {"gyro_x_rad_s", "accel_x_m_s2"};
  csv.units.resize(2);
  csv.units[0].sensor = noise::SensorKind::kGyro;
  csv.units[1].sensor = noise::SensorKind::kAccel;
  csv.data.assign(2, std::vector<double>(n));
  for (auto& column : csv.data) {
    for (double& v : column) v = gauss(rng);
  }
  csv.sample_rate_hz = fs;
  csv.rows = n;
  noise::AllanAnalysisOptions o;
  o.allan.taus = noise::parse_tau_grid("octave");
  const double target = N / std::sqrt(4.0);  // reached at tau = 4 s
  o.target_gyro_rad_s = target;
  const io::AllanFile f = noise::analyse_allan(csv, "white.csv", o);
  ASSERT_EQ(f.channels.size(), 2u);
  EXPECT_EQ(f.estimator, "oadev");
  EXPECT_EQ(f.channels[1].sensor, SensorKind::kAccelerometer);
  for (const io::AllanFileChannel& c : f.channels) {
    ASSERT_TRUE(c.terms.has_value());
    // 2000 s of data: the fitted density within 3 % of the truth.
    EXPECT_NEAR(c.terms->N.value, N, 0.03 * N) << c.column;
  }
  ASSERT_TRUE(f.channels[0].averaging.has_value());
  EXPECT_FALSE(f.channels[1].averaging.has_value());  // no accelerometer target given
  ASSERT_TRUE(f.channels[0].averaging->measured.has_value());
  EXPECT_NEAR(f.channels[0].averaging->measured->tau_s, 4.0, 0.4);  // the measured curve scatters ~5 % at 4 s
  ASSERT_TRUE(f.channels[0].averaging->model.has_value());
  const double N_fit = f.channels[0].terms->N.value;
  EXPECT_NEAR(f.channels[0].averaging->model->tau_s, std::pow(N_fit / target, 2), 0.05 * std::pow(N_fit / target, 2));
  const io::AllanFile back = io::allan_file_from_json(io::parse_json(io::dump(io::allan_file_to_json(f)), "a.json"), "a.json");
  EXPECT_NEAR(back.channels[0].terms->N.value, N_fit, 4e-16 * N_fit);
  EXPECT_EQ(*io::largest_noise_density(back, SensorKind::kGyro), back.channels[0].terms->N.value);
}
