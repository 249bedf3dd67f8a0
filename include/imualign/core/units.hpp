#pragma once
// Unit conversions used at the edges (files, CLI, JSON). The library works in SI:
// rad, rad/s, s, Hz. Every constant names its units.
#include <numbers>

namespace imualign::units {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kRadPerDeg = kPi / 180.0;
inline constexpr double kDegPerRad = 180.0 / kPi;
inline constexpr double kSecondsPerHour = 3600.0;
// WGS-84 Earth rotation rate (15.041 deg/h), docs/math.md E45.
inline constexpr double kEarthRate_rad_s = 7.2921150e-5;

constexpr double deg_to_rad(double deg) { return deg * kRadPerDeg; }
constexpr double rad_to_deg(double rad) { return rad * kDegPerRad; }
constexpr double dps_to_rad_s(double dps) { return dps * kRadPerDeg; }
constexpr double rad_s_to_dps(double rad_s) { return rad_s * kDegPerRad; }
constexpr double deg_h_to_rad_s(double deg_h) { return deg_h * kRadPerDeg / kSecondsPerHour; }
constexpr double rad_s_to_deg_h(double rad_s) { return rad_s * kDegPerRad * kSecondsPerHour; }
// Angle random walk: deg/sqrt(h) <-> rad/sqrt(s) (= (rad/s)/sqrt(Hz)). sqrt(3600 s/h) = 60.
constexpr double deg_rthr_to_rad_rts(double v) { return v * kRadPerDeg / 60.0; }
constexpr double rad_rts_to_deg_rthr(double v) { return v * kDegPerRad * 60.0; }
// Rate random walk: deg/h/sqrt(h) <-> rad/s/sqrt(s) (= (rad/s^2)/sqrt(Hz)).
constexpr double deg_h_rthr_to_rad_s_rts(double v) { return v * kRadPerDeg / (kSecondsPerHour * 60.0); }
constexpr double rad_s_rts_to_deg_h_rthr(double v) { return v * kDegPerRad * kSecondsPerHour * 60.0; }

// Accelerometers (noise module): standard gravity, and velocity random walk
// m/s/sqrt(h) <-> m/s/sqrt(s) (= (m/s^2)/sqrt(Hz)).
inline constexpr double kStandardGravity_m_s2 = 9.80665;
constexpr double g_to_m_s2(double g) { return g * kStandardGravity_m_s2; }
constexpr double m_s2_to_mg(double a) { return a / kStandardGravity_m_s2 * 1e3; }
constexpr double m_s_rthr_to_m_s_rts(double v) { return v / 60.0; }
constexpr double m_s_rts_to_m_s_rthr(double v) { return v * 60.0; }

}  // namespace imualign::units
