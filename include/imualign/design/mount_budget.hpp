#pragma once
// Mount tolerance budget: how misaligned a gyro triad will be once bolted into the system,
// before hardware exists (docs/math.md section 1).
//
// The article's per-axis figures (E2-E4) and their combination with the datasheet
// (E1), and the rotation-vector model (docs/math.md E39) of the mount: each tolerance, with its
// sign, gives one component of the rotation vector delta of the package in the global frame:
//   delta_y = atan(dH_width / (W - W1))   the x axis tilts when the shelves differ across W (E2)
//   delta_x = atan(dH_length / (L - L1))  the y axis tilts when they differ along L (E3)
//   delta_z = atan(dD / (2 R_S))          screw-in-hole clearance turns the package (E4)
// with dH_* in [-H, H] (H = shelf height tolerance, the largest H2 - H1) and dD in
// [-(D_H - D_M), D_H - D_M]. Gyro i then sees the part of delta perpendicular to its axis
// (gyro x: hypot(delta_y, delta_z)). The width W lies along the x axis, the length L along y.
//
// The datasheet axis-to-frame figure Psi_IMU bounds the tilt of each gyro axis against the
// package (non-orthogonality included), in an unknown direction. The datasheet axis-to-axis
// figure adds nothing to the installed misalignment; it is reported because it is the floor
// left after an alignment that removes only a rigid rotation (E35-E38, Wahba).
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "imualign/io/budget_json.hpp"
#include "imualign/io/json.hpp"

namespace imualign::design {

// Mechanical and datasheet inputs, SI (m, rad). All lengths must be positive, the shelf
// narrower than the package, the screw no larger than the hole.
struct MountGeometry {
  double package_width_m = 0.0;           // W, along x (E2)
  double package_length_m = 0.0;          // L, along y (E3)
  double shelf_width_m = 0.0;             // W1, contact pad size across W
  double shelf_length_m = 0.0;            // L1, contact pad size along L
  double shelf_height_tolerance_m = 0.0;  // largest height difference H2 - H1 between shelves (>= 0)
  double hole_diameter_m = 0.0;           // D_H (E4)
  double screw_diameter_m = 0.0;          // D_M
  double hole_spacing_x_m = 0.0;          // a: distance between hole centres along x
  double hole_spacing_y_m = 0.0;          // b: along y; R_S = hypot(a, b) / 2
  double imu_axis_to_frame_rad = 0.0;     // datasheet axis-to-frame (axis-to-package) Psi_IMU (>= 0)
  double imu_axis_to_axis_rad = 0.0;      // datasheet axis-to-axis (non-orthogonality) (>= 0)
};

// Throws std::invalid_argument naming the quantity, in mm and deg, and what is expected.
void validate(const MountGeometry& g);

enum class ToleranceDistribution { kUniform, kNormal };
const char* distribution_name(ToleranceDistribution d);            // "uniform", "normal"
ToleranceDistribution parse_distribution(const std::string& name);  // throws std::invalid_argument

// Most Monte Carlo draws a budget takes (input files and --samples): 1e9 draws already
// take minutes; beyond that a value is a slip.
inline constexpr double kMaxBudgetSamples = 1e9;

struct MountBudgetOptions {
  // Monte Carlo draws of every tolerance: uniform over [-tol, tol], or normal with
  // sigma = tol / normal_sigmas_per_tolerance (tolerance = 3 sigma by default). The IMU tilt
  // is drawn in a random direction: uniform over the disc of radius Psi_IMU, or normal per
  // component.
  ToleranceDistribution distribution = ToleranceDistribution::kUniform;
  double normal_sigmas_per_tolerance = 3.0;
  std::size_t samples = 100000;  // 100 to kMaxBudgetSamples
  std::uint64_t seed = 1;
  std::vector<double> percentiles = {50.0, 90.0, 95.0, 99.0, 99.73};  // in (0, 100]
  int histogram_bins = 40;  // >= 1
};

// The article's figures (E1-E4).
struct ArticleFigures {
  double psi_x_rad = 0.0;            // (E2)
  double psi_y_rad = 0.0;            // (E3)
  double psi_z_rad = 0.0;            // (E4)
  double rotation_radius_m = 0.0;    // R_S
  double psi_sys_rad = 0.0;          // the largest of the three, as the article takes it
  double psi_total_rad = 0.0;        // (E1) hypot(Psi_IMU, Psi_SYS)
};

// Sample statistics of one misalignment angle over the Monte Carlo draws.
struct AngleDistribution {
  std::vector<double> percentile_rad;   // at MountBudgetOptions::percentiles
  double mean_rad = 0.0;
  double max_rad = 0.0;
  std::vector<std::size_t> histogram;   // counts per bin of MountBudget::histogram_bin_width_rad from 0
};

struct GyroMisalignment {
  double mount_worst_rad = 0.0;  // largest angle of R(delta) e_i over the corners of the tolerance box
  double worst_case_rad = 0.0;   // mount_worst + Psi_IMU (the two tilts can point the same way)
  double rss_rad = 0.0;          // hypot(mount_worst, Psi_IMU): (E1) applied per gyro
  AngleDistribution mount;       // Monte Carlo, mount only
  AngleDistribution total;       // Monte Carlo, mount and IMU
};

struct MountBudget {
  MountGeometry geometry;
  MountBudgetOptions options;
  ArticleFigures article;
  GyroMisalignment gyro[3];          // x, y, z
  AngleDistribution any_gyro_total;  // per draw, the largest of the three totals
  double histogram_bin_width_rad = 0.0;
  double imu_axis_to_axis_floor_rad = 0.0;  // = imu_axis_to_axis_rad, see the header comment
};

// The article's figures alone (no Monte Carlo).
ArticleFigures article_figures(const MountGeometry& g);

// The full budget. Throws std::invalid_argument on bad geometry or options.
MountBudget compute_mount_budget(const MountGeometry& g, const MountBudgetOptions& options = {});

// Input object with unit-named keys (package_width_mm, hole_spacing_x_mm,
// imu_axis_to_frame_deg, ..., distribution, samples, seed; see docs/design.md), as read from a
// JSON or TOML file. Unknown keys and unknown units are errors naming the file and key.
void mount_inputs_from_json(const io::Json& j, const std::string& file, MountGeometry& g, MountBudgetOptions& options);

// The result in the budget file's struct (io/budget_json.hpp, "imualign-budget"), written
// by io::budget_file_to_json, read back by io::read_budget_json (impact --budget, report --budget).
io::BudgetFile budget_file(const MountBudget& b);

}  // namespace imualign::design
