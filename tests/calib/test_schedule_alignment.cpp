// The time axis of a rate-table log (issue 12, item 1) and robust segment statistics
// (item 3): a log shifted against its schedule either gives M within its reported
// 3 sigma or is refused; one glitch sample is rejected and counted.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "imualign/calib/rate_table_session.hpp"
#include "imualign/core/decomposition.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "sim_log.hpp"

using namespace imualign;
using ::testing::HasSubstr;

namespace {

// ADIS16485-like noise (white and flicker) at a low rate, general M and bias.
sim::GyroSimOptions adis_like(std::uint64_t seed, double rate_hz = 100.0) {
  sim::GyroSimOptions o;
  o.sample_rate_hz = rate_hz;
  o.seed = seed;
  o.noise.arw_rad_rts = units::deg_rthr_to_rad_rts(0.3);
  o.noise.bias_instability_rad_s = units::deg_h_to_rad_s(6.25);
  o.truth.M = compose(Eigen::Vector3d(1.0015, 0.999, 1.0005), Eigen::Vector3d::Constant(units::deg_to_rad(0.05)),
                      rotation_from_vector(Eigen::Vector3d(0.0123, -0.0123, 0.0123)));
  o.truth.b_rad_s = units::dps_to_rad_s(1.0) * Eigen::Vector3d(0.2, -0.2, 0.2);
  return o;
}

// The six-position schedule of examples/schedules/six_position_100dps.json, run with
// `pad_s` more seconds at rest before it (a zero-rate step of pad_s - 2 s: rest, settle,
// dwell, rest), so that its t = 0 lies at pad_s in the padded log.
struct PaddedSession {
  sim::RateTableSchedule schedule = test::six_position(100.0, 10.0);
  io::GyroLog padded;
  double pad_s = 5.0;
};

PaddedSession padded_session(std::uint64_t seed, double rate_hz = 100.0) {
  PaddedSession p;
  sim::RateTableSchedule run = p.schedule;
  sim::ScheduleStep still;
  still.rate_rad_s = 0.0;
  still.dwell_s = p.pad_s - run.rest_s - run.settle_s;
  still.label = "pad";
  run.steps.insert(run.steps.begin(), still);
  p.padded = test::simulate_log(run, adis_like(seed, rate_hz));
  return p;
}

// The log as recorded when it starts `late_s` after the schedule's t = 0 (negative: before),
// time stamps from 0: the head of the log is dropped (late) or rest is prepended (early).
io::GyroLog shifted(const PaddedSession& p, double late_s) {
  io::GyroLog log = p.padded;
  const double start = p.pad_s + late_s;
  log.t_s.clear();
  log.rate_sensor_rad_s.clear();
  log.line.clear();
  for (std::size_t k = 0; k < p.padded.t_s.size(); ++k) {
    if (p.padded.t_s[k] < start - 1e-9) continue;
    log.t_s.push_back(p.padded.t_s[k] - start);
    log.rate_sensor_rad_s.push_back(p.padded.rate_sensor_rad_s[k]);
    log.line.push_back(log.t_s.size() + 1);
  }
  return log;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

double worst_z(const calib::RateTableResult& r, const Eigen::Matrix3d& truth) {
  double z = 0.0;
  for (int i = 0; i < 9; ++i) z = std::max(z, std::fabs(r.estimate.M(i / 3, i % 3) - truth(i / 3, i % 3)) / r.estimate.sigma_M(i / 3, i % 3));
  return z;
}

}  // namespace

TEST(ScheduleAlignment, OffsetSweepGivesMWithinThreeSigmaOrRefuses) {
  // Issue 12: a log 1.2 s late gave -69,000 ppm with p = 0.999. Offsets -3 s to +3 s in
  // 0.05 s steps: every run gives M within its reported 3 sigma, or an InputError.
  const PaddedSession p = padded_session(21);
  const Eigen::Matrix3d truth = adis_like(21).truth.M;
  int refused = 0, ok = 0;
  for (int i = -60; i <= 60; ++i) {
    const double late = 0.05 * i;
    const io::GyroLog log = shifted(p, late);
    try {
      const auto s = calib::calibrate_rate_table_log(log, p.schedule);
      ++ok;
      EXPECT_LE(worst_z(s.result, truth), 3.0) << "late by " << late << " s";
      // The offset found is the shift, within its 3 sigma (sigma is microseconds here).
      ASSERT_TRUE(s.alignment.determined);
      EXPECT_NEAR(s.alignment.found_offset_s, -late, 3.0 * s.alignment.sigma_offset_s + 1e-9) << late;
      EXPECT_LT(s.alignment.sigma_offset_s, 1e-3);
      EXPECT_EQ(s.alignment.significant, i != 0) << late;
    } catch (const InputError& e) {
      ++refused;
      // Only a log that starts after the first window (late by more than rest + ramp +
      // settle = 3 s) may be refused here.
      EXPECT_GT(late, 2.95) << e.what();
    }
  }
  std::printf("offset sweep: %d of 121 runs give M within 3 sigma, %d refused\n", ok, refused);
  EXPECT_GE(ok, 119);
  EXPECT_LE(refused, 2);
}

TEST(ScheduleAlignment, AnOffsetGivenAsZeroIsCheckedAgainstTheLog) {
  const PaddedSession p = padded_session(22);
  calib::RateTableSessionOptions o;
  o.alignment.mode = calib::ScheduleOffsetMode::kFixed;
  o.alignment.fixed_offset_s = 0.0;
  // The issue's reproducer: 1.2 s late, with the offset asserted as 0: refused, naming the offset found.
  const std::string msg = error_of([&] { calib::calibrate_rate_table_log(shifted(p, 1.2), p.schedule, o); });
  EXPECT_THAT(msg, HasSubstr("the ramps put schedule t = 0 at log t_s = -1.2"));
  EXPECT_THAT(msg, HasSubstr("--schedule-offset auto"));
  // The right offset given: accepted.
  o.alignment.fixed_offset_s = -1.2;
  const auto s = calib::calibrate_rate_table_log(shifted(p, 1.2), p.schedule, o);
  EXPECT_LE(worst_z(s.result, adis_like(22).truth.M), 3.0);
  // The log on time, asserted on time: accepted, nothing applied.
  o.alignment.fixed_offset_s = 0.0;
  const auto z = calib::calibrate_rate_table_log(shifted(p, 0.0), p.schedule, o);
  EXPECT_EQ(z.alignment.applied_offset_s, 0.0);
  EXPECT_FALSE(z.alignment.significant);
}

TEST(ScheduleAlignment, WithoutTheCheckTheLateLogGivesTheIssuesWrongAnswer) {
  // The test above can fail: the windows cut 1.2 s late without the alignment slide into
  // the ramps and move the scale by about -7 % (the issue's -69,000 ppm).
  const PaddedSession p = padded_session(23);
  const io::GyroLog log = shifted(p, 1.2);
  calib::SegmentationOptions so;
  auto segs = calib::segment_log(log, p.schedule, so).segments;
  const auto fit = calib::fit_segment_noise(log.rate_sensor_rad_s, segs, log.sample_interval_s);
  calib::assign_segment_noise(fit, log.sample_interval_s, segs);
  const auto r = calib::calibrate_rate_table(segs);
  EXPECT_LT(r.estimate.decomposition.scale(0) - 1.0, -0.05);
  EXPECT_GT(worst_z(r, adis_like(23).truth.M), 30.0);
}

TEST(ScheduleAlignment, AStaticLogHasNoDeterminableOffset) {
  // The table never turned: no ramp to time the log by.
  auto still = test::six_position(0.0, 10.0);
  for (auto& st : still.steps) st.rate_rad_s = 0.0;
  const auto log = test::simulate_log(still, adis_like(24));
  const std::string msg = error_of([&] { calib::calibrate_rate_table_log(log, test::six_position(100.0, 10.0)); });
  EXPECT_THAT(msg, HasSubstr("cannot determine the time offset between the schedule and the log: the log does not "
                             "show the schedule's motion"));
}

TEST(ScheduleAlignment, ALongerDwellInTheLogPutsTheRampsOffTheSchedule) {
  // The table ran 10.3 s dwells where the schedule says 10 s: no single offset fits.
  auto run = test::six_position(100.0, 10.3);
  const auto log = test::simulate_log(run, adis_like(25));
  const std::string msg = error_of([&] { calib::calibrate_rate_table_log(log, test::six_position(100.0, 10.0)); });
  EXPECT_THAT(msg, HasSubstr("the ramps are not where the schedule says"));
}

TEST(ScheduleAlignment, AWindowWithARampInsideIsRefused) {
  // The ramps are where the schedule says, but the table slowed down and came back inside
  // the window of step 3 (a 1 s triangular dip of 5 deg/s at a quarter of the window).
  const PaddedSession p = padded_session(26);
  io::GyroLog log = shifted(p, 0.0);
  const double t3 = 1.0 + 2 * 14.0 + 3.0;  // window of step 3: [31, 41] s
  for (std::size_t k = 0; k < log.t_s.size(); ++k) {
    const double u = log.t_s[k] - (t3 + 2.0);
    if (u > 0 && u < 1.0) log.rate_sensor_rad_s[k](1) -= units::dps_to_rad_s(5.0) * (1.0 - std::fabs(2.0 * u - 1.0));
  }
  const std::string msg = error_of([&] { calib::calibrate_rate_table_log(log, p.schedule); });
  EXPECT_THAT(msg, HasSubstr("the rate inside the window of step 3 ('+y'"));
  EXPECT_THAT(msg, HasSubstr("is not constant"));
}

TEST(SegmentOutliers, OneGlitchSampleIsRejectedAndCounted) {
  const PaddedSession p = padded_session(31);
  const io::GyroLog clean = shifted(p, 0.0);
  const auto base = calib::calibrate_rate_table_log(clean, p.schedule);
  EXPECT_EQ(base.outliers.total, 0u);
  // Glitch in the middle of the window of step 2 (-x, [17, 27] s), on gyro x.
  std::size_t k = 0;
  while (clean.t_s[k] < 22.0) ++k;
  const double per_sample = units::dps_to_rad_s(0.05);  // ARW 0.3 deg/sqrt(h) at 100 Hz
  for (double size : {-1e4, -100.0, 30.0, 1e3, 1e6}) {
    io::GyroLog log = clean;
    log.rate_sensor_rad_s[k](0) += size * per_sample;
    const auto s = calib::calibrate_rate_table_log(log, p.schedule);
    EXPECT_EQ(s.outliers.total, 1u) << size;
    EXPECT_EQ(s.segmentation.segments[1].outliers, 1u) << size;
    // M moves by far less than its sigma (one sample of 1000 left out).
    EXPECT_LT(((s.result.estimate.M - base.result.estimate.M).cwiseQuotient(base.result.estimate.sigma_M)).cwiseAbs().maxCoeff(), 0.2)
        << size;
  }
  // The check can fail: without rejection a 1e4-sigma glitch moves M by many sigma.
  io::GyroLog log = clean;
  log.rate_sensor_rad_s[k](0) += 1e4 * per_sample;
  calib::RateTableSessionOptions off;
  off.segmentation.outliers.enabled = false;
  off.check_constancy = false;
  const auto s = calib::calibrate_rate_table_log(log, p.schedule, off);
  EXPECT_GT(((s.result.estimate.M - base.result.estimate.M).cwiseQuotient(base.result.estimate.sigma_M)).cwiseAbs().maxCoeff(), 3.0);
}

TEST(SegmentOutliers, CleanDataGiveNoRejections) {
  // 20 seeds x 6 windows x 1000 samples x 3 axes; at 6 sigma the expected number of false
  // rejections of Gaussian noise is 20 * 18000 * 2e-9 = 7e-4.
  const auto schedule = test::six_position(100.0, 10.0);
  std::size_t total = 0;
  for (std::uint64_t seed = 100; seed < 120; ++seed) {
    const auto log = test::simulate_log(schedule, adis_like(seed));
    total += calib::calibrate_rate_table_log(log, schedule).outliers.total;
  }
  EXPECT_EQ(total, 0u);
}

TEST(ScheduleAlignment, ARepeatingScheduleInALongerLogIsAmbiguous) {
  // The schedule is the six positions twice; the log holds them three times: the schedule
  // fits at 0 s and at one round (84 s) later alike, so the offset is not determined.
  auto twice = test::six_position(100.0, 10.0);
  const auto once = twice.steps;
  twice.steps.insert(twice.steps.end(), once.begin(), once.end());
  auto thrice = twice;
  thrice.steps.insert(thrice.steps.end(), once.begin(), once.end());
  const auto log = test::simulate_log(thrice, adis_like(27, 50.0));
  const std::string msg = error_of([&] { calib::calibrate_rate_table_log(log, twice); });
  EXPECT_THAT(msg, HasSubstr("cannot determine the time offset between the schedule and the log: the fit is ambiguous"));
}

TEST(SegmentOutliers, AWindowFullOfSpikesIsRefusedNotCleaned) {
  // Every 20th sample of the window of step 4 is a spike: 5 % of the window, beyond the
  // 1 % that passes for glitches.
  const PaddedSession p = padded_session(32);
  io::GyroLog log = shifted(p, 0.0);
  for (std::size_t k = 0; k < log.t_s.size(); ++k) {
    if (log.t_s[k] > 46.0 && log.t_s[k] < 54.0 && k % 20 == 0) log.rate_sensor_rad_s[k](1) += units::dps_to_rad_s(3.0);
  }
  const std::string msg = error_of([&] { calib::calibrate_rate_table_log(log, p.schedule); });
  EXPECT_THAT(msg, HasSubstr("samples inside step 4 ('-y') lie beyond 6 sigma of the noise from their neighbours"));
}

TEST(ScheduleAlignment, PermutedAxesDoNotMakeARival) {
  // The schedule +x, -x, +y, -y against a six-position log: 28 s later the log shows
  // +y, -y, +z, -z, which a free M fits as well by permuting the axes; the gyro's axes
  // are the table's (within 0.5), so the offset is 0.
  const auto run = test::six_position(100.0, 10.0);
  auto four = run;
  four.steps.resize(4);
  const auto log = test::simulate_log(run, adis_like(28, 50.0));
  const auto al = calib::align_schedule(log, four, log.t_s.front());
  ASSERT_TRUE(al.determined) << al.summary;
  EXPECT_NEAR(al.found_offset_s, 0.0, 3.0 * al.sigma_offset_s);
  EXPECT_FALSE(al.significant);
}
