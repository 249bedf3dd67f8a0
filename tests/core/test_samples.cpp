// Log sample types in core (issue 11 item 4): the origin of a sample for messages, and the
// old io/sim/calib names naming the same types.
#include <gtest/gtest.h>

#include <stdexcept>
#include <type_traits>

#include "imualign/calib/static_detection.hpp"
#include "imualign/core/samples.hpp"
#include "imualign/io/gyro_log.hpp"
#include "imualign/io/imu_log.hpp"
#include "imualign/io/schedule_file.hpp"
#include "imualign/sim/gyro_simulator.hpp"

namespace imualign {
namespace {

TEST(Samples, OriginNamesTheFileLineWhenKnownAndTheIndexOtherwise) {
  GyroLog g;
  g.path = "run.csv";
  g.t_s = {0.0, 0.1, 0.2};
  g.line = {3, 4, 7};
  EXPECT_EQ(g.origin(2), "run.csv:7");
  EXPECT_EQ(g.origin(5), "run.csv: sample 5");  // past the recorded lines
  ImuLog m;  // made in memory: no file, no lines
  m.t_s = {0.0};
  EXPECT_EQ(m.origin(0), "sample 0");
  m.line = {12};
  EXPECT_EQ(m.origin(0), "line 12");
}

TEST(Samples, OldNamesAreTheCoreTypes) {
  static_assert(std::is_same_v<io::GyroLog, GyroLog>);
  static_assert(std::is_same_v<io::ImuLog, ImuLog>);
  static_assert(std::is_same_v<io::RateUnit, RateUnit>);
  static_assert(std::is_same_v<sim::GyroSample, GyroSample>);
  static_assert(std::is_same_v<sim::RateTableSchedule, RateTableSchedule>);
  static_assert(std::is_same_v<calib::StaticInterval, StaticInterval>);
  static_assert(std::is_same_v<calib::MotionSegment, MotionSegment>);
  GyroLogLayout layout;
  EXPECT_DOUBLE_EQ(layout.to_rad_s(), units::kRadPerDeg);
  layout.unit = RateUnit::kRadPerSecond;
  EXPECT_EQ(layout.to_rad_s(), 1.0);
  EXPECT_EQ(parse_segment_kind(segment_kind_name(SegmentKind::kConstantRate)), SegmentKind::kConstantRate);
  EXPECT_THROW(parse_segment_kind("spinning"), std::invalid_argument);
}

}  // namespace
}  // namespace imualign
