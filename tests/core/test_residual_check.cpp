// The residual check (core/residual_check.hpp) against closed forms of the chi-squared
// survival function: dof 2 gives exp(-x/2), dof 4 gives exp(-x/2) (1 + x/2).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "imualign/core/residual_check.hpp"

using namespace imualign;
using ::testing::HasSubstr;

TEST(ResidualCheck, PValueIsTheChiSquaredSurvivalFunction) {
  for (double x : {0.1, 1.0, 5.0, 13.8, 40.0}) {
    const ResidualCheck c2 = chi2_check(x, 2, 1e-3, "the noise");
    EXPECT_NEAR(c2.p_value, std::exp(-x / 2), 1e-14 + 1e-12 * std::exp(-x / 2)) << x;
    const ResidualCheck c4 = chi2_check(x, 4, 1e-3, "the noise");
    EXPECT_NEAR(c4.p_value, std::exp(-x / 2) * (1 + x / 2), 1e-14 + 1e-12 * c4.p_value) << x;
    EXPECT_TRUE(c2.tested);
    EXPECT_EQ(c2.suspect, std::exp(-x / 2) < 1e-3) << x;
  }
}

TEST(ResidualCheck, SuspectNamesWhatWasComparedAndTheWorstAxis) {
  // dof 2: p = 1e-3 at x = 2 ln 1000 = 13.8155.
  const ResidualCheck ok = chi2_check(13.8, 2, 1e-3, "the segments' noise");
  EXPECT_FALSE(ok.suspect);
  EXPECT_THAT(ok.summary, HasSubstr("consistent with the segments' noise"));
  const ResidualCheck bad = chi2_check(13.9, 2, 1e-3, "the segments' noise");
  EXPECT_TRUE(bad.suspect);
  EXPECT_THAT(bad.summary, HasSubstr("SUSPECT: chi2 13.9 for 2 degrees of freedom"));
  const ResidualCheck axes = chi2_check_per_axis(Eigen::Vector3d(1.0, 30.0, 2.0), 2, 1e-3, "the noise");
  EXPECT_TRUE(axes.suspect);
  EXPECT_DOUBLE_EQ(axes.chi2, 30.0);
  EXPECT_THAT(axes.summary, HasSubstr("on axis y"));
  EXPECT_FALSE(chi2_check_per_axis(Eigen::Vector3d(1.0, 3.0, 2.0), 2, 1e-3, "the noise").suspect);
}

TEST(ResidualCheck, NoRedundancyIsUntestedAndNaNIsSuspect) {
  const ResidualCheck none = chi2_check(0.0, 0, 1e-3, "the noise");
  EXPECT_FALSE(none.tested);
  EXPECT_FALSE(none.suspect);
  EXPECT_THAT(none.summary, HasSubstr("not tested: no redundancy"));
  EXPECT_TRUE(chi2_check(std::nan(""), 5, 1e-3, "the noise").suspect);
  EXPECT_TRUE(chi2_check(INFINITY, 5, 1e-3, "the noise").suspect);
  EXPECT_EQ(chi2_check(INFINITY, 5, 1e-3, "the noise").p_value, 0.0);
  // A broken axis is the worst axis, whatever comes after it.
  const ResidualCheck broken = chi2_check_per_axis(Eigen::Vector3d(std::nan(""), 1.0, 2.0), 2, 1e-3, "the noise");
  EXPECT_TRUE(broken.suspect);
  EXPECT_THAT(broken.summary, HasSubstr("on axis x"));
  EXPECT_FALSE(chi2_check(1e6, 5, 0.0, "the noise").suspect) << "threshold 0 switches the flag off";
}
