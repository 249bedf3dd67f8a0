#include <Eigen/Dense>
#include "imualign/design/impact.hpp"

#include <cmath>
#include <stdexcept>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"

namespace imualign::design {

void validate(const Maneuver& m) {
  const Eigen::Vector3d& v = m.motion();
  if (!v.allFinite()) throw std::invalid_argument("maneuver: every component must be a finite number");
  if (v.isZero(0.0)) {
    throw std::invalid_argument(
        "maneuver has no motion: give a nonzero rate or angle about at least one axis (e.g. --angle-deg 0,0,30)");
  }
}

Impact evaluate_impact(const Eigen::Matrix3d& M, const Maneuver& maneuver) {
  validate(maneuver);
  if (!M.allFinite()) throw std::invalid_argument("impact: the sensitivity matrix has non-finite entries");
  const Eigen::Vector3d& m = maneuver.motion();
  Impact r;
  r.reported = M * m;  // (E8-E10) rates, (E11-E13) fixed-axis angles
  r.error = r.reported - m;
  for (int i = 0; i < 3; ++i) {
    r.on_axis_error(i) = (M(i, i) - 1.0) * m(i);  // (E5-E7), with the scale factor
    for (int j = 0; j < 3; ++j) {
      if (j != i) r.cross_axis_error(i, j) = M(i, j) * m(j);
    }
    r.cross_axis_total(i) = r.cross_axis_error.row(i).sum();
  }
  return r;
}

Impact evaluate_impact_of_magnitudes(const Eigen::Vector3d& misalignment_rad, const Maneuver& maneuver) {
  validate(maneuver);
  if (!misalignment_rad.allFinite() || (misalignment_rad.array() < 0.0).any()) {
    throw std::invalid_argument("impact: misalignment angles must be finite and >= 0");
  }
  const Eigen::Vector3d& m = maneuver.motion();
  Impact r;
  r.worst_over_direction = true;
  for (int i = 0; i < 3; ++i) {
    const double psi = misalignment_rad(i);
    const double perp = std::hypot(m((i + 1) % 3), m((i + 2) % 3));
    // A tilted axis reads m_i cos Psi (docs/math.md E5): the on-axis part always shrinks the
    // reading, by m_i (1 - cos Psi) written cancellation-free. The worst tilt direction is
    // the one whose cross-axis part pushes the same way, sin Psi |m_perp| against the sign
    // of m_i (for m_i = 0 either sign is as bad; the positive one is reported).
    const double toward = m(i) > 0.0 ? -1.0 : 1.0;  // sign of the error in the worst direction
    r.on_axis_error(i) = -m(i) * 2.0 * std::pow(std::sin(psi / 2.0), 2);  // m_i (cos Psi - 1), (E5-E7)
    r.cross_axis_total(i) = toward * std::sin(psi) * perp;  // (E8-E10)
    r.error(i) = r.on_axis_error(i) + r.cross_axis_total(i);
    r.reported(i) = m(i) + r.error(i);  // one tilt direction that attains the worst |error|
  }
  return r;
}

Eigen::Vector3d misalignment_from_budget(const io::BudgetFile& budget, const std::string& file, const std::string& figure) {
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    const io::BudgetFileGyro& g = budget.gyros[i];
    if (figure == "worst_case") {
      out(i) = g.worst_case_rad;
    } else if (figure == "rss") {
      out(i) = g.rss_rad;
    } else {
      std::size_t k = 0;
      while (k < budget.percentiles.size() && io::percentile_key(budget.percentiles[k]) != figure) ++k;
      if (k == budget.percentiles.size()) {
        std::string known = "worst_case, rss";
        for (double level : budget.percentiles) known += ", " + io::percentile_key(level);
        throw InputError(file, 0, 0, "budget figure '" + figure + "' is not in the file; it holds " + known);
      }
      out(i) = g.monte_carlo_total.percentile_rad[k];
    }
  }
  return out;
}

io::ImpactFile impact_file(const Impact& r, const Maneuver& maneuver, const std::string& misalignment_source) {
  io::ImpactFile f;
  f.misalignment_source = misalignment_source;
  f.angle = maneuver.kind == ManeuverKind::kAngle;
  f.motion_global = maneuver.motion();
  f.worst_over_direction = r.worst_over_direction;
  f.reported = r.reported;
  f.error = r.error;
  f.on_axis_error = r.on_axis_error;
  f.cross_axis_error = r.cross_axis_error;
  f.cross_axis_total = r.cross_axis_total;
  if (f.angle) f.note = "angles integrate this way only while the rotation axis stays fixed (E11-E13)";
  return f;
}

}  // namespace imualign::design
