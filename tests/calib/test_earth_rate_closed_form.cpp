// Earth rate against its closed form (issue 18): Omega_e = 7.2921150e-5 rad/s (WGS-84),
// in East-North-Up Omega_e (0, cos lat, sin lat) (spec section 3); seen in the global
// (platform) frame through the platform attitude R_enu_global: omega_global =
// R_enu_global^T omega_enu. The expected values below are written from that formula and
// the schedule's own time line (rest | ramp | settle | dwell), not with sim::TableMotion,
// so an error shared by the simulator and the segmentation does not cancel.
#include <gtest/gtest.h>

#include <cmath>

#include "imualign/calib/segmentation.hpp"
#include "imualign/sim/table_motion.hpp"

using namespace imualign;

namespace {

constexpr double kOmegaE = 7.2921150e-5;
const double kLat = 48.0 * M_PI / 180.0;

// Global x = North, y = West, z = Up: the columns of R_enu_global are the global axes in ENU.
Eigen::Matrix3d x_north_z_up() {
  Eigen::Matrix3d R;
  R << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  return R;
}

sim::RateTableSchedule one_step(const Eigen::Vector3d& axis, double rate_rad_s) {
  sim::RateTableSchedule s;
  sim::ScheduleStep st;
  st.axis_global = axis;
  st.rate_rad_s = rate_rad_s;
  st.dwell_s = 10.0;
  st.label = "step";
  s.steps.push_back(st);
  s.accel_rad_s2 = 0.5;
  s.settle_s = 1.0;
  s.rest_s = 1.0;
  s.earth.enabled = true;
  s.earth.latitude_rad = kLat;
  s.earth.R_enu_global_initial = x_north_z_up();
  return s;
}

// An ideal log of the commanded rates only (the reference must come from the schedule).
io::GyroLog ideal_log(const sim::RateTableSchedule& s, double fs) {
  sim::TableMotion m(s);
  const double end = m.timeline().back().t_end_s + 0.5;
  io::GyroLog log;
  log.path = "<ideal>";
  for (long k = 0; k / fs < end; ++k) {
    const double t = static_cast<double>(k) / fs;
    log.t_s.push_back(t);
    log.rate_sensor_rad_s.push_back(m.commanded_rad_s(t));
    log.line.push_back(static_cast<std::size_t>(k + 2));
  }
  log.sample_interval_s = 1 / fs;
  return log;
}

// Rotation angle of the platform at t, inside the constant-rate part of the first step.
double angle_at(const sim::RateTableSchedule& s, double t) {
  const double w = s.steps[0].rate_rad_s, a = s.accel_rad_s2;
  const double ramp = std::abs(w) / a;
  return w * ramp / 2 + w * (t - s.rest_s - ramp);
}

TEST(EarthRateClosedForm, AtRestInTheGlobalFrame) {
  // At rest with x = North, z = Up: horizontal part Omega_e cos(lat) on x, vertical on z.
  sim::TableMotion m(one_step(Eigen::Vector3d::UnitZ(), 0.5));
  const Eigen::Vector3d w = m.omega_global_rad_s(0.5);
  EXPECT_NEAR(w.x(), kOmegaE * std::cos(kLat), 1e-15);
  EXPECT_NEAR(w.y(), 0.0, 1e-15);
  EXPECT_NEAR(w.z(), kOmegaE * std::sin(kLat), 1e-15);
}

TEST(EarthRateClosedForm, SegmentReferenceAboutTheVertical) {
  // A step about Up (global z) at w: the vertical part stays Omega_e sin(lat) on z; the
  // horizontal part turns in the platform: Rz(theta)^T (Omega_e cos lat, 0, 0) =
  // Omega_e cos lat (cos theta, -sin theta, 0), averaged over the window's samples.
  const auto s = one_step(Eigen::Vector3d::UnitZ(), 0.5);
  const auto log = ideal_log(s, 100.0);
  calib::SegmentationOptions o;
  o.earth_rate = true;
  const auto r = calib::segment_log(log, s, o);
  ASSERT_EQ(r.segments.size(), 1u);
  const auto& seg = r.segments[0];
  ASSERT_GT(seg.count, 500u);
  Eigen::Vector3d expect = Eigen::Vector3d::Zero();
  for (std::size_t k = seg.first; k < seg.first + seg.count; ++k) {
    const double th = angle_at(s, log.t_s[k]);
    expect += kOmegaE * Eigen::Vector3d(std::cos(kLat) * std::cos(th), -std::cos(kLat) * std::sin(th), std::sin(kLat));
  }
  expect /= static_cast<double>(seg.count);
  expect.z() += 0.5;
  EXPECT_NEAR(seg.omega_global_rad_s.x(), expect.x(), 1e-12);
  EXPECT_NEAR(seg.omega_global_rad_s.y(), expect.y(), 1e-12);
  EXPECT_NEAR(seg.omega_global_rad_s.z(), expect.z(), 1e-12);
}

TEST(EarthRateClosedForm, SegmentReferenceAboutNorth) {
  // A step about North (global x) at w: the horizontal part stays Omega_e cos(lat) on x;
  // the vertical part turns: Rx(theta)^T (0, 0, Omega_e sin lat) = Omega_e sin lat (0, sin theta, cos theta).
  const auto s = one_step(Eigen::Vector3d::UnitX(), -0.4);
  const auto log = ideal_log(s, 100.0);
  calib::SegmentationOptions o;
  o.earth_rate = true;
  const auto r = calib::segment_log(log, s, o);
  ASSERT_EQ(r.segments.size(), 1u);
  const auto& seg = r.segments[0];
  ASSERT_GT(seg.count, 500u);
  Eigen::Vector3d expect = Eigen::Vector3d::Zero();
  for (std::size_t k = seg.first; k < seg.first + seg.count; ++k) {
    const double th = angle_at(s, log.t_s[k]);
    expect += kOmegaE * Eigen::Vector3d(std::cos(kLat), std::sin(kLat) * std::sin(th), std::sin(kLat) * std::cos(th));
  }
  expect /= static_cast<double>(seg.count);
  expect.x() += -0.4;
  EXPECT_NEAR(seg.omega_global_rad_s.x(), expect.x(), 1e-12);
  EXPECT_NEAR(seg.omega_global_rad_s.y(), expect.y(), 1e-12);
  EXPECT_NEAR(seg.omega_global_rad_s.z(), expect.z(), 1e-12);
  // Without earth_rate the reference is the commanded rate alone.
  const auto plain = calib::segment_log(log, s);
  EXPECT_NEAR(plain.segments[0].omega_global_rad_s.x(), -0.4, 1e-15);
  EXPECT_NEAR(plain.segments[0].omega_global_rad_s.z(), 0.0, 1e-15);
}

}  // namespace
