#include <Eigen/Dense>
#include "imualign/core/schedule.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace imualign {

namespace {
std::string step_name(const RateTableSchedule& s, std::size_t i) {
  std::string name = "step " + std::to_string(i + 1);
  if (!s.steps[i].label.empty()) name += " ('" + s.steps[i].label + "')";
  return name;
}
}  // namespace

void validate(const RateTableSchedule& schedule) {
  if (schedule.steps.empty()) throw std::invalid_argument("schedule: no steps");
  if (!(schedule.accel_rad_s2 > 0.0) || !std::isfinite(schedule.accel_rad_s2)) {
    throw std::invalid_argument("schedule: accel_dps2 must be positive and finite");
  }
  if (!(schedule.settle_s >= 0.0) || !std::isfinite(schedule.settle_s)) {
    throw std::invalid_argument("schedule: settle_s must be >= 0");
  }
  if (!(schedule.rest_s >= 0.0) || !std::isfinite(schedule.rest_s)) {
    throw std::invalid_argument("schedule: rest_s must be >= 0");
  }
  if (schedule.earth.enabled && !(std::fabs(schedule.earth.latitude_rad) <= M_PI / 2)) {
    throw std::invalid_argument("schedule: latitude_deg must lie in [-90, 90]");
  }
  for (std::size_t i = 0; i < schedule.steps.size(); ++i) {
    const ScheduleStep& st = schedule.steps[i];
    if (!st.axis_global.allFinite() || std::fabs(st.axis_global.norm() - 1.0) > 1e-9) {
      throw std::invalid_argument("schedule: " + step_name(schedule, i) + ": axis must be a unit vector");
    }
    if (!std::isfinite(st.rate_rad_s)) throw std::invalid_argument("schedule: " + step_name(schedule, i) + ": rate is not finite");
    if (!(st.dwell_s > 0.0) || !std::isfinite(st.dwell_s)) {
      throw std::invalid_argument("schedule: " + step_name(schedule, i) + ": dwell_s must be positive");
    }
  }
}

std::vector<Phase> build_timeline(const RateTableSchedule& schedule) {
  validate(schedule);
  std::vector<Phase> phases;
  double t = 0.0;
  const auto add = [&](double length, const Eigen::Vector3d& axis, double r0, double r1, PhaseKind kind, int step) {
    if (length <= 0.0) return;
    phases.push_back(Phase{t, t + length, axis, r0, r1, kind, step});
    t += length;
  };
  add(schedule.rest_s, Eigen::Vector3d::UnitZ(), 0.0, 0.0, PhaseKind::kRest, -1);
  for (std::size_t i = 0; i < schedule.steps.size(); ++i) {
    const ScheduleStep& st = schedule.steps[i];
    const int k = static_cast<int>(i);
    const double ramp = std::fabs(st.rate_rad_s) / schedule.accel_rad_s2;
    add(ramp, st.axis_global, 0.0, st.rate_rad_s, PhaseKind::kRamp, k);
    add(schedule.settle_s, st.axis_global, st.rate_rad_s, st.rate_rad_s, PhaseKind::kSettle, k);
    add(st.dwell_s, st.axis_global, st.rate_rad_s, st.rate_rad_s, PhaseKind::kDwell, k);
    add(ramp, st.axis_global, st.rate_rad_s, 0.0, PhaseKind::kRamp, k);
    add(schedule.rest_s, Eigen::Vector3d::UnitZ(), 0.0, 0.0, PhaseKind::kRest, -1);
  }
  return phases;
}

std::vector<DwellWindow> dwell_windows(const RateTableSchedule& schedule) {
  std::vector<DwellWindow> out;
  for (const Phase& p : build_timeline(schedule)) {
    if (p.kind == PhaseKind::kDwell) out.push_back(DwellWindow{p.t_begin_s, p.t_end_s, p.step});
  }
  return out;
}

double duration_s(const RateTableSchedule& schedule) {
  const auto phases = build_timeline(schedule);
  return phases.empty() ? 0.0 : phases.back().t_end_s;
}

bool parse_axis_name(const std::string& name, Eigen::Vector3d& axis) {
  std::string s = name;
  double sign = 1.0;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    sign = s[0] == '-' ? -1.0 : 1.0;
    s.erase(0, 1);
  }
  if (s == "x" || s == "X") axis = sign * Eigen::Vector3d::UnitX();
  else if (s == "y" || s == "Y") axis = sign * Eigen::Vector3d::UnitY();
  else if (s == "z" || s == "Z") axis = sign * Eigen::Vector3d::UnitZ();
  else return false;
  return true;
}

std::string axis_name(const Eigen::Vector3d& axis) {
  for (int i = 0; i < 3; ++i) {
    const char* names[3] = {"x", "y", "z"};
    if (axis.isApprox(Eigen::Vector3d::Unit(i), 1e-12)) return std::string("+") + names[i];
    if (axis.isApprox(-Eigen::Vector3d::Unit(i), 1e-12)) return std::string("-") + names[i];
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.6g, %.6g, %.6g)", axis(0), axis(1), axis(2));
  return buf;
}

}  // namespace imualign
