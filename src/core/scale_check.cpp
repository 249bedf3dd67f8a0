#include "imualign/core/scale_check.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"

namespace imualign {
namespace {

struct Slip {
  double ratio;
  const char* says;
};

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

}  // namespace

std::string likely_unit_slip(SensorKind kind, double ratio, double low, double high) {
  const double d = units::kDegPerRad;
  const double g = units::kStandardGravity_m_s2;
  const std::vector<Slip> gyro = {
      {d, "the log looks like deg/s labelled rad/s (ratio 180/pi = 57.3)"},
      {1.0 / d, "the log looks like rad/s labelled deg/s (ratio pi/180 = 0.01745)"},
      {1e3, "the log looks like mdps (or mrad/s) labelled deg/s (or rad/s) (ratio 1000)"},
      {1e-3, "the log looks like deg/s (or rad/s) labelled mdps (or mrad/s) (ratio 0.001)"},
      {d * 1e3, "the log looks like mdps labelled rad/s (ratio 57296)"},
  };
  const std::vector<Slip> accel = {
      {g, "the log looks like m/s^2 labelled g (ratio 9.80665)"},
      {1.0 / g, "the log looks like g labelled m/s^2 (ratio 1/9.80665 = 0.102)"},
      {1e3, "the log looks like mg labelled g (ratio 1000)"},
      {1e-3, "the log looks like g labelled mg (ratio 0.001)"},
      {1e3 / g, "the log looks like mg labelled m/s^2 (ratio 1000/9.80665 = 102)"},
  };
  for (const Slip& s : kind == SensorKind::kGyro ? gyro : accel) {
    if (ratio / s.ratio >= low && ratio / s.ratio <= high) return s.says;
  }
  return "raw counts or a wrong scale in the log (no unit slip gives this ratio)";
}

std::string unusual_scale_message(SensorKind kind, const Eigen::Vector3d& scale, const ScaleCheckOptions& o) {
  bool inside = true;
  double log_sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double s = scale(i);
    if (!(s >= o.min_scale && s <= o.max_scale)) inside = false;
    log_sum += std::log(std::abs(s));
  }
  if (inside) return {};
  const std::string likely = likely_unit_slip(kind, std::exp(log_sum / 3.0));
  std::ostringstream m;
  m << sensor_kind_name(kind) << " scale factors " << fmt(scale(0)) << ", " << fmt(scale(1)) << ", " << fmt(scale(2))
    << " are outside [" << fmt(o.min_scale) << ", " << fmt(o.max_scale) << "]: " << likely
    << "; fix the log's unit, or give --allow-unusual-scale for a raw-count calibration";
  return m.str();
}

void check_scale_plausible(TriadEstimate& e, const std::string& what, const ScaleCheckOptions& o) {
  const std::string msg = unusual_scale_message(e.kind, e.decomposition.scale, o);
  if (msg.empty()) return;
  if (o.allow_unusual) {
    e.notes.push_back(what + ": " + msg.substr(0, msg.find("; fix")) + " (accepted: --allow-unusual-scale)");
    return;
  }
  throw GeometryError(what + ": " + msg);
}

}  // namespace imualign
