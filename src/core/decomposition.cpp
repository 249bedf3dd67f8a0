#include <Eigen/Dense>
#include "imualign/core/decomposition.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <numbers>

#include "imualign/core/errors.hpp"

namespace imualign {
namespace {

// Angle between two unit vectors, accurate near 0 and pi (atan2 of |cross| and dot).
double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& rotation_vector_rad) {
  const double angle = rotation_vector_rad.norm();
  if (angle == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, rotation_vector_rad / angle).toRotationMatrix();
}

Eigen::Vector3d vector_from_rotation(const Eigen::Matrix3d& R) {
  // Through the unit quaternion with atan2, so small angles keep full precision.
  Eigen::Quaterniond q(R);
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double vn = q.vec().norm();
  if (vn == 0.0) return Eigen::Vector3d::Zero();
  return (2.0 * std::atan2(vn, q.w()) / vn) * q.vec();
}

MisalignmentDecomposition decompose(const Eigen::Matrix3d& M) {
  if (!M.allFinite()) throw GeometryError("cannot decompose M: it has non-finite entries");
  MisalignmentDecomposition d;
  Eigen::Matrix3d U;
  for (int i = 0; i < 3; ++i) {
    d.scale(i) = M.row(i).norm();
    if (!(d.scale(i) > 0.0)) throw GeometryError("cannot decompose M: row " + std::to_string(i) + " is zero");
    U.row(i) = M.row(i) / d.scale(i);
  }
  // Gram-Schmidt on the rows gives U = L * Q with Q right-handed (E32-E34 exact form).
  const Eigen::Vector3d ux = U.row(0).transpose();
  const Eigen::Vector3d uy = U.row(1).transpose();
  const Eigen::Vector3d uz = U.row(2).transpose();
  Eigen::Vector3d q2 = uy - uy.dot(ux) * ux;
  if (!(q2.norm() > 1e-12)) throw GeometryError("cannot decompose M: gyro x and y axes are parallel");
  q2.normalize();
  const Eigen::Vector3d q3 = ux.cross(q2);
  if (!(uz.dot(q3) > 1e-12)) {
    throw GeometryError(
        "cannot decompose M: the gyro axes are coplanar or left-handed (det M <= 0); check the axis "
        "signs and order of the log columns");
  }
  d.R_ortho_global.row(0) = ux.transpose();
  d.R_ortho_global.row(1) = q2.transpose();
  d.R_ortho_global.row(2) = q3.transpose();
  d.rotation_vector_rad = vector_from_rotation(d.R_ortho_global);

  const double half_pi = std::numbers::pi / 2.0;
  d.axis_to_axis_rad(0) = angle_between(ux, uy) - half_pi;
  d.axis_to_axis_rad(1) = angle_between(ux, uz) - half_pi;
  d.axis_to_axis_rad(2) = angle_between(uy, uz) - half_pi;
  for (int i = 0; i < 3; ++i) {
    d.axis_to_frame_rad(i) = angle_between(U.row(i).transpose(), Eigen::Vector3d::Unit(i));
    for (int j = 0; j < 3; ++j) {
      // (E16-E18): diagonal cos Psi_i, off-diagonal sin phi_ij.
      d.phi_rad(i, j) = (i == j) ? d.axis_to_frame_rad(i) : std::asin(std::clamp(U(i, j), -1.0, 1.0));
    }
  }
  return d;
}

Eigen::Matrix3d compose(const Eigen::Vector3d& scale, const Eigen::Vector3d& axis_to_axis_rad,
                        const Eigen::Matrix3d& R_ortho_global) {
  const double half_pi = std::numbers::pi / 2.0;
  const double c_xy = std::cos(half_pi + axis_to_axis_rad(0));
  const double s_xy = std::sin(half_pi + axis_to_axis_rad(0));
  const double c_xz = std::cos(half_pi + axis_to_axis_rad(1));
  const double c_yz = std::cos(half_pi + axis_to_axis_rad(2));
  // Rows of L in the ortho frame: x = (1,0,0), y = (c_xy, s_xy, 0), z from its dot products.
  const double z1 = c_xz;
  const double z2 = (c_yz - z1 * c_xy) / s_xy;
  const double z3sq = 1.0 - z1 * z1 - z2 * z2;
  if (!(z3sq > 0.0)) throw GeometryError("axis-to-axis angles do not describe three independent axes");
  Eigen::Matrix3d L;
  L << 1.0, 0.0, 0.0, c_xy, s_xy, 0.0, z1, z2, std::sqrt(z3sq);
  return scale.asDiagonal() * L * R_ortho_global;
}

Eigen::Matrix3d compose_from_direction_angles(const Eigen::Vector3d& scale, const Eigen::Matrix3d& phi_rad) {
  Eigen::Matrix3d U;
  for (int i = 0; i < 3; ++i) {
    double off = 0.0;
    for (int j = 0; j < 3; ++j) {
      if (i == j) continue;
      U(i, j) = std::sin(phi_rad(i, j));
      off += U(i, j) * U(i, j);
    }
    if (!(off <= 1.0)) throw GeometryError("direction-cosine angles of row " + std::to_string(i) + " exceed a unit vector");
    U(i, i) = std::sqrt(1.0 - off);  // cos^2 Psi + sin^2 phi + sin^2 phi = 1 (docs/math.md E8-E10)
  }
  return scale.asDiagonal() * U;
}

}  // namespace imualign
