#include <Eigen/Dense>
#include "imualign/design/mount_budget.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "imualign/core/decomposition.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/design/input_file.hpp"

namespace imualign::design {
namespace {

constexpr double kMmPerM = 1000.0;

[[noreturn]] void bad(const std::string& what, double value, const char* unit, const std::string& expected) {
  std::ostringstream s;
  s << what << " must be " << expected << " (got " << value << ' ' << unit << ')';
  throw std::invalid_argument(s.str());
}

void require_positive_mm(const char* what, double value_m) {
  if (!(value_m > 0.0) || !std::isfinite(value_m)) bad(what, value_m * kMmPerM, "mm", "positive");
}

void require_nonnegative(const char* what, double value, double to_file, const char* unit) {
  if (!(value >= 0.0) || !std::isfinite(value)) bad(what, value * to_file, unit, ">= 0");
}

// Angle between a unit vector and global axis i (atan2 form, accurate near 0).
double tilt_from_axis(const Eigen::Vector3d& u, int i) {
  return std::atan2(u.cross(Eigen::Vector3d::Unit(i)).norm(), u(i));
}

// The mount's rotation vector from signed tolerances (header comment; E2-E4).
Eigen::Vector3d mount_rotation_vector(const MountGeometry& g, double dh_width_m, double dh_length_m, double dd_m,
                                      double rotation_radius_m) {
  return {std::atan(dh_length_m / (g.package_length_m - g.shelf_length_m)),  // (E3) tilts y
          std::atan(dh_width_m / (g.package_width_m - g.shelf_width_m)),     // (E2) tilts x
          std::atan(dd_m / (2.0 * rotation_radius_m))};                      // (E4)
}

// Percentile p (0..100] of sorted samples, linear interpolation between order statistics.
double percentile_of_sorted(const std::vector<double>& sorted, double p) {
  const double pos = p / 100.0 * static_cast<double>(sorted.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(pos);
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (pos - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

AngleDistribution summarise(std::vector<double>& samples, const std::vector<double>& percentiles, double bin_width,
                            int bins) {
  AngleDistribution d;
  std::sort(samples.begin(), samples.end());
  for (double p : percentiles) d.percentile_rad.push_back(percentile_of_sorted(samples, p));
  double sum = 0.0;
  for (double v : samples) sum += v;
  d.mean_rad = sum / static_cast<double>(samples.size());
  d.max_rad = samples.back();
  d.histogram.assign(static_cast<std::size_t>(bins), 0);
  for (double v : samples) {
    const int k = bin_width > 0.0 ? static_cast<int>(v / bin_width) : 0;
    ++d.histogram[static_cast<std::size_t>(std::clamp(k, 0, bins - 1))];
  }
  return d;
}

}  // namespace

void validate(const MountGeometry& g) {
  require_positive_mm("package width W", g.package_width_m);
  require_positive_mm("package length L", g.package_length_m);
  require_positive_mm("shelf width W1", g.shelf_width_m);
  require_positive_mm("shelf length L1", g.shelf_length_m);
  require_positive_mm("hole diameter D_H", g.hole_diameter_m);
  require_positive_mm("screw diameter D_M", g.screw_diameter_m);
  require_positive_mm("hole spacing along x", g.hole_spacing_x_m);
  require_positive_mm("hole spacing along y", g.hole_spacing_y_m);
  require_nonnegative("shelf height tolerance", g.shelf_height_tolerance_m, kMmPerM, "mm");
  require_nonnegative("IMU axis-to-frame misalignment", g.imu_axis_to_frame_rad, units::kDegPerRad, "deg");
  require_nonnegative("IMU axis-to-axis misalignment", g.imu_axis_to_axis_rad, units::kDegPerRad, "deg");
  if (g.shelf_width_m >= g.package_width_m) {
    bad("shelf width W1", g.shelf_width_m * kMmPerM, "mm", "smaller than the package width W");
  }
  if (g.shelf_length_m >= g.package_length_m) {
    bad("shelf length L1", g.shelf_length_m * kMmPerM, "mm", "smaller than the package length L");
  }
  if (g.screw_diameter_m > g.hole_diameter_m) {
    std::ostringstream s;
    s << "screw diameter D_M (" << g.screw_diameter_m * kMmPerM << " mm) is larger than the hole diameter D_H ("
      << g.hole_diameter_m * kMmPerM << " mm): the screw does not fit";
    throw std::invalid_argument(s.str());
  }
  if (g.imu_axis_to_frame_rad >= units::kPi / 2.0) bad("IMU axis-to-frame misalignment", g.imu_axis_to_frame_rad * units::kDegPerRad, "deg", "below 90");
}

const char* distribution_name(ToleranceDistribution d) {
  return d == ToleranceDistribution::kNormal ? "normal" : "uniform";
}

ToleranceDistribution parse_distribution(const std::string& name) {
  if (name == "uniform") return ToleranceDistribution::kUniform;
  if (name == "normal") return ToleranceDistribution::kNormal;
  throw std::invalid_argument("distribution: unknown '" + name + "'; expected uniform or normal");
}

ArticleFigures article_figures(const MountGeometry& g) {
  validate(g);
  ArticleFigures a;
  a.rotation_radius_m = std::hypot(g.hole_spacing_x_m, g.hole_spacing_y_m) / 2.0;  // docs/math.md section 1, below (E4)
  const Eigen::Vector3d delta = mount_rotation_vector(g, g.shelf_height_tolerance_m, g.shelf_height_tolerance_m,
                                                      g.hole_diameter_m - g.screw_diameter_m, a.rotation_radius_m);
  a.psi_x_rad = delta.y();  // (E2)
  a.psi_y_rad = delta.x();  // (E3)
  a.psi_z_rad = delta.z();  // (E4)
  a.psi_sys_rad = std::max({a.psi_x_rad, a.psi_y_rad, a.psi_z_rad});  // Psi_SYS = max, article example 1
  a.psi_total_rad = std::hypot(g.imu_axis_to_frame_rad, a.psi_sys_rad);  // (E1)
  return a;
}

MountBudget compute_mount_budget(const MountGeometry& g, const MountBudgetOptions& o) {
  if (o.samples < 100) throw std::invalid_argument("budget: samples must be at least 100");
  if (o.histogram_bins < 1) throw std::invalid_argument("budget: histogram_bins must be at least 1");
  if (!(o.normal_sigmas_per_tolerance > 0.0)) throw std::invalid_argument("budget: normal_sigmas_per_tolerance must be positive");
  for (double p : o.percentiles) {
    if (!(p > 0.0 && p <= 100.0)) throw std::invalid_argument("budget: percentiles must lie in (0, 100]");
  }
  MountBudget b;
  b.geometry = g;
  b.options = o;
  b.article = article_figures(g);  // validates g
  b.imu_axis_to_axis_floor_rad = g.imu_axis_to_axis_rad;
  const double h = g.shelf_height_tolerance_m, c = g.hole_diameter_m - g.screw_diameter_m;
  const double psi_imu = g.imu_axis_to_frame_rad;

  // Worst case and RSS per gyro: corners of the tolerance box (the tilt is convex in delta).
  for (int i = 0; i < 3; ++i) {
    double worst = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d delta = mount_rotation_vector(g, (corner & 1) ? h : -h, (corner & 2) ? h : -h,
                                                          (corner & 4) ? c : -c, b.article.rotation_radius_m);
      worst = std::max(worst, tilt_from_axis(rotation_from_vector(delta).col(i), i));
    }
    b.gyro[i].mount_worst_rad = worst;
    b.gyro[i].worst_case_rad = worst + psi_imu;
    b.gyro[i].rss_rad = std::hypot(worst, psi_imu);  // (E1) per gyro
  }

  // Monte Carlo.
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> unit_uniform(0.0, 1.0);
  std::normal_distribution<double> unit_normal(0.0, 1.0);
  const bool normal = o.distribution == ToleranceDistribution::kNormal;
  const double k = o.normal_sigmas_per_tolerance;
  const auto draw = [&](double tol) { return normal ? unit_normal(rng) * tol / k : (2.0 * unit_uniform(rng) - 1.0) * tol; };
  const std::size_t n = o.samples;
  std::vector<double> mount[3], total[3], any(n);
  for (int i = 0; i < 3; ++i) {
    mount[i].resize(n);
    total[i].resize(n);
  }
  for (std::size_t s = 0; s < n; ++s) {
    const double dh_w = draw(h), dh_l = draw(h), dd = draw(c);
    const Eigen::Matrix3d R_global_package =
        rotation_from_vector(mount_rotation_vector(g, dh_w, dh_l, dd, b.article.rotation_radius_m));
    double largest = 0.0;
    for (int i = 0; i < 3; ++i) {
      // IMU tilt of axis i against the package: a random direction perpendicular to e_i.
      double t1, t2;
      if (normal) {
        t1 = unit_normal(rng) * psi_imu / k;
        t2 = unit_normal(rng) * psi_imu / k;
      } else {
        const double r = psi_imu * std::sqrt(unit_uniform(rng)), a = 2.0 * units::kPi * unit_uniform(rng);
        t1 = r * std::cos(a);
        t2 = r * std::sin(a);
      }
      const double tilt = std::hypot(t1, t2);
      const Eigen::Vector3d ej = Eigen::Vector3d::Unit((i + 1) % 3), ek = Eigen::Vector3d::Unit((i + 2) % 3);
      Eigen::Vector3d u_package = std::cos(tilt) * Eigen::Vector3d::Unit(i);
      if (tilt > 0.0) u_package += std::sin(tilt) / tilt * (t1 * ej + t2 * ek);
      mount[i][s] = tilt_from_axis(R_global_package.col(i), i);
      total[i][s] = tilt_from_axis(R_global_package * u_package, i);
      largest = std::max(largest, total[i][s]);
    }
    any[s] = largest;
  }
  b.histogram_bin_width_rad = *std::max_element(any.begin(), any.end()) / o.histogram_bins;
  for (int i = 0; i < 3; ++i) {
    b.gyro[i].mount = summarise(mount[i], o.percentiles, b.histogram_bin_width_rad, o.histogram_bins);
    b.gyro[i].total = summarise(total[i], o.percentiles, b.histogram_bin_width_rad, o.histogram_bins);
  }
  b.any_gyro_total = summarise(any, o.percentiles, b.histogram_bin_width_rad, o.histogram_bins);
  return b;
}

namespace {

const std::vector<InputKey>& mount_keys() {
  static const std::vector<InputKey> keys = {
      {"format", ""}, {"version", ""},
      {"package_width", "mm"}, {"package_length", "mm"}, {"shelf_width", "mm"}, {"shelf_length", "mm"},
      {"shelf_height_tolerance", "mm"}, {"hole_diameter", "mm"}, {"screw_diameter", "mm"},
      {"hole_spacing_x", "mm"}, {"hole_spacing_y", "mm"}, {"imu_axis_to_frame", "deg"},
      {"imu_axis_to_axis", "deg"}, {"distribution", ""}, {"normal_sigmas_per_tolerance", ""},
      {"samples", ""}, {"seed", ""}, {"histogram_bins", ""}};
  return keys;
}

// A whole number in [minimum, maximum] (checked before any cast: a value beyond the target
// type's range must be refused, not converted).
double whole_number(const io::JsonFields& f, const std::string& key, double fallback, double minimum, double maximum) {
  const double v = f.number_or(key, fallback);
  if (v != std::floor(v) || v < minimum || v > maximum) {
    std::ostringstream s;
    s.precision(17);
    s << "expected a whole number from " << minimum << " to " << maximum << ", found " << v;
    f.fail(key, s.str());
  }
  return v;
}

io::BudgetFileDistribution distribution_file(const AngleDistribution& d) {
  return {d.percentile_rad, d.mean_rad, d.max_rad, std::vector<std::uint64_t>(d.histogram.begin(), d.histogram.end())};
}

}  // namespace

void mount_inputs_from_json(const io::Json& j, const std::string& file, MountGeometry& g, MountBudgetOptions& o) {
  check_keys(j, file, "", mount_keys());
  const io::JsonFields f(j, file, "");
  const auto mm = [&](const char* key, double fallback_m) { return f.number_or(key, fallback_m * kMmPerM) / kMmPerM; };
  g.package_width_m = mm("package_width_mm", g.package_width_m);
  g.package_length_m = mm("package_length_mm", g.package_length_m);
  g.shelf_width_m = mm("shelf_width_mm", g.shelf_width_m);
  g.shelf_length_m = mm("shelf_length_mm", f.has("shelf_width_mm") && g.shelf_length_m == 0.0 ? g.shelf_width_m : g.shelf_length_m);
  g.shelf_height_tolerance_m = mm("shelf_height_tolerance_mm", g.shelf_height_tolerance_m);
  g.hole_diameter_m = mm("hole_diameter_mm", g.hole_diameter_m);
  g.screw_diameter_m = mm("screw_diameter_mm", g.screw_diameter_m);
  g.hole_spacing_x_m = mm("hole_spacing_x_mm", g.hole_spacing_x_m);
  g.hole_spacing_y_m = mm("hole_spacing_y_mm", g.hole_spacing_y_m);
  g.imu_axis_to_frame_rad = units::deg_to_rad(f.number_or("imu_axis_to_frame_deg", units::rad_to_deg(g.imu_axis_to_frame_rad)));
  g.imu_axis_to_axis_rad = units::deg_to_rad(f.number_or("imu_axis_to_axis_deg", units::rad_to_deg(g.imu_axis_to_axis_rad)));
  if (f.has("distribution")) {
    try {
      o.distribution = parse_distribution(f.string("distribution"));
    } catch (const std::invalid_argument& e) {
      throw InputError(file, 0, 0, e.what());
    }
  }
  o.normal_sigmas_per_tolerance = f.number_or("normal_sigmas_per_tolerance", o.normal_sigmas_per_tolerance);
  o.samples = static_cast<std::size_t>(whole_number(f, "samples", static_cast<double>(o.samples), 100, kMaxBudgetSamples));
  o.seed = static_cast<std::uint64_t>(whole_number(f, "seed", static_cast<double>(o.seed), 0, 9007199254740992.0));  // 2^53
  o.histogram_bins = static_cast<int>(whole_number(f, "histogram_bins", o.histogram_bins, 1, 1e6));
}

io::BudgetFile budget_file(const MountBudget& b) {
  const MountGeometry& g = b.geometry;
  io::BudgetFile f;
  f.package_width_m = g.package_width_m;
  f.package_length_m = g.package_length_m;
  f.shelf_width_m = g.shelf_width_m;
  f.shelf_length_m = g.shelf_length_m;
  f.shelf_height_tolerance_m = g.shelf_height_tolerance_m;
  f.hole_diameter_m = g.hole_diameter_m;
  f.screw_diameter_m = g.screw_diameter_m;
  f.hole_spacing_x_m = g.hole_spacing_x_m;
  f.hole_spacing_y_m = g.hole_spacing_y_m;
  f.imu_axis_to_frame_rad = g.imu_axis_to_frame_rad;
  f.imu_axis_to_axis_rad = g.imu_axis_to_axis_rad;
  f.psi_x_rad = b.article.psi_x_rad;
  f.psi_y_rad = b.article.psi_y_rad;
  f.psi_z_rad = b.article.psi_z_rad;
  f.rotation_radius_m = b.article.rotation_radius_m;
  f.psi_sys_rad = b.article.psi_sys_rad;
  f.psi_total_rad = b.article.psi_total_rad;
  for (int i = 0; i < 3; ++i) {
    const GyroMisalignment& m = b.gyro[i];
    f.gyros[i] = {m.mount_worst_rad, m.worst_case_rad, m.rss_rad, distribution_file(m.mount), distribution_file(m.total)};
  }
  f.any_gyro_total = distribution_file(b.any_gyro_total);
  f.distribution = distribution_name(b.options.distribution);
  f.normal_sigmas_per_tolerance = b.options.normal_sigmas_per_tolerance;
  f.samples = b.options.samples;
  f.seed = b.options.seed;
  f.histogram_bin_width_rad = b.histogram_bin_width_rad;
  f.histogram_bins = b.options.histogram_bins;
  f.percentiles = b.options.percentiles;
  f.imu_axis_to_axis_floor_rad = b.imu_axis_to_axis_floor_rad;
  f.notes = {"x gyro sees hypot(delta_y, delta_z) of the mount rotation vector; W along x, L along y",
             "worst_case adds the IMU axis-to-frame figure to the mount's worst tilt; rss combines them by (E1)",
             "imu_axis_to_axis_floor_deg remains after an alignment that corrects only a rigid rotation"};
  return f;
}

}  // namespace imualign::design
