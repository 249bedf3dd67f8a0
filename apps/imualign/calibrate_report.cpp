#include "calibrate_report.hpp"

#include <cmath>
#include <cstdio>

#include "imualign/core/decomposition.hpp"
#include "imualign/core/units.hpp"
#include "imualign/io/json.hpp"
#include "imualign/io/model_json.hpp"

namespace imualign::cli {

using units::kDegPerRad;

void print_matrix(const char* name, const Eigen::Matrix3d& m, const Eigen::Matrix3d* sigma, double scale,
                  const char* unit) {
  std::printf("%s%s\n", name, unit);
  for (int r = 0; r < 3; ++r) {
    std::printf("  ");
    for (int c = 0; c < 3; ++c) {
      if (sigma != nullptr) {
        std::printf(" %14.9f +/- %-11.3g", m(r, c) * scale, (*sigma)(r, c) * scale);
      } else {
        std::printf(" %14.9f", m(r, c) * scale);
      }
    }
    std::printf("\n");
  }
}

void print_vector(const char* name, const Eigen::Vector3d& v, const Eigen::Vector3d& sigma, double scale,
                  const char* labels) {
  std::printf("  %-24s", name);
  for (int i = 0; i < 3; ++i) std::printf(" %c %12.6f +/- %-10.3g", labels[i], v(i) * scale, sigma(i) * scale);
  std::printf("\n");
}

void print_estimate(const TriadEstimate& e) {
  const bool gyro = e.kind == SensorKind::kGyro;
  print_matrix(gyro ? "M, sensitivity (G = M omega + b), +/- 1 sigma" : "M, sensitivity (a = M f + b), +/- 1 sigma", e.M,
               &e.sigma_M, 1.0, "");
  print_matrix(gyro ? "A = M^-1, correction (omega = A (G - b)), +/- 1 sigma" : "A = M^-1, correction (f = A (a - b)), +/- 1 sigma",
               e.A, &e.sigma_A, 1.0, "");
  const auto& d = e.decomposition;
  const auto& sd = e.sigma_decomposition;
  std::printf("Bias and decomposition (+/- 1 sigma)\n");
  print_vector(gyro ? "bias, deg/s" : "bias, m/s^2", e.bias_si, e.sigma_bias_si, gyro ? kDegPerRad : 1.0, "xyz");
  print_vector("scale error, ppm", d.scale - Eigen::Vector3d::Ones(), sd.scale, 1e6, "xyz");
  print_vector("axis-to-frame, deg", d.axis_to_frame_rad, sd.axis_to_frame_rad, kDegPerRad, "xyz");
  std::printf("  %-24s", "axis-to-axis - 90, deg");
  const char* pairs[3] = {"xy", "xz", "yz"};
  for (int i = 0; i < 3; ++i)
    std::printf(" %s %11.6f +/- %-10.3g", pairs[i], d.axis_to_axis_rad(i) * kDegPerRad, sd.axis_to_axis_rad(i) * kDegPerRad);
  std::printf("\n");
  print_vector("rotation vector, deg", d.rotation_vector_rad, sd.rotation_vector_rad, kDegPerRad, "xyz");
}

void print_truth_comparison(const std::string& truth_path, const TriadEstimate& r) {
  const TriadModel truth = io::read_model_file(truth_path);
  const MisalignmentDecomposition td = decompose(truth.M);
  std::printf("\nEstimate vs truth (%s)\n", truth_path.c_str());
  std::printf("  %-22s %14s %14s %12s %12s %8s\n", "quantity", "truth", "estimate", "error", "1 sigma", "err/sig");
  const auto row = [](const std::string& name, double tv, double ev, double sig) {
    std::printf("  %-22s %14.8f %14.8f %12.3e %12.3e %8.2f\n", name.c_str(), tv, ev, ev - tv, sig,
                sig > 0 ? (ev - tv) / sig : 0.0);
  };
  const char* ax = "xyz";
  for (int i = 0; i < 3; ++i) {
    row(std::string("axis-to-frame ") + ax[i] + ", deg", td.axis_to_frame_rad(i) * kDegPerRad,
        r.decomposition.axis_to_frame_rad(i) * kDegPerRad, r.sigma_decomposition.axis_to_frame_rad(i) * kDegPerRad);
  }
  const char* pairs[3] = {"xy", "xz", "yz"};
  for (int i = 0; i < 3; ++i) {
    row(std::string("axis-to-axis ") + pairs[i] + ", deg", td.axis_to_axis_rad(i) * kDegPerRad,
        r.decomposition.axis_to_axis_rad(i) * kDegPerRad, r.sigma_decomposition.axis_to_axis_rad(i) * kDegPerRad);
  }
  for (int i = 0; i < 3; ++i) {
    row(std::string("scale error ") + ax[i] + ", ppm", (td.scale(i) - 1) * 1e6, (r.decomposition.scale(i) - 1) * 1e6,
        r.sigma_decomposition.scale(i) * 1e6);
  }
  for (int i = 0; i < 3; ++i) {
    row(std::string("bias ") + ax[i] + ", deg/s", truth.b_rad_s(i) * kDegPerRad, r.bias_si(i) * kDegPerRad,
        r.sigma_bias_si(i) * kDegPerRad);
  }
  double worst = 0;
  for (int i = 0; i < 3; ++i)
    worst = std::max(worst, std::fabs(r.decomposition.axis_to_frame_rad(i) - td.axis_to_frame_rad(i)) * kDegPerRad);
  std::printf("  largest axis-to-frame error: %.2e deg; max |M - M_true| = %.2e\n", worst,
              (r.M - truth.M).cwiseAbs().maxCoeff());
}

}  // namespace imualign::cli
