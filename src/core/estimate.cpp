#include "imualign/core/estimate.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "imualign/core/errors.hpp"
#include "imualign/version.hpp"


namespace imualign {

const char* sensor_kind_name(SensorKind kind) {
  return kind == SensorKind::kGyro ? "gyro" : "accelerometer";
}

SensorKind parse_sensor_kind(const std::string& name) {
  if (name == "gyro") return SensorKind::kGyro;
  if (name == "accelerometer") return SensorKind::kAccelerometer;
  throw std::invalid_argument("unknown sensor kind '" + name + "': expected 'gyro' or 'accelerometer'");
}

const char* si_unit(SensorKind kind) { return kind == SensorKind::kGyro ? "rad/s" : "m/s^2"; }

const char* tool_version() { return kVersion; }

void propagate_uncertainty(const Eigen::Matrix3d& M, const Eigen::Matrix<double, 12, 12>& covariance,
                           Eigen::Matrix3d& sigma_A, DecompositionSigma& sd) {
  // Derived quantities as one vector: A (9), scale, axis-to-axis, rotation vector,
  // axis-to-frame (3 each), phi (9) = 30 values.
  const auto derived = [](const Eigen::Matrix3d& m) {
    Eigen::Matrix<double, 30, 1> out;
    const Eigen::Matrix3d A = m.inverse();
    const MisalignmentDecomposition d = decompose(m);
    for (int i = 0; i < 9; ++i) out(i) = A(i / 3, i % 3);
    out.segment<3>(9) = d.scale;
    out.segment<3>(12) = d.axis_to_axis_rad;
    out.segment<3>(15) = d.rotation_vector_rad;
    out.segment<3>(18) = d.axis_to_frame_rad;
    for (int i = 0; i < 9; ++i) out(21 + i) = d.phi_rad(i / 3, i % 3);
    return out;
  };
  Eigen::Matrix<double, 30, 9> J;
  for (int p = 0; p < 9; ++p) {
    const double h = 1e-7 * std::max(1.0, std::fabs(M(p / 3, p % 3)));
    Eigen::Matrix3d mp = M, mm = M;
    mp(p / 3, p % 3) += h;
    mm(p / 3, p % 3) -= h;
    J.col(p) = (derived(mp) - derived(mm)) / (2.0 * h);
  }
  const Eigen::Matrix<double, 9, 9> covM = covariance.topLeftCorner<9, 9>();
  const Eigen::Matrix<double, 30, 1> sd_all = (J * covM * J.transpose()).diagonal().cwiseMax(0.0).cwiseSqrt();
  for (int i = 0; i < 9; ++i) sigma_A(i / 3, i % 3) = sd_all(i);
  sd.scale = sd_all.segment<3>(9);
  sd.axis_to_axis_rad = sd_all.segment<3>(12);
  sd.rotation_vector_rad = sd_all.segment<3>(15);
  sd.axis_to_frame_rad = sd_all.segment<3>(18);
  for (int i = 0; i < 9; ++i) sd.phi_rad(i / 3, i % 3) = sd_all(21 + i);
}

void complete_estimate(TriadEstimate& e) {
  if (!e.M.allFinite() || std::fabs(e.M.determinant()) < 1e-300) {
    throw GeometryError(std::string(sensor_kind_name(e.kind)) + " estimate: M is singular or not finite");
  }
  e.A = e.M.inverse();
  for (int p = 0; p < 9; ++p) e.sigma_M(p / 3, p % 3) = std::sqrt(std::max(0.0, e.covariance(p, p)));
  for (int i = 0; i < 3; ++i) e.sigma_bias_si(i) = std::sqrt(std::max(0.0, e.covariance(9 + i, 9 + i)));
  if (!(e.M.determinant() > 0)) {
    // A mirrored (left-handed) M has no decomposition into scale, axis angles and a
    // rotation: leave it at its defaults and say so (apply refuses it unless forced).
    e.decomposition = MisalignmentDecomposition{};
    e.sigma_decomposition = DecompositionSigma{};
    e.sigma_A.setZero();
    const std::string note = "det(M) <= 0 (mirrored axes): no decomposition";
    if (e.notes.empty() || e.notes.back() != note) e.notes.push_back(note);
    return;
  }
  e.decomposition = decompose(e.M);
  propagate_uncertainty(e.M, e.covariance, e.sigma_A, e.sigma_decomposition);
}

}  // namespace imualign
