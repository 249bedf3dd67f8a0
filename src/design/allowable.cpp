#include <Eigen/Dense>
#include "imualign/design/allowable.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace imualign::design {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Combined case of one row (allowable.hpp): largest phi in [0, 45 deg] with
// A (1 - sqrt(1 - 2 sin^2 phi)) + C sin phi <= e; the left side increases with phi.
double largest_common_angle_within(double A, double C, double e) {
  const auto error_at = [&](double phi) {
    const double s = std::sin(phi);
    const double s2x2 = 2.0 * s * s;
    return A * s2x2 / (1.0 + std::sqrt(1.0 - s2x2)) + C * s;  // 1 - sqrt(1 - x) = x / (1 + sqrt(1 - x))
  };
  double lo = 0.0, hi = std::acos(-1.0) / 4.0;
  if (error_at(hi) <= e) return kInf;
  for (int k = 0; k < 200 && hi - lo > 1e-16; ++k) {
    const double mid = 0.5 * (lo + hi);
    (error_at(mid) <= e ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

double largest_angle_within(double A, double B, double e) {
  if (A + B <= e) return kInf;  // even 90 deg stays within the limit
  // A (1 - cos phi) + B sin phi = e  <=>  R sin(phi - beta) = e - A, R = hypot(A, B), beta = atan2(A, B).
  const double R = std::hypot(A, B);
  double phi = std::atan2(A, B) + std::asin(std::fmin(1.0, std::fmax(-1.0, (e - A) / R)));
  for (int k = 0; k < 3; ++k) {  // Newton on f = 2 A sin^2(phi/2) + B sin phi - e
    const double f = 2.0 * A * std::pow(std::sin(phi / 2.0), 2) + B * std::sin(phi) - e;
    const double df = A * std::sin(phi) + B * std::cos(phi);
    if (!(df > 0.0)) break;
    phi -= f / df;
  }
  return phi;
}

Allowable allowable_misalignment(const Maneuver& maneuver, const Eigen::Vector3d& error_limit) {
  validate(maneuver);
  for (int i = 0; i < 3; ++i) {
    if (!(error_limit(i) > 0.0)) throw std::invalid_argument("allowable: every error limit must be > 0 (inf: no limit)");
  }
  const Eigen::Vector3d a = maneuver.motion().cwiseAbs();
  Allowable r;
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const double e = error_limit(i);
    r.cross_axis_rad(i, j) = largest_angle_within(a(i), a(j), e);        // (E8-E13), phi_ij alone
    r.cross_axis_rad(i, k) = largest_angle_within(a(i), a(k), e);
    r.on_axis_rad(i) = largest_angle_within(a(i), 0.0, e);               // (E5-E7): acos(1 - e / |m_i|)
    r.any_direction_rad(i) = largest_angle_within(a(i), std::hypot(a(j), a(k)), e);
    r.combined_rad(i) = largest_common_angle_within(a(i), a(j) + a(k), e);
  }
  r.combined_all_rad = r.combined_rad.minCoeff();
  return r;
}

io::AllowableFile allowable_file(const Allowable& a, const Maneuver& maneuver, const Eigen::Vector3d& error_limit) {
  io::AllowableFile f;
  f.angle = maneuver.kind == ManeuverKind::kAngle;
  f.motion_global = maneuver.motion();
  f.error_limit = error_limit;
  f.cross_axis_rad = a.cross_axis_rad;
  f.on_axis_rad = a.on_axis_rad;
  f.any_direction_rad = a.any_direction_rad;
  f.combined_rad = a.combined_rad;
  f.combined_all_rad = a.combined_all_rad;
  f.notes = {"null: the term cannot reach the limit at any angle",
             "each single term assumes all other terms are zero; combined: all act at once, worst signs"};
  return f;
}

}  // namespace imualign::design
