// Tau grids, channel CSV reading (units, time checks), chi-squared quantiles (Kalibr output: tests/io/test_exchange_formats.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/noise/channel_csv.hpp"
#include "imualign/noise/edf.hpp"
#include "imualign/noise/tau_grid.hpp"

using namespace imualign;
using namespace imualign::noise;

namespace {
std::string write_temp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("imualign_noise_" + name);
  std::ofstream(p) << text;
  return p.string();
}
std::string message(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(TauGrid, Generated_grids_stop_at_the_stable32_ratios) {
  // 1000 samples: OADEV stops at 1000/4 = 250, ADEV at 1000/5 = 200, TOTDEV at 500.
  EXPECT_EQ(averaging_factors(parse_tau_grid("octave"), Estimator::kOadev, 1001, 1.0),
            (std::vector<long long>{1, 2, 4, 8, 16, 32, 64, 128}));
  EXPECT_EQ(averaging_factors(parse_tau_grid("octave"), Estimator::kTotdev, 1001, 1.0).back(), 256);
  EXPECT_EQ(averaging_factors(parse_tau_grid("decade"), Estimator::kAdev, 1001, 1.0),
            (std::vector<long long>{1, 2, 4, 10, 20, 40, 100, 200}));
  EXPECT_EQ(averaging_factors(parse_tau_grid("all"), Estimator::kOadev, 1001, 1.0).size(), 250u);
  // round(10^(i/5)) = 1, 2, 3, 4, 6, 10, 16, 25, 40, 63, 100, 158 (251 is past 250).
  EXPECT_EQ(averaging_factors(parse_tau_grid("5/decade"), Estimator::kOadev, 1001, 1.0),
            (std::vector<long long>{1, 2, 3, 4, 6, 10, 16, 25, 40, 63, 100, 158}));
}

TEST(TauGrid, Lists_round_to_samples_and_reject_impossible_taus) {
  EXPECT_EQ(averaging_factors(parse_tau_grid("0.1,1,0.1,10"), Estimator::kOadev, 100001, 0.01),
            (std::vector<long long>{10, 100, 1000}));
  EXPECT_NE(message([] { averaging_factors(parse_tau_grid("0.001"), Estimator::kOadev, 1001, 0.01); })
                .find("tau 0.001 s is outside"),
            std::string::npos);
  EXPECT_NE(message([] { averaging_factors(parse_tau_grid("6"), Estimator::kOadev, 1001, 0.01); }).find("a longer record is needed"),
            std::string::npos);
  EXPECT_THROW(parse_tau_grid("0/decade"), std::invalid_argument);
  EXPECT_THROW(parse_tau_grid("1,,2"), std::invalid_argument);
}

TEST(ChannelCsv, Reads_several_channels_in_si) {
  const std::string p = write_temp("ok.csv",
                                   "# comment\nt_s,gyro_x_dps,accel_z_g,accel_y_mg,label\n"
                                   "0.000,1.0,1.0,1000,a\n0.0101,2.0,0.5,500,b\n0.0200,3.0,0.0,0,c\n0.0299,4.0,1.0,1,d\n");
  const ChannelCsv c = read_channel_csv(p);
  ASSERT_EQ(c.columns, (std::vector<std::string>{"gyro_x_dps", "accel_z_g", "accel_y_mg"}));
  EXPECT_EQ(c.rows, 4u);
  EXPECT_NEAR(c.sample_rate_hz, 3 / 0.0299, 1e-9);
  EXPECT_DOUBLE_EQ(c.data[0][1], units::dps_to_rad_s(2.0));
  EXPECT_DOUBLE_EQ(c.data[1][0], units::kStandardGravity_m_s2);
  EXPECT_DOUBLE_EQ(c.data[2][0], units::kStandardGravity_m_s2);
  EXPECT_EQ(c.units[1].sensor, SensorKind::kAccel);
  EXPECT_EQ(c.units[0].base, "gyro_x");
}

TEST(ChannelCsv, Rejects_jitter_beyond_the_tolerance_and_names_the_line) {
  const std::string p = write_temp("jitter.csv", "t_s,gyro_x_rad_s\n0,1\n0.01,1\n0.02,1\n0.0315,1\n0.04,1\n0.05,1\n");
  const std::string m = message([&] { read_channel_csv(p); });
  EXPECT_NE(m.find(":5:1: column 't_s': time step 0.0115 s"), std::string::npos) << m;
  ChannelCsvOptions o;
  o.time_tolerance = 0.2;
  EXPECT_EQ(read_channel_csv(p, o).rows, 6u);
}

TEST(ChannelCsv, Short_rows_and_unknown_units) {
  EXPECT_NE(message([] { read_channel_csv(write_temp("short.csv", "t_s,gyro_x_dps\n0,1\n0.01\n")); }).find(":3:"),
            std::string::npos);
  EXPECT_THROW(parse_channel_unit("gyro_x"), std::invalid_argument);
  EXPECT_EQ(parse_channel_unit("vel_x_m_s").type, DataType::kAngle);
  EXPECT_EQ(parse_channel_unit("accel_x_m_s2").type, DataType::kRate);
  EXPECT_DOUBLE_EQ(parse_channel_unit("gyro_x_deg_h").to_si, units::deg_h_to_rad_s(1.0));
}

// Chi-squared quantiles against tabulated values (e.g. NIST/SEMATECH e-Handbook table 1.3.6.7.4).
TEST(Edf, Chi2_quantiles) {
  EXPECT_NEAR(chi2_quantile(0.95, 1), 3.841459, 1e-6);
  EXPECT_NEAR(chi2_quantile(0.05, 10), 3.940299, 1e-6);
  EXPECT_NEAR(chi2_quantile(0.99, 100), 135.807, 1e-3);
  EXPECT_NEAR(chi2_quantile(0.5, 2), 2 * std::log(2.0), 1e-12);  // closed form: -2 ln(1 - p)
}

TEST(Edf, White_fm_overlapping_adev_matches_closed_form_limit) {
  // Greenhall-Riley table 2, d = 2, alpha = 0, long record: 1/edf = (2/3 - 1/(3r)) / r, r = M/S.
  const double edf = greenhall_edf(0, 2, 200, 1000001, true, false);
  const double r = (1 + std::floor(200.0 * (1000001 - 400 - 1) / 200)) / 200;
  EXPECT_NEAR(edf, 1 / ((2.0 / 3 - 1.0 / 3 / r) / r), 1e-6 * edf);
  EXPECT_THROW(greenhall_edf(-3, 2, 1, 100, true, false), std::invalid_argument);
}

