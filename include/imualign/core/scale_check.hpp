#pragma once
// Plausibility of a calibrated scale factor (issue 12 item 5): a MEMS triad's scale is
// within a few percent of 1 once the log is in the unit its columns name, so a row norm
// of M (decomposition.scale) far from 1 means the log is in another unit than its label
// (deg/s read as rad/s: 180/pi; mdps read as deg/s: 1000; m/s^2 read as g: 9.80665) or
// is raw counts. Every calibration session calls check_scale_plausible() on its result.
#include <Eigen/Core>
#include <string>

#include "imualign/core/estimate.hpp"

namespace imualign {

struct ScaleCheckOptions {
  double min_scale = 0.5;  // accepted range of every row norm of M (dimensionless)
  double max_scale = 2.0;
  bool allow_unusual = false;  // genuine raw-count calibration: accept any scale (adds a note)
};

// The unit slip that a ratio (measured per actual) within 10 % of 180/pi, 1000, 9.80665 ...
// points to ("the log looks like deg/s labelled rad/s (ratio 180/pi = 57.3)"), else "raw
// counts or a wrong scale in the log (...)". Also used where a log is checked against
// what it should read (the schedule's rates).
// [low, high]: the accepted band of ratio / slip (a one-sided statistic widens it).
std::string likely_unit_slip(SensorKind kind, double ratio, double low = 0.9, double high = 1.1);

// Empty when every scale is inside [min_scale, max_scale]; otherwise the refusal message,
// naming the likely unit slip from the typical (geometric-mean) scale: for a gyro 180/pi
// (deg/s labelled rad/s), pi/180 (the reverse), 1000 or 1e-3 (mdps or mrad/s); for an
// accelerometer 9.80665 (m/s^2 labelled g), 1/9.80665 (the reverse), 1000 or 1e-3 (mg
// labelled g, or the reverse), 1000/9.80665 (mg labelled m/s^2); otherwise raw counts or
// a wrong scale. A ratio within 10 % of one of these names it.
std::string unusual_scale_message(SensorKind kind, const Eigen::Vector3d& scale, const ScaleCheckOptions& options = {});

// Throws GeometryError with unusual_scale_message() (the CLI exits 1), unless
// options.allow_unusual, which adds the message to e.notes instead. `what` names the
// calibration ("rate-table calibration", "field calibration (gyro)").
void check_scale_plausible(TriadEstimate& e, const std::string& what, const ScaleCheckOptions& options = {});

}  // namespace imualign
