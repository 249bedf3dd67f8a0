// Speed of the Monte Carlo mount budget (issue 4): 1e6 draws of docs/math.md worked case 1.
// Usage: bench_budget [draws]   (default 1000000). Prints the time and the percentiles.
#include <chrono>
#include <cstdio>
#include <cstdlib>

#include "imualign/core/units.hpp"
#include "imualign/design/mount_budget.hpp"

int main(int argc, char** argv) {
  using namespace imualign;
  design::MountGeometry g;
  g.package_width_m = 44e-3;
  g.package_length_m = 47e-3;
  g.shelf_width_m = g.shelf_length_m = 6e-3;
  g.shelf_height_tolerance_m = 0.2e-3;
  g.hole_diameter_m = 2.85e-3;
  g.screw_diameter_m = 2e-3;
  g.hole_spacing_x_m = 39.6e-3;
  g.hole_spacing_y_m = 42.6e-3;
  g.imu_axis_to_frame_rad = units::deg_to_rad(1.0);
  design::MountBudgetOptions o;
  o.samples = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1000000;
  for (design::ToleranceDistribution d : {design::ToleranceDistribution::kUniform, design::ToleranceDistribution::kNormal}) {
    o.distribution = d;
    const auto t0 = std::chrono::steady_clock::now();
    const design::MountBudget b = design::compute_mount_budget(g, o);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("budget %-7s %zu draws: %.3f s (%.0f ns/draw, percentiles and histograms included)\n",
                design::distribution_name(d), o.samples, s, 1e9 * s / static_cast<double>(o.samples));
    std::printf("  any-gyro total misalignment, deg:");
    for (std::size_t k = 0; k < o.percentiles.size(); ++k) {
      std::printf(" p%g %.4f", o.percentiles[k], units::rad_to_deg(b.any_gyro_total.percentile_rad[k]));
    }
    std::printf("\n");
  }
  return 0;
}
