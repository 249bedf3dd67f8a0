#pragma once
// The result file of `imualign budget --out` / `--json` (format "imualign-budget", version
// 1; docs/formats.md): its one writer and its one reader, read by `impact --budget` and
// `report --budget`. The structs hold SI (m, rad); the file holds mm and deg, named in
// every key. design::budget_file (design/mount_budget.hpp) fills them from a MountBudget.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "imualign/io/json.hpp"

namespace imualign::io {

// A distribution of a misalignment angle over the Monte Carlo draws, rad.
struct BudgetFileDistribution {
  std::vector<double> percentile_rad;       // at BudgetFile::percentiles, in that order
  double mean_rad = 0.0;
  double max_rad = 0.0;
  std::vector<std::uint64_t> histogram_counts;  // bins of BudgetFile::histogram_bin_width_rad from 0
};

struct BudgetFileGyro {
  double mount_worst_rad = 0.0;
  double worst_case_rad = 0.0;
  double rss_rad = 0.0;
  BudgetFileDistribution monte_carlo_mount, monte_carlo_total;
};

struct BudgetFile {
  // inputs (the mount geometry), m and rad
  double package_width_m = 0.0, package_length_m = 0.0, shelf_width_m = 0.0, shelf_length_m = 0.0,
         shelf_height_tolerance_m = 0.0, hole_diameter_m = 0.0, screw_diameter_m = 0.0, hole_spacing_x_m = 0.0,
         hole_spacing_y_m = 0.0, imu_axis_to_frame_rad = 0.0, imu_axis_to_axis_rad = 0.0;
  // the article's figures (E1-E4)
  double psi_x_rad = 0.0, psi_y_rad = 0.0, psi_z_rad = 0.0, rotation_radius_m = 0.0, psi_sys_rad = 0.0,
         psi_total_rad = 0.0;
  std::array<BudgetFileGyro, 3> gyros;  // x, y, z
  BudgetFileDistribution any_gyro_total;
  // monte_carlo
  std::string distribution = "uniform";
  double normal_sigmas_per_tolerance = 3.0;
  std::uint64_t samples = 0;
  std::uint64_t seed = 0;
  double histogram_bin_width_rad = 0.0;
  long long histogram_bins = 0;
  std::vector<double> percentiles;  // levels in (0, 100]: key "p" + level ("p99.73")
  double imu_axis_to_axis_floor_rad = 0.0;
  std::vector<std::string> notes;
};

// The key of a percentile level ("p50", "p99.73"), as written.
std::string percentile_key(double level);

// The JSON; throws std::invalid_argument when a distribution's percentiles do not match
// `percentiles`.
Json budget_file_to_json(const BudgetFile& budget);

// Reads it back: format and version checked; unknown and missing keys, non-finite numbers,
// percentile keys that differ between distributions refused (InputError naming the file
// and the JSON path).
BudgetFile budget_file_from_json(const Json& j, const std::string& file);
BudgetFile read_budget_json(const std::string& path);

}  // namespace imualign::io
