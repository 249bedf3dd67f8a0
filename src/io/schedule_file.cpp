#include <Eigen/Dense>
#include "imualign/io/schedule_file.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"

namespace imualign::io {

sim::RateTableSchedule schedule_from_json(const Json& j, const std::string& file) {
  check_format(j, file, "imualign-schedule", 1);
  const JsonFields top(j, file, "");
  // Unknown keys are refused (docs/formats.md): a misspelt "settle" must not leave the
  // default settle_s in place. "description" is free text for the user.
  top.only_keys({"format", "version", "description", "accel_dps2", "settle_s", "rest_s", "site", "steps"});
  if (top.has("description")) (void)top.string("description");
  sim::RateTableSchedule s;
  s.accel_rad_s2 = units::dps_to_rad_s(top.number_or("accel_dps2", units::rad_s_to_dps(s.accel_rad_s2)));
  s.settle_s = top.number_or("settle_s", s.settle_s);
  s.rest_s = top.number_or("rest_s", s.rest_s);
  if (top.has("site")) {
    const JsonFields site(top.child("site"), file, "site");
    site.only_keys({"latitude_deg", "R_enu_global_initial"});
    s.earth.enabled = true;
    s.earth.latitude_rad = units::deg_to_rad(site.number("latitude_deg"));
    if (site.has("R_enu_global_initial")) {
      const Eigen::Matrix3d R = site.matrix3("R_enu_global_initial");
      if (!(R * R.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-9) || R.determinant() < 0) {
        site.fail("R_enu_global_initial", "expected a rotation matrix (orthonormal, det = +1)");
      }
      s.earth.R_enu_global_initial = R;
    }
  }
  const Json& steps = top.child("steps");
  if (!steps.is_array() || steps.empty()) top.fail("steps", "expected a non-empty array of steps");
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const JsonFields st(steps[i], file, "steps[" + std::to_string(i) + "]");
    st.only_keys({"axis", "rate_dps", "dwell_s", "label"});
    sim::ScheduleStep step;
    const Json& axis = st.child("axis");
    if (axis.is_string()) {
      if (!sim::parse_axis_name(axis.get<std::string>(), step.axis_global)) {
        st.fail("axis", "expected +x, -x, +y, -y, +z, -z or a unit vector [x, y, z], found \"" +
                            axis.get<std::string>() + "\"");
      }
    } else {
      step.axis_global = st.vector3("axis");
      const double n = step.axis_global.norm();
      if (std::fabs(n - 1.0) > 1e-6) st.fail("axis", "expected a unit vector, its norm is " + std::to_string(n));
      step.axis_global /= n;
    }
    step.rate_rad_s = units::dps_to_rad_s(st.number("rate_dps"));
    step.dwell_s = st.number("dwell_s");
    if (!(step.dwell_s > 0)) st.fail("dwell_s", "expected a positive duration in seconds");
    step.label = st.string_or("label", "");
    if (step.label.empty()) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%s %g dps", sim::axis_name(step.axis_global).c_str(),
                    units::rad_s_to_dps(step.rate_rad_s));
      step.label = buf;
    }
    s.steps.push_back(step);
  }
  try {
    sim::validate(s);
  } catch (const std::invalid_argument& e) {
    throw InputError(file, 0, 0, e.what());
  }
  return s;
}

sim::RateTableSchedule read_schedule_file(const std::string& path) { return schedule_from_json(read_json_file(path), path); }

Json schedule_to_json(const sim::RateTableSchedule& s) {
  Json j;
  j["format"] = "imualign-schedule";
  j["version"] = 1;
  j["accel_dps2"] = units::rad_s_to_dps(s.accel_rad_s2);
  j["settle_s"] = s.settle_s;
  j["rest_s"] = s.rest_s;
  if (s.earth.enabled) {
    j["site"]["latitude_deg"] = units::rad_to_deg(s.earth.latitude_rad);
    j["site"]["R_enu_global_initial"] = to_json(s.earth.R_enu_global_initial);
  }
  j["steps"] = Json::array();
  for (const auto& st : s.steps) {
    Json o;
    const std::string name = sim::axis_name(st.axis_global);
    if (name[0] == '+' || name[0] == '-') o["axis"] = name;
    else o["axis"] = to_json(st.axis_global);
    o["rate_dps"] = units::rad_s_to_dps(st.rate_rad_s);
    o["dwell_s"] = st.dwell_s;
    o["label"] = st.label;
    j["steps"].push_back(o);
  }
  return j;
}

}  // namespace imualign::io
