// Mount tolerance budget (docs/math.md section 1): worked case 1, the rotation-vector model against
// closed forms, Monte Carlo reproducibility and stability, bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "temp_dir.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/design/input_file.hpp"
#include "imualign/design/mount_budget.hpp"

namespace imualign::design {
namespace {

using units::deg_to_rad;
using units::rad_to_deg;

// Worked case 1 (docs/math.md section 1): ADIS16485-class module, 2 mm screws in 2.85 mm holes,
// 6 mm x 6 mm shelves, 0.2 mm height tolerance, W = 44 mm, holes 39.6 mm x 42.6 mm,
// axis-to-frame 1 deg. L = 47 mm (the module's length; the case does not use it).
MountGeometry worked_case_1() {
  MountGeometry g;
  g.package_width_m = 44e-3;
  g.package_length_m = 47e-3;
  g.shelf_width_m = 6e-3;
  g.shelf_length_m = 6e-3;
  g.shelf_height_tolerance_m = 0.2e-3;
  g.hole_diameter_m = 2.85e-3;
  g.screw_diameter_m = 2e-3;
  g.hole_spacing_x_m = 39.6e-3;
  g.hole_spacing_y_m = 42.6e-3;
  g.imu_axis_to_frame_rad = deg_to_rad(1.0);
  g.imu_axis_to_axis_rad = deg_to_rad(0.05);
  return g;
}

TEST(MountBudget, WorkedCase1ReproducesTheSpecFigures) {
  const ArticleFigures a = article_figures(worked_case_1());
  // Printed values within their printed rounding.
  EXPECT_NEAR(rad_to_deg(a.psi_x_rad), 0.3, 0.05);                 // "~0.3 deg"
  EXPECT_NEAR(a.rotation_radius_m * 1e3, 29.08, 0.005);            // R_S = 29.08 mm
  EXPECT_NEAR(rad_to_deg(a.psi_z_rad), 0.837, 0.0005);             // Psi_Z = 0.837 deg
  EXPECT_DOUBLE_EQ(a.psi_sys_rad, a.psi_z_rad);                    // Psi_SYS = max = Psi_Z
  EXPECT_NEAR(rad_to_deg(a.psi_total_rad), 1.30, 0.005);           // Psi_T = 1.30 deg
  // Our exact values (closed forms of E2-E4, E1).
  EXPECT_NEAR(rad_to_deg(a.psi_x_rad), rad_to_deg(std::atan(0.2 / 38.0)), 1e-12);
  EXPECT_NEAR(rad_to_deg(a.psi_y_rad), rad_to_deg(std::atan(0.2 / 41.0)), 1e-12);
  const double rs_mm = std::hypot(39.6, 42.6) / 2.0;
  EXPECT_NEAR(rad_to_deg(a.psi_z_rad), rad_to_deg(std::atan(0.85 / (2.0 * rs_mm))), 1e-12);
  EXPECT_NEAR(rad_to_deg(a.psi_total_rad), std::hypot(1.0, rad_to_deg(std::atan(0.85 / (2.0 * rs_mm)))), 1e-12);
}

TEST(MountBudget, WorstCaseAndRssFollowTheRotationVectorModel) {
  const MountGeometry g = worked_case_1();
  MountBudgetOptions o;
  o.samples = 20000;
  const MountBudget b = compute_mount_budget(g, o);
  const ArticleFigures& a = b.article;
  // Small-angle model: gyro x sees hypot(delta_y, delta_z) = hypot(Psi_X, Psi_Z), etc. The
  // exact rotation differs at second order (angles ~0.015 rad): relative 1e-3.
  const double expected[3] = {std::hypot(a.psi_x_rad, a.psi_z_rad), std::hypot(a.psi_y_rad, a.psi_z_rad),
                              std::hypot(a.psi_x_rad, a.psi_y_rad)};
  const double psi_imu = g.imu_axis_to_frame_rad;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(b.gyro[i].mount_worst_rad, expected[i], 1e-3 * expected[i]) << "gyro " << i;
    EXPECT_DOUBLE_EQ(b.gyro[i].worst_case_rad, b.gyro[i].mount_worst_rad + psi_imu);
    EXPECT_DOUBLE_EQ(b.gyro[i].rss_rad, std::hypot(b.gyro[i].mount_worst_rad, psi_imu));
    // Uniform draws stay inside the worst case (the tilts compose exactly, so allow 1e-4 relative).
    EXPECT_LE(b.gyro[i].mount.max_rad, b.gyro[i].mount_worst_rad * (1 + 1e-9));
    EXPECT_LE(b.gyro[i].total.max_rad, b.gyro[i].worst_case_rad * (1 + 1e-4));
    // and reach close to it: with 20000 draws the largest mount tilt is within 10 % of the corner.
    EXPECT_GT(b.gyro[i].mount.max_rad, 0.9 * b.gyro[i].mount_worst_rad);
  }
}

// With no height tolerance, gyro x's mount tilt is |delta_z| = |atan(dD / 2 R_S)| with dD
// uniform in [-c, c] (or normal with sigma c / 3): its median has a closed form.
TEST(MountBudget, MonteCarloMedianMatchesClosedFormForOneTolerance) {
  MountGeometry g = worked_case_1();
  g.shelf_height_tolerance_m = 0.0;
  g.imu_axis_to_frame_rad = 0.0;
  const double c = g.hole_diameter_m - g.screw_diameter_m;
  const double two_rs = std::hypot(g.hole_spacing_x_m, g.hole_spacing_y_m);
  MountBudgetOptions o;  // percentiles[0] = 50
  const MountBudget u = compute_mount_budget(g, o);
  EXPECT_NEAR(u.gyro[0].mount.percentile_rad[0], std::atan(0.5 * c / two_rs), 0.01 * std::atan(0.5 * c / two_rs));
  o.distribution = ToleranceDistribution::kNormal;
  const MountBudget n = compute_mount_budget(g, o);
  const double half_normal_median = 0.6744897501960817;  // Phi^-1(0.75)
  const double expected = std::atan(half_normal_median * c / 3.0 / two_rs);
  EXPECT_NEAR(n.gyro[0].mount.percentile_rad[0], expected, 0.01 * expected);
  // gyro z does not see delta_z at all.
  EXPECT_NEAR(n.gyro[2].mount.max_rad, 0.0, 1e-15);
}

TEST(MountBudget, MonteCarloIsReproducibleAndStableBetweenSeedsAtTheDefaultCount) {
  const MountGeometry g = worked_case_1();
  for (ToleranceDistribution d : {ToleranceDistribution::kUniform, ToleranceDistribution::kNormal}) {
    MountBudgetOptions o;
    o.distribution = d;
    const MountBudget a = compute_mount_budget(g, o);
    const MountBudget again = compute_mount_budget(g, o);
    o.seed = 2;
    const MountBudget b = compute_mount_budget(g, o);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(a.gyro[i].total.percentile_rad, again.gyro[i].total.percentile_rad);
      for (std::size_t p = 0; p < o.percentiles.size(); ++p) {
        const double pa = a.gyro[i].total.percentile_rad[p], pb = b.gyro[i].total.percentile_rad[p];
        EXPECT_LT(std::fabs(pa - pb), 0.02 * pa) << distribution_name(d) << " gyro " << i << " p" << o.percentiles[p];
        const double ma = a.gyro[i].mount.percentile_rad[p], mb = b.gyro[i].mount.percentile_rad[p];
        EXPECT_LT(std::fabs(ma - mb), 0.02 * ma) << distribution_name(d) << " mount gyro " << i;
      }
    }
  }
}

TEST(MountBudget, HistogramCountsEveryDraw) {
  MountBudgetOptions o;
  o.samples = 5000;
  o.histogram_bins = 17;
  const MountBudget b = compute_mount_budget(worked_case_1(), o);
  for (const AngleDistribution* d : {&b.gyro[0].total, &b.gyro[2].mount, &b.any_gyro_total}) {
    ASSERT_EQ(d->histogram.size(), 17u);
    std::size_t sum = 0;
    for (std::size_t c : d->histogram) sum += c;
    EXPECT_EQ(sum, o.samples);
  }
  EXPECT_GT(b.any_gyro_total.histogram.back(), 0u);  // the range ends at the largest draw
  const io::Json j = io::budget_file_to_json(budget_file(b));
  EXPECT_EQ(j["any_gyro_total"]["histogram_counts"].size(), 17u);
  EXPECT_NEAR(j["article"]["psi_z_deg"].get<double>(), 0.837, 0.0005);
}

TEST(MountBudget, BadGeometryIsRefusedWithTheQuantityNamed) {
  const auto expect_error = [](MountGeometry g, const std::string& fragment) {
    try {
      (void)article_figures(g);
      ADD_FAILURE() << "no error for " << fragment;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  MountGeometry g = worked_case_1();
  g.package_width_m = -44e-3;
  expect_error(g, "package width W must be positive (got -44 mm)");
  g = worked_case_1();
  g.hole_spacing_y_m = 0.0;
  expect_error(g, "hole spacing along y must be positive");
  g = worked_case_1();
  g.screw_diameter_m = 3e-3;
  expect_error(g, "screw diameter D_M (3 mm) is larger than the hole diameter D_H (2.85 mm)");
  g = worked_case_1();
  g.shelf_width_m = 44e-3;
  expect_error(g, "smaller than the package width");
  g = worked_case_1();
  g.shelf_height_tolerance_m = -1e-3;
  expect_error(g, "shelf height tolerance must be >= 0");
  MountBudgetOptions o;
  o.samples = 10;
  EXPECT_THROW(compute_mount_budget(worked_case_1(), o), std::invalid_argument);
  EXPECT_THROW(parse_distribution("triangular"), std::invalid_argument);
}

TEST(MountBudget, ReadsJsonAndTomlWithUnitNamedKeys) {
  const test::TempDir dir;
  const std::string toml = dir.write("budget_case1.toml",
                                      "package_width_mm = 44\npackage_length_mm = 47\nshelf_width_mm = 6\n"
                                      "shelf_height_tolerance_mm = 0.2\nhole_diameter_mm = 2.85\nscrew_diameter_mm = 2.0\n"
                                      "hole_spacing_x_mm = 39.6\nhole_spacing_y_mm = 42.6\nimu_axis_to_frame_deg = 1\n"
                                      "distribution = \"normal\"\nseed = 5\n");
  MountGeometry g;
  MountBudgetOptions o;
  mount_inputs_from_json(read_json_or_toml_file(toml), toml, g, o);
  EXPECT_DOUBLE_EQ(g.shelf_length_m, 6e-3);  // defaults to the shelf width
  EXPECT_EQ(o.distribution, ToleranceDistribution::kNormal);
  EXPECT_EQ(o.seed, 5u);
  EXPECT_NEAR(rad_to_deg(article_figures(g).psi_total_rad), 1.30, 0.005);

  const std::string json = dir.write("budget_bad_unit.json", "{\"package_width_in\": 1.7}");
  try {
    mount_inputs_from_json(read_json_or_toml_file(json), json, g, o);
    ADD_FAILURE() << "unknown unit accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown unit 'in' for package_width: use package_width_mm"), std::string::npos)
        << e.what();
    EXPECT_EQ(e.file(), json);
  }
  const std::string bad_toml = dir.write("budget_bad.toml", "package_width_mm = = 4\n");
  try {
    (void)read_json_or_toml_file(bad_toml);
    ADD_FAILURE() << "bad TOML accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.line(), 1u);
  }
}

}  // namespace
}  // namespace imualign::design
