// Calibration planner (docs/math.md section 3, noise requirement): worked case 3, averaging time
// against closed forms, schedule and test time, prediction against the closed form of the
// opposite-pairs estimate, and prediction against 200 simulated calibrations.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "temp_dir.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/design/planner.hpp"

namespace imualign::design {
namespace {

using units::deg_to_rad;

GyroNoise adis16485_arw_only() {
  GyroNoise n;
  n.arw_rad_rts = units::deg_rthr_to_rad_rts(0.3);  // ADIS16485-class ARW, docs/math.md worked case 3
  return n;
}

TEST(Planner, WorkedCase3RequiredNoise) {
  const double sigma = required_noise_rad_s(units::dps_to_rad_s(100.0), deg_to_rad(0.1), 10.0);
  EXPECT_NEAR(units::rad_s_to_dps(sigma), 0.01745, 0.000005);  // printed 0.01745 deg/s
  EXPECT_NEAR(units::rad_s_to_deg_h(sigma), 62.8, 0.05);        // printed 62.8 deg/h
  EXPECT_NEAR(units::rad_s_to_dps(sigma), 100.0 * std::tan(deg_to_rad(0.01)), 1e-15);  // exact
  EXPECT_THROW(required_noise_rad_s(0.0, deg_to_rad(0.1), 10.0), std::invalid_argument);
  EXPECT_THROW(required_noise_rad_s(1.0, deg_to_rad(0.1), -1.0), std::invalid_argument);
}

TEST(Planner, WorkedCase3AveragingTimeFromNoiseTerms) {
  GyroNoise n = adis16485_arw_only();
  // docs/math.md E50: tau = 0.1 s gives 56.9 deg/h for ARW 0.3 deg/sqrt(h).
  EXPECT_NEAR(units::rad_s_to_deg_h(n.allan_deviation_rad_s(0.1)), 56.9, 0.05);
  const double target = required_noise_rad_s(units::dps_to_rad_s(100.0), deg_to_rad(0.1), 10.0);
  // White noise only: sigma(tau) = N / sqrt(tau), so tau = (N / sigma)^2.
  const double tau = averaging_time_s(n, target);
  EXPECT_NEAR(tau, std::pow(n.arw_rad_rts / target, 2), 1e-9 * tau);
  EXPECT_LT(tau, 0.1);  // the article's 0.1 s meets the target "with some margin"
  // With a bias-instability floor: tau = N^2 / (sigma^2 - (2 ln 2 / pi) B^2).
  n.bias_instability_rad_s = units::deg_h_to_rad_s(6.25);
  const double floor2 = 2.0 * std::numbers::ln2 / std::numbers::pi * std::pow(n.bias_instability_rad_s, 2);
  EXPECT_NEAR(averaging_time_s(n, target), n.arw_rad_rts * n.arw_rad_rts / (target * target - floor2), 1e-9 * tau);
  // A floor above the requirement can never be averaged away.
  n.bias_instability_rad_s = units::deg_h_to_rad_s(200.0);
  try {
    (void)averaging_time_s(n, target);
    ADD_FAILURE() << "unreachable target accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("never falls to the required 62.8"), std::string::npos) << e.what();
  }
  EXPECT_THROW(averaging_time_s(GyroNoise{}, target), std::invalid_argument);
}

TEST(Planner, AveragingTimeFromAnAllanCurveFile) {
  const test::TempDir dir;
  // A power law tau^-1/2 (white noise, 18 deg/h at 1 s = ARW 0.3 deg/sqrt(h)) is exact under
  // log-log interpolation, so the crossing has a closed form.
  const std::string path = dir.write("allan_white.csv",
                                      "# from imualign allan\ntau_s,oadev_deg_h,n\n0.01,180,1000\n0.1,56.920997883030829,100\n"
                                      "1,18,10\n10,5.6920997883030829,1\n");
  GyroNoise n;
  n.from_terms = false;
  n.curve = read_allan_curve_csv(path);
  ASSERT_EQ(n.curve.tau_s.size(), 4u);
  const double target = required_noise_rad_s(units::dps_to_rad_s(100.0), deg_to_rad(0.1), 10.0);
  const double expected = std::pow(units::deg_h_to_rad_s(18.0) / target, 2);
  EXPECT_NEAR(averaging_time_s(n, target), expected, 1e-9 * expected);
  EXPECT_NEAR(n.allan_deviation_rad_s(0.3), units::deg_h_to_rad_s(18.0 / std::sqrt(0.3)), 1e-12);
  EXPECT_THROW((void)n.allan_deviation_rad_s(20.0), InputError);  // no extrapolation
  // The same curve in deg/s, chosen by name among several columns.
  const std::string two = dir.write("allan_two.csv", "tau_s,adev_x_dps,adev_y_dps\n0.01,0.05,0.04\n1,0.005,0.004\n");
  EXPECT_THROW(read_allan_curve_csv(two), InputError);  // two candidates: must choose
  const AllanCurve y = read_allan_curve_csv(two, {"adev_y_dps"});
  EXPECT_NEAR(y.adev_rad_s[1], units::dps_to_rad_s(0.004), 1e-15);
  const AllanCurve both = read_allan_curve_csv(two, {"adev_x_dps", "adev_y_dps"});
  EXPECT_NEAR(both.adev_rad_s[1], units::dps_to_rad_s(0.005), 1e-15);  // the noisier axis
  // Unknown unit and bad rows are errors with their place.
  const std::string bad_unit = dir.write("allan_bad_unit.csv", "tau_s,oadev_mrad\n1,2\n2,1\n");
  EXPECT_THROW(read_allan_curve_csv(bad_unit), InputError);
  const std::string bad_row = dir.write("allan_bad_row.csv", "tau_s,oadev_deg_h\n1,2\n0.5,1\n");
  try {
    (void)read_allan_curve_csv(bad_row);
    ADD_FAILURE() << "decreasing tau accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 3u);
  }
}

TEST(Planner, ScheduleAndTotalTestTime) {
  PlanOptions o;
  o.repetitions = 2;
  const double dwell = 0.5;
  const sim::RateTableSchedule s = plan_schedule(o, dwell);
  ASSERT_EQ(s.steps.size(), 12u);
  EXPECT_EQ(s.steps[1].label, "-x 100 dps");
  EXPECT_NEAR(s.steps[1].rate_rad_s, -o.table_rate_rad_s, 1e-15);
  // rest | ramp | settle | dwell | ramp | rest ... : closed form of the session length.
  const double ramp = o.table_rate_rad_s / o.accel_rad_s2;
  EXPECT_NEAR(sim::duration_s(s), 13 * o.rest_s + 12 * (2 * ramp + o.settle_s + dwell), 1e-12);
  o.opposite_pairs = false;
  o.repetitions = 1;
  const sim::RateTableSchedule single = plan_schedule(o, dwell);
  ASSERT_EQ(single.steps.size(), 4u);  // +x, +y, +z and a zero-rate step for the bias
  EXPECT_EQ(single.steps[3].rate_rad_s, 0.0);
  o.repetitions = 0;
  EXPECT_THROW(plan_schedule(o, dwell), std::invalid_argument);
}

TEST(Planner, PredictionMatchesTheOppositePairClosedForm) {
  // Six segments +/- w about each axis, each mean with variance s^2: every M element is
  // (G+ - G-) / (2 w) in effect, so sigma_M = s / (sqrt(2) w), and / sqrt(R) with R repetitions.
  const GyroNoise n = adis16485_arw_only();
  for (int reps : {1, 3}) {
    PlanOptions o;
    o.repetitions = reps;
    const Plan p = make_plan(n, o);
    EXPECT_GE(p.dwell_s, p.averaging_time_s);  // rounded up to whole samples
    EXPECT_LT(p.dwell_s, p.averaging_time_s + 1.0 / o.sample_rate_hz);
    EXPECT_LE(p.adev_at_dwell_rad_s, p.required_noise_rad_s);
    const double T = static_cast<double>(p.segments.front().count) / o.sample_rate_hz;
    const double s = n.arw_rad_rts / std::sqrt(T);
    EXPECT_NEAR(p.adev_at_dwell_rad_s, s, 1e-15);
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const double expected = s / (std::sqrt(2.0) * o.table_rate_rad_s) / std::sqrt(reps);
        EXPECT_NEAR(p.prediction.estimate.sigma_M(i, j), expected, 1e-9 * expected) << i << j;
      }
    }
    // The plan meets its purpose: no predicted angle sigma exceeds target / margin (the
    // axis-to-axis angles, which combine two elements, reach it: sqrt(2) sigma_M = s / w).
    for (double sigma : angle_values(p.prediction.estimate.sigma_decomposition)) {
      EXPECT_LT(sigma, 1.01 * o.alignment_target_rad / o.noise_margin / std::sqrt(reps));
    }
    EXPECT_NEAR(p.total_time_s, sim::duration_s(p.schedule), 1e-12);
  }
}

TEST(Planner, PredictionAgreesWithTwoHundredSimulatedCalibrations) {
  // ADIS16485-class noise (ARW 0.3 deg/sqrt(h), bias instability 6.25 deg/h), 100 deg/s,
  // 1 s dwells, quick ramps to keep the run short; 200 sessions, seeds 1..200.
  GyroNoise n = adis16485_arw_only();
  n.bias_instability_rad_s = units::deg_h_to_rad_s(6.25);
  PlanOptions o;
  o.dwell_s = 1.0;
  o.accel_rad_s2 = units::dps_to_rad_s(1000.0);
  o.settle_s = 0.1;
  o.rest_s = 0.1;
  o.sample_rate_hz = 200.0;
  const Plan p = make_plan(n, o);
  const Verification v = verify_plan(p, n, 200);
  ASSERT_EQ(v.observed_sigma_angle_rad.size(), angle_names().size());
  for (std::size_t k = 0; k < angle_names().size(); ++k) {
    const double ratio = v.observed_sigma_angle_rad[k] / v.predicted_sigma_angle_rad[k];
    EXPECT_NEAR(ratio, 1.0, 0.15) << angle_names()[k];
  }
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) EXPECT_NEAR(v.observed_sigma_M(i, j) / p.prediction.estimate.sigma_M(i, j), 1.0, 0.15) << i << j;
  }
  EXPECT_LE(std::fabs(v.worst_ratio - 1.0), 0.15) << v.worst_angle;
  GyroNoise curve;
  curve.from_terms = false;
  EXPECT_THROW(verify_plan(p, curve, 10), std::invalid_argument);
}

}  // namespace
}  // namespace imualign::design
