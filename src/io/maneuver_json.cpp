#include "imualign/io/maneuver_json.hpp"

#include <cmath>
#include <limits>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"

namespace imualign::io {
namespace {

constexpr const char* kAxis[3] = {"x", "y", "z"};
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string unit_suffix(bool angle) { return angle ? "_deg" : "_dps"; }

Json maneuver_json(bool angle, const Eigen::Vector3d& motion) {
  return {{"kind", angle ? "angle" : "rate"}, {"motion_global" + unit_suffix(angle), to_json(Eigen::Vector3d(motion * units::kDegPerRad))}};
}

// The maneuver object: its kind and motion (SI).
bool read_maneuver(const JsonFields& top, Eigen::Vector3d& motion) {
  const JsonFields m(top.child("maneuver"), top.file(), "maneuver");
  const std::string kind = m.string("kind");
  if (kind != "rate" && kind != "angle") m.fail("kind", "expected \"rate\" or \"angle\", found \"" + kind + "\"");
  const bool angle = kind == "angle";
  m.only_keys({"kind", "motion_global" + unit_suffix(angle)});
  motion = m.vector3("motion_global" + unit_suffix(angle)) * units::kRadPerDeg;
  return angle;
}

Json bound_deg(double rad) { return std::isinf(rad) ? Json(nullptr) : Json(units::rad_to_deg(rad)); }

double bound_rad(const JsonFields& f, const std::string& key) {
  if (f.child(key).is_null()) return kInf;
  const double v = f.number(key);
  if (!(v >= 0.0)) f.fail(key, "expected an angle >= 0 or null (no bound)");
  return units::deg_to_rad(v);
}

}  // namespace

Json impact_file_to_json(const ImpactFile& r) {
  const std::string u = unit_suffix(r.angle);
  const double d = units::kDegPerRad;
  Json j;
  j["format"] = "imualign-impact";
  j["version"] = 1;
  j["misalignment_source"] = r.misalignment_source;
  j["maneuver"] = maneuver_json(r.angle, r.motion_global);
  j["worst_over_direction"] = r.worst_over_direction;
  j["reported" + u] = to_json(Eigen::Vector3d(r.reported * d));
  j["error" + u] = to_json(Eigen::Vector3d(r.error * d));
  j["on_axis_error" + u] = to_json(Eigen::Vector3d(r.on_axis_error * d));
  j["cross_axis_error" + u] = to_json(Eigen::Matrix3d(r.cross_axis_error * d));
  j["cross_axis_total" + u] = to_json(Eigen::Vector3d(r.cross_axis_total * d));
  if (!r.note.empty()) j["note"] = r.note;
  return j;
}

ImpactFile impact_file_from_json(const Json& j, const std::string& file) {
  check_format(j, file, "imualign-impact", 1);
  const JsonFields top(j, file, "");
  ImpactFile r;
  r.angle = read_maneuver(top, r.motion_global);
  const std::string u = unit_suffix(r.angle);
  top.only_keys({"format", "version", "misalignment_source", "maneuver", "worst_over_direction", "reported" + u, "error" + u,
                 "on_axis_error" + u, "cross_axis_error" + u, "cross_axis_total" + u, "note"});
  r.misalignment_source = top.string("misalignment_source");
  r.worst_over_direction = top.boolean("worst_over_direction");
  const double s = units::kRadPerDeg;
  r.reported = top.vector3("reported" + u) * s;
  r.error = top.vector3("error" + u) * s;
  r.on_axis_error = top.vector3("on_axis_error" + u) * s;
  r.cross_axis_error = top.matrix3("cross_axis_error" + u) * s;
  r.cross_axis_total = top.vector3("cross_axis_total" + u) * s;
  r.note = top.string_or("note", "");
  return r;
}

ImpactFile read_impact_json(const std::string& path) { return impact_file_from_json(read_json_file(path), path); }

Json allowable_file_to_json(const AllowableFile& a) {
  const std::string u = unit_suffix(a.angle);
  Json j;
  j["format"] = "imualign-allowable";
  j["version"] = 1;
  j["maneuver"] = maneuver_json(a.angle, a.motion_global);
  j["error_limit" + u] = Json::array();  // null = no limit (inf on the command line)
  for (int i = 0; i < 3; ++i) j["error_limit" + u].push_back(bound_deg(a.error_limit(i)));
  Json cross = Json::object(), on = Json::object(), any = Json::object(), comb = Json::object();
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      if (k != i) cross[std::string("phi_") + kAxis[i] + kAxis[k]] = bound_deg(a.cross_axis_rad(i, k));
    }
    on[std::string("psi_") + kAxis[i]] = bound_deg(a.on_axis_rad(i));
    any[kAxis[i]] = bound_deg(a.any_direction_rad(i));
    comb[kAxis[i]] = bound_deg(a.combined_rad(i));
  }
  j["cross_axis_deg"] = cross;
  j["on_axis_deg"] = on;
  j["any_direction_deg"] = any;
  j["combined_deg"] = comb;
  j["combined_all_deg"] = bound_deg(a.combined_all_rad);
  j["notes"] = a.notes;
  return j;
}

AllowableFile allowable_file_from_json(const Json& j, const std::string& file) {
  check_format(j, file, "imualign-allowable", 1);
  const JsonFields top(j, file, "");
  AllowableFile a;
  a.angle = read_maneuver(top, a.motion_global);
  const std::string u = unit_suffix(a.angle);
  top.only_keys({"format", "version", "maneuver", "error_limit" + u, "cross_axis_deg", "on_axis_deg", "any_direction_deg",
                 "combined_deg", "combined_all_deg", "notes"});
  const Json& lim = top.child("error_limit" + u);
  if (!lim.is_array() || lim.size() != 3) top.fail("error_limit" + u, "expected an array of 3 limits (null: no limit)");
  for (int i = 0; i < 3; ++i) {
    const Json& v = lim[static_cast<std::size_t>(i)];
    if (v.is_null()) {
      a.error_limit(i) = kInf;
    } else if (v.is_number() && std::isfinite(v.get<double>()) && v.get<double>() > 0.0) {
      a.error_limit(i) = v.get<double>() * units::kRadPerDeg;
    } else {
      top.fail("error_limit" + u, "expected positive limits or null (no limit), found " + v.dump());
    }
  }
  const JsonFields cross(top.child("cross_axis_deg"), file, "cross_axis_deg");
  const JsonFields on(top.child("on_axis_deg"), file, "on_axis_deg");
  const JsonFields any(top.child("any_direction_deg"), file, "any_direction_deg");
  const JsonFields comb(top.child("combined_deg"), file, "combined_deg");
  cross.only_keys({"phi_xy", "phi_xz", "phi_yx", "phi_yz", "phi_zx", "phi_zy"});
  on.only_keys({"psi_x", "psi_y", "psi_z"});
  any.only_keys({"x", "y", "z"});
  comb.only_keys({"x", "y", "z"});
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) {
      if (k != i) a.cross_axis_rad(i, k) = bound_rad(cross, std::string("phi_") + kAxis[i] + kAxis[k]);
    }
    a.on_axis_rad(i) = bound_rad(on, std::string("psi_") + kAxis[i]);
    a.any_direction_rad(i) = bound_rad(any, kAxis[i]);
    a.combined_rad(i) = bound_rad(comb, kAxis[i]);
  }
  a.combined_all_rad = bound_rad(top, "combined_all_deg");
  a.notes = top.strings("notes");
  return a;
}

AllowableFile read_allowable_json(const std::string& path) { return allowable_file_from_json(read_json_file(path), path); }

}  // namespace imualign::io
