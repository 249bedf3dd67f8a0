#pragma once
// Exact (not small-angle) decomposition of a sensitivity matrix M into the terms
// datasheets state, docs/math.md (E16-E18, E32-E34):
//
//   M = diag(scale) * U,        U: unit-norm rows u_i = sensitive axis i in the global frame
//   U = L * R_ortho_global,     L: lower triangular, unit rows, positive diagonal
//                               (non-orthogonality; the "ortho" frame has x along u_x and
//                               y in the plane of u_x, u_y), R_ortho_global: rigid rotation.
//
// axis_to_axis_rad holds angle(u_i, u_j) - 90 deg for the pairs (xy, xz, yz) (E32-E34);
// axis_to_frame_rad holds angle(u_i, e_i), the total tilt of each axis from its global axis;
// phi_rad holds the article's direction-cosine angles: diagonal Psi_i = acos(U_ii),
// off-diagonal phi_ij = asin(U_ij) (E8-E10, E16-E18).
#include <Eigen/Core>

namespace imualign {

struct MisalignmentDecomposition {
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();           // |row i of M|, dimensionless
  Eigen::Vector3d axis_to_axis_rad = Eigen::Vector3d::Zero();  // (xy, xz, yz): angle - 90 deg
  Eigen::Matrix3d R_ortho_global = Eigen::Matrix3d::Identity();
  Eigen::Vector3d rotation_vector_rad = Eigen::Vector3d::Zero();  // R_ortho_global as angle * axis
  Eigen::Vector3d axis_to_frame_rad = Eigen::Vector3d::Zero();    // angle(u_i, e_i)
  Eigen::Matrix3d phi_rad = Eigen::Matrix3d::Zero();              // Psi_i on the diagonal, phi_ij off it
};

// Throws GeometryError when M is singular or has det(M) <= 0 (a left-handed triad: check
// the axis signs of the log).
MisalignmentDecomposition decompose(const Eigen::Matrix3d& M);

// Inverse of decompose(): M from scale, axis-to-axis angles (xy, xz, yz) and the rotation.
Eigen::Matrix3d compose(const Eigen::Vector3d& scale, const Eigen::Vector3d& axis_to_axis_rad,
                        const Eigen::Matrix3d& R_ortho_global);

// M from the article's direction-cosine angles phi_ij (off-diagonal entries of phi_rad are
// used; cos Psi_i follows from the unit-norm condition, taken positive) and scale factors.
Eigen::Matrix3d compose_from_direction_angles(const Eigen::Vector3d& scale, const Eigen::Matrix3d& phi_rad);

// Rotation matrix from a rotation vector (angle * unit axis), and back.
Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& rotation_vector_rad);
Eigen::Vector3d vector_from_rotation(const Eigen::Matrix3d& R);

}  // namespace imualign
