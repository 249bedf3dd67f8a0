#include "imualign/io/budget_json.hpp"

#include <sstream>
#include <stdexcept>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/io/number.hpp"

namespace imualign::io {
namespace {

constexpr double kMmPerM = 1000.0;
constexpr const char* kAxis[3] = {"x", "y", "z"};

double deg(double rad) { return units::rad_to_deg(rad); }

Json distribution_json(const BudgetFileDistribution& d, const std::vector<double>& levels) {
  if (d.percentile_rad.size() != levels.size()) throw std::invalid_argument("budget file: a distribution's percentiles do not match the levels");
  Json p = Json::object();
  for (std::size_t i = 0; i < levels.size(); ++i) p[percentile_key(levels[i])] = deg(d.percentile_rad[i]);
  return {{"percentiles_deg", p}, {"mean_deg", deg(d.mean_rad)}, {"max_deg", deg(d.max_rad)}, {"histogram_counts", d.histogram_counts}};
}

std::vector<std::uint64_t> counts(const JsonFields& f, const std::string& key) {
  const Json& a = f.child(key);
  if (!a.is_array()) f.fail(key, "expected an array of counts");
  std::vector<std::uint64_t> out;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!a[i].is_number_unsigned()) f.fail(key, "expected whole counts >= 0, found " + a[i].dump() + " at [" + std::to_string(i) + "]");
    out.push_back(a[i].get<std::uint64_t>());
  }
  return out;
}

BudgetFileDistribution distribution(const JsonFields& parent, const std::string& key, std::vector<std::string>& keys) {
  const JsonFields d(parent.child(key), parent.file(), parent.path(key));
  d.only_keys({"percentiles_deg", "mean_deg", "max_deg", "histogram_counts"});
  BudgetFileDistribution out;
  const Json& p = d.child("percentiles_deg");
  const JsonFields pf(p, d.file(), d.path("percentiles_deg"));
  std::vector<std::string> names;
  for (auto it = p.begin(); it != p.end(); ++it) names.push_back(it.key());
  if (keys.empty()) {
    keys = names;
  } else if (names != keys) {
    d.fail("percentiles_deg", "expected the same percentiles as the first distribution (any_gyro_total)");
  }
  for (const std::string& n : names) out.percentile_rad.push_back(units::deg_to_rad(pf.number(n)));
  out.mean_rad = units::deg_to_rad(d.number("mean_deg"));
  out.max_rad = units::deg_to_rad(d.number("max_deg"));
  out.histogram_counts = counts(d, "histogram_counts");
  return out;
}

std::uint64_t whole(const JsonFields& f, const std::string& key) {
  const Json& v = f.child(key);
  if (!v.is_number_unsigned()) f.fail(key, "expected a whole number >= 0, found " + v.dump());
  return v.get<std::uint64_t>();
}

}  // namespace

std::string percentile_key(double level) {
  std::ostringstream key;
  key << 'p' << level;
  return key.str();
}

Json budget_file_to_json(const BudgetFile& b) {
  Json j;
  j["format"] = "imualign-budget";
  j["version"] = 1;
  j["inputs"] = {{"package_width_mm", b.package_width_m * kMmPerM},
                 {"package_length_mm", b.package_length_m * kMmPerM},
                 {"shelf_width_mm", b.shelf_width_m * kMmPerM},
                 {"shelf_length_mm", b.shelf_length_m * kMmPerM},
                 {"shelf_height_tolerance_mm", b.shelf_height_tolerance_m * kMmPerM},
                 {"hole_diameter_mm", b.hole_diameter_m * kMmPerM},
                 {"screw_diameter_mm", b.screw_diameter_m * kMmPerM},
                 {"hole_spacing_x_mm", b.hole_spacing_x_m * kMmPerM},
                 {"hole_spacing_y_mm", b.hole_spacing_y_m * kMmPerM},
                 {"imu_axis_to_frame_deg", deg(b.imu_axis_to_frame_rad)},
                 {"imu_axis_to_axis_deg", deg(b.imu_axis_to_axis_rad)}};
  j["article"] = {{"psi_x_deg", deg(b.psi_x_rad)},
                  {"psi_y_deg", deg(b.psi_y_rad)},
                  {"psi_z_deg", deg(b.psi_z_rad)},
                  {"rotation_radius_mm", b.rotation_radius_m * kMmPerM},
                  {"psi_sys_deg", deg(b.psi_sys_rad)},
                  {"psi_total_deg", deg(b.psi_total_rad)}};
  Json gyros = Json::object();
  for (int i = 0; i < 3; ++i) {
    const BudgetFileGyro& m = b.gyros[i];
    gyros[kAxis[i]] = {{"mount_worst_deg", deg(m.mount_worst_rad)},
                       {"worst_case_deg", deg(m.worst_case_rad)},
                       {"rss_deg", deg(m.rss_rad)},
                       {"monte_carlo_mount", distribution_json(m.monte_carlo_mount, b.percentiles)},
                       {"monte_carlo_total", distribution_json(m.monte_carlo_total, b.percentiles)}};
  }
  j["gyros"] = gyros;
  j["any_gyro_total"] = distribution_json(b.any_gyro_total, b.percentiles);
  j["monte_carlo"] = {{"distribution", b.distribution},
                      {"normal_sigmas_per_tolerance", b.normal_sigmas_per_tolerance},
                      {"samples", b.samples},
                      {"seed", b.seed},
                      {"histogram_bin_width_deg", deg(b.histogram_bin_width_rad)},
                      {"histogram_bins", b.histogram_bins}};
  j["imu_axis_to_axis_floor_deg"] = deg(b.imu_axis_to_axis_floor_rad);
  j["notes"] = b.notes;
  return j;
}

BudgetFile budget_file_from_json(const Json& j, const std::string& file) {
  check_format(j, file, "imualign-budget", 1);
  const JsonFields top(j, file, "");
  top.only_keys({"format", "version", "inputs", "article", "gyros", "any_gyro_total", "monte_carlo",
                 "imu_axis_to_axis_floor_deg", "notes"});
  BudgetFile b;
  const JsonFields in(top.child("inputs"), file, "inputs");
  in.only_keys({"package_width_mm", "package_length_mm", "shelf_width_mm", "shelf_length_mm", "shelf_height_tolerance_mm",
                "hole_diameter_mm", "screw_diameter_mm", "hole_spacing_x_mm", "hole_spacing_y_mm", "imu_axis_to_frame_deg",
                "imu_axis_to_axis_deg"});
  const auto m = [&](const char* key) { return in.number(key) / kMmPerM; };
  b.package_width_m = m("package_width_mm");
  b.package_length_m = m("package_length_mm");
  b.shelf_width_m = m("shelf_width_mm");
  b.shelf_length_m = m("shelf_length_mm");
  b.shelf_height_tolerance_m = m("shelf_height_tolerance_mm");
  b.hole_diameter_m = m("hole_diameter_mm");
  b.screw_diameter_m = m("screw_diameter_mm");
  b.hole_spacing_x_m = m("hole_spacing_x_mm");
  b.hole_spacing_y_m = m("hole_spacing_y_mm");
  b.imu_axis_to_frame_rad = units::deg_to_rad(in.number("imu_axis_to_frame_deg"));
  b.imu_axis_to_axis_rad = units::deg_to_rad(in.number("imu_axis_to_axis_deg"));
  const JsonFields art(top.child("article"), file, "article");
  art.only_keys({"psi_x_deg", "psi_y_deg", "psi_z_deg", "rotation_radius_mm", "psi_sys_deg", "psi_total_deg"});
  b.psi_x_rad = units::deg_to_rad(art.number("psi_x_deg"));
  b.psi_y_rad = units::deg_to_rad(art.number("psi_y_deg"));
  b.psi_z_rad = units::deg_to_rad(art.number("psi_z_deg"));
  b.rotation_radius_m = art.number("rotation_radius_mm") / kMmPerM;
  b.psi_sys_rad = units::deg_to_rad(art.number("psi_sys_deg"));
  b.psi_total_rad = units::deg_to_rad(art.number("psi_total_deg"));
  std::vector<std::string> keys;
  b.any_gyro_total = distribution(top, "any_gyro_total", keys);
  for (const std::string& k : keys) {
    double level = 0.0;
    if (k.size() < 2 || k[0] != 'p' || read_number(std::string_view(k).substr(1), level) != NumberStatus::kOk ||
        !(level > 0.0 && level <= 100.0) || percentile_key(level) != k) {
      throw InputError(file, 0, 0, "any_gyro_total.percentiles_deg." + k + ": expected a key p<level>, level in (0, 100] (p99)");
    }
    b.percentiles.push_back(level);
  }
  const JsonFields gyros(top.child("gyros"), file, "gyros");
  gyros.only_keys({"x", "y", "z"});
  for (int i = 0; i < 3; ++i) {
    const JsonFields g(gyros.child(kAxis[i]), file, gyros.path(kAxis[i]));
    g.only_keys({"mount_worst_deg", "worst_case_deg", "rss_deg", "monte_carlo_mount", "monte_carlo_total"});
    BudgetFileGyro& out = b.gyros[i];
    out.mount_worst_rad = units::deg_to_rad(g.number("mount_worst_deg"));
    out.worst_case_rad = units::deg_to_rad(g.number("worst_case_deg"));
    out.rss_rad = units::deg_to_rad(g.number("rss_deg"));
    out.monte_carlo_mount = distribution(g, "monte_carlo_mount", keys);
    out.monte_carlo_total = distribution(g, "monte_carlo_total", keys);
  }
  const JsonFields mc(top.child("monte_carlo"), file, "monte_carlo");
  mc.only_keys({"distribution", "normal_sigmas_per_tolerance", "samples", "seed", "histogram_bin_width_deg", "histogram_bins"});
  b.distribution = mc.string("distribution");
  b.normal_sigmas_per_tolerance = mc.number("normal_sigmas_per_tolerance");
  b.samples = whole(mc, "samples");
  b.seed = whole(mc, "seed");
  b.histogram_bin_width_rad = units::deg_to_rad(mc.number("histogram_bin_width_deg"));
  if (!(b.histogram_bin_width_rad > 0.0)) mc.fail("histogram_bin_width_deg", "expected a positive width");
  b.histogram_bins = mc.integer("histogram_bins", 1, 1LL << 31);
  b.imu_axis_to_axis_floor_rad = units::deg_to_rad(top.number("imu_axis_to_axis_floor_deg"));
  const Json& notes = top.child("notes");
  if (!notes.is_array()) top.fail("notes", "expected an array of strings");
  for (const Json& n : notes) {
    if (!n.is_string()) top.fail("notes", "expected an array of strings");
    b.notes.push_back(n.get<std::string>());
  }
  return b;
}

BudgetFile read_budget_json(const std::string& path) { return budget_file_from_json(read_json_file(path), path); }

}  // namespace imualign::io
