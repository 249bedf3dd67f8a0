// imualign allowable: the largest misalignment a maneuver tolerates within per-axis error limits
// (docs/math.md section 2).
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "cli_util.hpp"
#include "command.hpp"
#include "design_flags.hpp"
#include "imualign/core/units.hpp"
#include "imualign/design/allowable.hpp"
#include "imualign/io/json.hpp"

namespace imualign::cli {
namespace {

struct AllowableFlags {
  ManeuverFlags maneuver;
  std::string limit_deg, limit_dps;
  bool json = false;
};

std::string bound_text(double rad) {
  if (std::isinf(rad)) return "no limit";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4f", units::rad_to_deg(rad));
  return buf;
}

int run_allowable(const AllowableFlags& f) {
  const design::Maneuver maneuver = f.maneuver.parse();
  const bool rate = maneuver.kind == design::ManeuverKind::kRate;
  const std::string& limit_text = rate ? f.limit_dps : f.limit_deg;
  const char* limit_flag = rate ? "--error-limit-dps" : "--error-limit-deg";
  if (limit_text.empty() || !(rate ? f.limit_deg : f.limit_dps).empty()) {
    throw std::invalid_argument(std::string("a ") + (rate ? "rate" : "angle") + " maneuver needs its limits as " +
                                limit_flag + " (one number for all axes, or x,y,z; inf = no limit)");
  }
  const Eigen::Vector3d limit_file = limit_text.find(',') == std::string::npos
                                         ? Eigen::Vector3d::Constant(parse_numbers(limit_text, limit_flag, 1, true)[0])
                                         : parse_vector3(limit_text, limit_flag, true);
  const design::Allowable a = design::allowable_misalignment(maneuver, limit_file * units::kRadPerDeg);
  const char* names[3] = {"x", "y", "z"};
  if (f.json) {
    const io::Json j = io::allowable_file_to_json(design::allowable_file(a, maneuver, limit_file * units::kRadPerDeg));
    print_json(j);
    return 0;
  }
  std::printf("Largest misalignment, deg, keeping each axis within its limit (exact, E8-E13):\n");
  std::printf("  gyro  limit(%s)  cross-axis terms        on-axis Psi  any direction  combined\n", maneuver_unit(maneuver));
  for (int i = 0; i < 3; ++i) {
    const int j = i == 0 ? 1 : 0, k = i == 2 ? 1 : 2;  // the other two axes in order
    std::printf("  %-4s  %9.4g  phi_%s%s %-8s phi_%s%s %-8s %-12s %-14s %s\n", names[i], limit_file(i), names[i], names[j],
                bound_text(a.cross_axis_rad(i, j)).c_str(), names[i], names[k], bound_text(a.cross_axis_rad(i, k)).c_str(),
                bound_text(a.on_axis_rad(i)).c_str(), bound_text(a.any_direction_rad(i)).c_str(),
                bound_text(a.combined_rad(i)).c_str());
  }
  std::printf("All six cross-axis terms at once, worst signs: %s deg\n", bound_text(a.combined_all_rad).c_str());
  return 0;
}

}  // namespace

Subcommand add_allowable(CLI::App& root) {
  auto flags = std::make_shared<AllowableFlags>();
  CLI::App* app = root.add_subcommand("allowable", "Largest misalignment of each kind that keeps every axis within its error limit");
  app->footer(
      "Units: rates deg/s, angles deg; limits in the maneuver's unit. Reports each cross-axis term phi_ij and each\n"
      "on-axis term Psi_i alone, the largest tilt of each gyro in its worst direction, and the common bound when\n"
      "all terms act at once with worst-case signs. Exact (no small-angle shortcut); 'no limit' when a term\n"
      "cannot reach the limit at any angle.\n"
      "Example (docs/math.md worked case 2: phi_yz <= 1.91 deg, Psi_z <= 14.8 deg):\n"
      "  imualign allowable --angle-deg 0,0,30 --error-limit-deg 1");
  flags->maneuver.add(app);
  app->add_option("--error-limit-deg", flags->limit_deg, "Error limit per axis for an angle maneuver, deg (x,y,z or one value)");
  app->add_option("--error-limit-dps", flags->limit_dps, "Error limit per axis for a rate maneuver, deg/s (x,y,z or one value)");
  app->add_flag("--json", flags->json, "JSON on stdout instead of the table");
  return {app, [flags] { return run_allowable(*flags); }};
}

}  // namespace imualign::cli
