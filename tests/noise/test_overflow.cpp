// Issue 12, item 3: one absurd sample (1e160 in a static log) made every tau of the Allan
// curve -nan. The reader refuses it with its file, line and column; allan() on an array
// refuses it with its index; a large but safe sample still gives a finite curve.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "imualign/core/errors.hpp"
#include "imualign/noise/allan.hpp"
#include "imualign/noise/channel_csv.hpp"
#include "imualign/io/kalibr_imu.hpp"

using namespace imualign;
using namespace imualign::noise;

namespace {

std::vector<double> white(std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1e-3);
  std::vector<double> x(n);
  for (double& v : x) v = g(rng);
  return x;
}

}  // namespace

TEST(AllanOverflow, ReaderNamesTheSample) {
  const auto p = std::filesystem::temp_directory_path() / "imualign_noise_overflow.csv";
  {
    std::ofstream f(p);
    f << "t_s,gyro_x_dps,gyro_y_dps\n";
    for (int i = 0; i < 200; ++i) f << i * 0.01 << "," << (i == 57 ? "-1e160" : "0.01") << ",0.02\n";
  }
  try {
    (void)read_channel_csv(p.string());
    ADD_FAILURE() << "a sample of 1e160 must be refused";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 59u);  // header on line 1, row i on line i + 2
    EXPECT_EQ(e.column(), 6u);  // after "0.57,"
    EXPECT_NE(std::string(e.what()).find("column 'gyro_x_dps': sample -1e160 is too large for the noise analysis"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(p);
}

TEST(AllanOverflow, ArrayRefusesTheSampleAndLargeSafeDataStayFinite) {
  std::vector<double> x = white(4000, 3);
  x[1234] = 1e160;
  try {
    (void)allan(x, DataType::kRate, 100.0);
    ADD_FAILURE() << "a sample of 1e160 must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sample 1234"), std::string::npos) << e.what();
  }
  // Just under the limit, every estimator gives finite deviations and bounds.
  x = white(4000, 3);
  const double limit = allan_sample_limit(x.size());
  x[1234] = 0.9 * limit;
  for (Estimator est : {Estimator::kAdev, Estimator::kOadev, Estimator::kMdev, Estimator::kHdev, Estimator::kOhdev,
                        Estimator::kTdev, Estimator::kTotdev}) {
    AllanOptions o;
    o.estimator = est;
    const AllanCurve c = allan(x, DataType::kRate, 100.0, o);
    ASSERT_FALSE(c.points.empty());
    for (const auto& p : c.points) {
      ASSERT_TRUE(std::isfinite(p.dev) && std::isfinite(p.lo) && std::isfinite(p.hi)) << name(est) << " tau " << p.tau_s;
      ASSERT_GT(p.dev, 0.0);
    }
  }
}

TEST(AllanOverflow, KalibrYamlKeepsItsCommentOnOneLineAndRefusesNonFinite) {
  io::KalibrImu k;
  k.update_rate_hz = 200;
  k.gyroscope_noise_density = 1e-4;
  const std::string y = io::kalibr_imu_yaml(k, "from a\nrostopic: /evil");
  EXPECT_EQ(y.find("\nrostopic: /evil"), std::string::npos) << y;
  EXPECT_NE(y.find("# from a\n# rostopic: /evil\n"), std::string::npos) << y;  // every comment line stays a comment
  k.gyroscope_random_walk = std::nan("");
  EXPECT_THROW((void)io::kalibr_imu_yaml(k), std::invalid_argument);
}
