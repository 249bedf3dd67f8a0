#include "imualign/io/plan_json.hpp"

#include <climits>
#include <cmath>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/io/schedule_file.hpp"

namespace imualign::io {
namespace {

Json angles_json(const PlanAngles& a) {
  Json j = Json::object();
  for (const auto& [name, rad] : a) j[name + "_deg"] = units::rad_to_deg(rad);
  return j;
}

PlanAngles angles_from(const JsonFields& parent, const std::string& key) {
  const Json& o = parent.child(key);
  const JsonFields f(o, parent.file(), parent.path(key));
  PlanAngles out;
  for (auto it = o.begin(); it != o.end(); ++it) {
    const std::string& k = it.key();
    if (k.size() < 5 || k.compare(k.size() - 4, 4, "_deg") != 0) f.fail(k, "expected an angle key ending in _deg");
    out.emplace_back(k.substr(0, k.size() - 4), units::deg_to_rad(f.number(k)));
  }
  return out;
}

}  // namespace

Json plan_file_to_json(const PlanFile& p) {
  Json j;
  j["format"] = "imualign-plan";
  j["version"] = 1;
  j["inputs"] = {{"table_rate_dps", units::rad_s_to_dps(p.table_rate_rad_s)},
                 {"alignment_target_deg", units::rad_to_deg(p.alignment_target_rad)},
                 {"noise_margin", p.noise_margin},
                 {"noise_source", p.noise_source},
                 {"method", p.method}};
  j["required_noise_dps"] = units::rad_s_to_dps(p.required_noise_rad_s);
  j["required_noise_deg_h"] = units::rad_s_to_deg_h(p.required_noise_rad_s);
  j["averaging_time_s"] = p.averaging_time_s;
  j["dwell_s"] = p.dwell_s;
  j["allan_deviation_at_dwell_deg_h"] = units::rad_s_to_deg_h(p.allan_deviation_at_dwell_rad_s);
  j["steps"] = p.schedule.steps.size();
  j["total_test_time_s"] = p.total_test_time_s;
  j["schedule"] = schedule_to_json(p.schedule);
  j["predicted_sigma_M"] = to_json(p.predicted_sigma_M);
  j["predicted_sigma_bias_deg_h"] = to_json(Eigen::Vector3d(p.predicted_sigma_bias_rad_s * units::rad_s_to_deg_h(1.0)));
  j["predicted_sigma"] = angles_json(p.predicted_sigma_rad);
  if (p.verify) {
    const PlanFileVerify& v = *p.verify;
    j["verify"] = {{"runs", v.runs},
                   {"seeds", "1.." + std::to_string(v.runs)},
                   {"observed_sigma_M", to_json(v.observed_sigma_M)},
                   {"observed_sigma", angles_json(v.observed_sigma_rad)},
                   {"worst_angle", v.worst_angle},
                   {"worst_ratio_observed_predicted", v.worst_ratio_observed_predicted}};
  }
  j["notes"] = p.notes;
  return j;
}

PlanFile plan_file_from_json(const Json& j, const std::string& file) {
  check_format(j, file, "imualign-plan", 1);
  const JsonFields top(j, file, "");
  top.only_keys({"format", "version", "inputs", "required_noise_dps", "required_noise_deg_h", "averaging_time_s", "dwell_s",
                 "allan_deviation_at_dwell_deg_h", "steps", "total_test_time_s", "schedule", "predicted_sigma_M",
                 "predicted_sigma_bias_deg_h", "predicted_sigma", "verify", "notes"});
  PlanFile p;
  const JsonFields in(top.child("inputs"), file, "inputs");
  in.only_keys({"table_rate_dps", "alignment_target_deg", "noise_margin", "noise_source", "method"});
  p.table_rate_rad_s = units::dps_to_rad_s(in.number("table_rate_dps"));
  p.alignment_target_rad = units::deg_to_rad(in.number("alignment_target_deg"));
  p.noise_margin = in.number("noise_margin");
  p.noise_source = in.string("noise_source");
  p.method = in.string("method");
  p.required_noise_rad_s = units::dps_to_rad_s(top.number("required_noise_dps"));
  const double deg_h = units::deg_h_to_rad_s(top.number("required_noise_deg_h"));
  if (!(std::abs(deg_h - p.required_noise_rad_s) <= 1e-12 * std::abs(p.required_noise_rad_s))) {
    top.fail("required_noise_deg_h", "disagrees with required_noise_dps");
  }
  p.averaging_time_s = top.number("averaging_time_s");
  p.dwell_s = top.number("dwell_s");
  p.allan_deviation_at_dwell_rad_s = units::deg_h_to_rad_s(top.number("allan_deviation_at_dwell_deg_h"));
  p.total_test_time_s = top.number("total_test_time_s");
  p.schedule = schedule_from_json(top.child("schedule"), file);
  const long long steps = top.integer("steps", 0, LLONG_MAX);
  if (static_cast<std::size_t>(steps) != p.schedule.steps.size()) {
    top.fail("steps", "expected the schedule's number of steps, " + std::to_string(p.schedule.steps.size()));
  }
  p.predicted_sigma_M = top.matrix3("predicted_sigma_M");
  p.predicted_sigma_bias_rad_s = top.vector3("predicted_sigma_bias_deg_h") / units::rad_s_to_deg_h(1.0);
  p.predicted_sigma_rad = angles_from(top, "predicted_sigma");
  if (top.has("verify")) {
    const JsonFields v(top.child("verify"), file, "verify");
    v.only_keys({"runs", "seeds", "observed_sigma_M", "observed_sigma", "worst_angle", "worst_ratio_observed_predicted"});
    PlanFileVerify out;
    out.runs = static_cast<int>(v.integer("runs", 2, INT_MAX));
    if (v.string("seeds") != "1.." + std::to_string(out.runs)) v.fail("seeds", "expected \"1.." + std::to_string(out.runs) + "\"");
    out.observed_sigma_M = v.matrix3("observed_sigma_M");
    out.observed_sigma_rad = angles_from(v, "observed_sigma");
    out.worst_angle = v.string("worst_angle");
    out.worst_ratio_observed_predicted = v.number("worst_ratio_observed_predicted");
    p.verify = out;
  }
  p.notes = top.strings("notes");
  return p;
}

PlanFile read_plan_json(const std::string& path) { return plan_file_from_json(read_json_file(path), path); }

}  // namespace imualign::io
