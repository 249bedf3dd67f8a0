// Uses the installed library: a known misalignment is composed, decomposed and corrected,
// and the version header agrees with the package version CMake found.
#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "imualign/core/decomposition.hpp"
#include "imualign/core/sensor_model.hpp"
#include "imualign/core/units.hpp"
#include "imualign/version.hpp"

int main() {
  using namespace imualign;
  if (std::strcmp(kVersion, IMUALIGN_EXPECTED_VERSION) != 0) {
    std::fprintf(stderr, "version.hpp says %s, the package %s\n", kVersion, IMUALIGN_EXPECTED_VERSION);
    return 1;
  }
  const Eigen::Vector3d scale(1.01, 0.99, 1.002);
  const Eigen::Vector3d axis_to_axis_rad(0.002, -0.001, 0.003);
  const Eigen::Matrix3d R = rotation_from_vector(Eigen::Vector3d(0.01, -0.02, 0.03));
  TriadModel model;
  model.M = compose(scale, axis_to_axis_rad, R);
  model.b_rad_s = Eigen::Vector3d(0.001, -0.002, 0.0005);
  const MisalignmentDecomposition d = decompose(model.M);
  const Correction c = make_correction(model);
  const Eigen::Vector3d omega(0.3, -1.0, 2.0);
  const double err = (c.correct(model.measure(omega)) - omega).norm();
  const double scale_err = (d.scale - scale).norm();
  std::printf("imualign %s: correction error %.3g rad/s, scale error %.3g\n", kVersion, err, scale_err);
  return err < 1e-12 && scale_err < 1e-12 ? 0 : 1;
}
