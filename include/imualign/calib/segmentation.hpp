#pragma once
// Cutting a rate-table log into segments, one per schedule step (issue 2):
//  - kScheduleTimes: the dwell windows of the schedule, shifted by time_offset_s (the log
//    time at which the schedule starts; default: the log's first time stamp).
//  - kAuto: constant-rate plateaus are found in the log (two adjacent moving averages that
//    agree within the noise) and matched, in order, to the schedule's steps by their rate
//    vector; rest plateaus between steps are skipped. Anything that matches neither the
//    next step nor rest, a step found twice or not at all, is an InputError: the match is
//    never guessed.
// Both check that each window reads roughly the commanded rate (a schedule that does not
// match the log is an error), and that no sample inside a window is saturated.
// Reference rates are the commanded rates, plus the Earth rate when earth_rate is set
// (needs the schedule's site), averaged over the window's samples.
#include <limits>
#include <string>
#include <vector>

#include "imualign/calib/segment.hpp"
#include "imualign/calib/segment_outliers.hpp"
#include "imualign/io/gyro_log.hpp"
#include "imualign/sim/schedule.hpp"

namespace imualign::calib {

enum class SegmentationMode { kScheduleTimes, kAuto };

struct SegmentationOptions {
  SegmentationMode mode = SegmentationMode::kScheduleTimes;
  double time_offset_s = std::numeric_limits<double>::quiet_NaN();  // NaN: first time stamp of the log
  bool earth_rate = false;  // add Earth rate at the schedule's site to the reference rates
  // A window "reads" a step when |mean - commanded| <= match_absolute + match_relative * |commanded|.
  double match_relative = 0.1;
  double match_absolute_rad_s = 0.017453292519943295;  // 1 deg/s: bias plus misalignment at low rates
  // Full-scale range for the saturation check; NaN: from the log's metadata (range_dps=).
  double range_rad_s = std::numeric_limits<double>::quiet_NaN();
  // Auto mode: moving-average length, and the shortest plateau accepted as a step
  // (fraction of its dwell).
  double smoothing_s = 0.2;
  double min_plateau_fraction = 0.9;
  // Glitch samples inside the windows are left out of the means (segment_outliers.hpp),
  // before the windows are checked against the schedule.
  OutlierOptions outliers;
};

struct SegmentationResult {
  std::vector<Segment> segments;  // one per schedule step, in schedule order
  double time_offset_s = 0.0;     // log time of schedule t = 0 (estimated in auto mode)
  std::vector<std::string> notes;
  OutlierReport outliers;         // samples left out of the segment means
};

SegmentationResult segment_log(const io::GyroLog& log, const sim::RateTableSchedule& schedule,
                               const SegmentationOptions& options = {});

}  // namespace imualign::calib
