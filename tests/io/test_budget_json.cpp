// The budget result file (io/budget_json.hpp, "imualign-budget" v1): a computed budget
// (the article's worked case 1, a seeded Monte Carlo) written, dumped to text, parsed and
// read back gives the same values (SI); the consumers' figures (impact --budget) come from
// it; the reader refuses a wrong format, version 99, unknown keys, mismatched percentiles.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/design/impact.hpp"
#include "imualign/design/mount_budget.hpp"
#include "imualign/io/budget_json.hpp"

using namespace imualign;
using ::testing::HasSubstr;

namespace {

void expect_close(double a, double b) { EXPECT_NEAR(a, b, 4e-16 * std::max(std::abs(a), std::abs(b))) << a << " vs " << b; }

io::BudgetFile sample() {
  design::MountGeometry g;
  g.package_width_m = 44e-3;
  g.package_length_m = 47e-3;
  g.shelf_width_m = 6e-3;
  g.shelf_length_m = 6e-3;
  g.shelf_height_tolerance_m = 0.2e-3;
  g.hole_diameter_m = 2.85e-3;
  g.screw_diameter_m = 2e-3;
  g.hole_spacing_x_m = 39.6e-3;
  g.hole_spacing_y_m = 42.6e-3;
  g.imu_axis_to_frame_rad = units::deg_to_rad(1.0);
  g.imu_axis_to_axis_rad = units::deg_to_rad(0.05);
  design::MountBudgetOptions o;
  o.samples = 2000;
  o.seed = 3;
  o.histogram_bins = 9;
  return design::budget_file(design::compute_mount_budget(g, o));
}

void expect_same_distribution(const io::BudgetFileDistribution& a, const io::BudgetFileDistribution& b) {
  ASSERT_EQ(a.percentile_rad.size(), b.percentile_rad.size());
  for (std::size_t i = 0; i < a.percentile_rad.size(); ++i) expect_close(a.percentile_rad[i], b.percentile_rad[i]);
  expect_close(a.mean_rad, b.mean_rad);
  expect_close(a.max_rad, b.max_rad);
  EXPECT_EQ(a.histogram_counts, b.histogram_counts);
}

io::BudgetFile round_trip(const io::BudgetFile& b) {
  return io::budget_file_from_json(io::parse_json(io::dump(io::budget_file_to_json(b)), "budget.json"), "budget.json");
}

std::string error_of(const io::Json& j) {
  try {
    (void)io::budget_file_from_json(j, "budget.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(BudgetJson, RoundTripGivesTheSameValues) {
  const io::BudgetFile a = sample();
  const io::BudgetFile b = round_trip(a);
  for (auto [x, y] : {std::pair{a.package_width_m, b.package_width_m}, {a.package_length_m, b.package_length_m},
                      {a.shelf_width_m, b.shelf_width_m}, {a.shelf_length_m, b.shelf_length_m},
                      {a.shelf_height_tolerance_m, b.shelf_height_tolerance_m}, {a.hole_diameter_m, b.hole_diameter_m},
                      {a.screw_diameter_m, b.screw_diameter_m}, {a.hole_spacing_x_m, b.hole_spacing_x_m},
                      {a.hole_spacing_y_m, b.hole_spacing_y_m}, {a.imu_axis_to_frame_rad, b.imu_axis_to_frame_rad},
                      {a.imu_axis_to_axis_rad, b.imu_axis_to_axis_rad}, {a.psi_x_rad, b.psi_x_rad}, {a.psi_y_rad, b.psi_y_rad},
                      {a.psi_z_rad, b.psi_z_rad}, {a.rotation_radius_m, b.rotation_radius_m}, {a.psi_sys_rad, b.psi_sys_rad},
                      {a.psi_total_rad, b.psi_total_rad}, {a.histogram_bin_width_rad, b.histogram_bin_width_rad},
                      {a.imu_axis_to_axis_floor_rad, b.imu_axis_to_axis_floor_rad}}) {
    expect_close(x, y);
  }
  for (int i = 0; i < 3; ++i) {
    expect_close(a.gyros[i].mount_worst_rad, b.gyros[i].mount_worst_rad);
    expect_close(a.gyros[i].worst_case_rad, b.gyros[i].worst_case_rad);
    expect_close(a.gyros[i].rss_rad, b.gyros[i].rss_rad);
    expect_same_distribution(a.gyros[i].monte_carlo_mount, b.gyros[i].monte_carlo_mount);
    expect_same_distribution(a.gyros[i].monte_carlo_total, b.gyros[i].monte_carlo_total);
  }
  expect_same_distribution(a.any_gyro_total, b.any_gyro_total);
  EXPECT_EQ(a.distribution, b.distribution);
  EXPECT_EQ(a.normal_sigmas_per_tolerance, b.normal_sigmas_per_tolerance);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.histogram_bins, b.histogram_bins);
  EXPECT_EQ(a.percentiles, b.percentiles);
  EXPECT_EQ(a.notes, b.notes);
  // The worked case's Psi_Z (docs/math.md worked case 1: 0.837 deg) survives in deg.
  EXPECT_NEAR(units::rad_to_deg(b.psi_z_rad), 0.837, 0.0005);
  // impact --budget's figures are the file's: p99.73 of each gyro's total, and rss.
  const Eigen::Vector3d p = design::misalignment_from_budget(b, "budget.json", "p99.73");
  const Eigen::Vector3d r = design::misalignment_from_budget(b, "budget.json", "rss");
  for (int i = 0; i < 3; ++i) {
    expect_close(p(i), a.gyros[i].monte_carlo_total.percentile_rad.back());
    expect_close(r(i), a.gyros[i].rss_rad);
  }
  EXPECT_THROW((void)design::misalignment_from_budget(b, "budget.json", "p42"), InputError);
}

TEST(BudgetJson, RefusesWrongFormatVersionUnknownKeysAndMismatchedPercentiles) {
  const io::Json good = io::budget_file_to_json(sample());
  EXPECT_EQ(error_of(good), "no error");
  io::Json j = good;
  j["format"] = "imualign-allan";
  EXPECT_THAT(error_of(j), HasSubstr("format: expected \"imualign-budget\", found \"imualign-allan\""));
  j = good;
  j["version"] = 99;
  EXPECT_THAT(error_of(j), HasSubstr("version: this build reads versions 1 to 1 of imualign-budget"));
  j = good;
  j["psi_total_deg"] = 1.3;  // belongs in "article"
  EXPECT_THAT(error_of(j), HasSubstr("budget.json: psi_total_deg: unknown key; the top level takes format"));
  j = good;
  j["gyros"]["y"]["rss_rad"] = 0.01;
  EXPECT_THAT(error_of(j), HasSubstr("gyros.y.rss_rad: unknown key"));
  j = good;
  j["inputs"].erase("hole_diameter_mm");
  EXPECT_THAT(error_of(j), HasSubstr("inputs.hole_diameter_mm: missing"));
  j = good;
  j["gyros"]["z"]["monte_carlo_total"]["percentiles_deg"].erase("p90");
  EXPECT_THAT(error_of(j), HasSubstr("gyros.z.monte_carlo_total.percentiles_deg: expected the same percentiles"));
  j = good;
  j["any_gyro_total"]["histogram_counts"][2] = -1;
  EXPECT_THAT(error_of(j), HasSubstr("any_gyro_total.histogram_counts: expected whole counts >= 0, found -1 at [2]"));
  j = good;
  j["monte_carlo"]["seed"] = 1.5;
  EXPECT_THAT(error_of(j), HasSubstr("monte_carlo.seed: expected a whole number >= 0"));
}
