#include "imualign/calib/rate_table_session.hpp"

#include <cmath>
#include <sstream>

#include "imualign/core/errors.hpp"

namespace imualign::calib {

RateTableSession calibrate_rate_table_log(const io::GyroLog& log, const sim::RateTableSchedule& schedule,
                                          const RateTableSessionOptions& options) {
  RateTableSession s;
  sim::validate(schedule);
  if (log.rate_sensor_rad_s.size() < 2) throw InputError(log.path, 0, 0, "the log has too few samples");
  SegmentationOptions seg = options.segmentation;
  if (seg.mode == SegmentationMode::kScheduleTimes) {
    const double nominal = std::isnan(seg.time_offset_s) ? log.t_s.front() : seg.time_offset_s;
    s.alignment = align_schedule(log, schedule, nominal, options.alignment);
    seg.time_offset_s = nominal + (s.alignment.checked ? s.alignment.applied_offset_s : 0.0);
  }
  s.segmentation = segment_log(log, schedule, seg);
  s.outliers = s.segmentation.outliers;
  const std::vector<Eigen::Vector3d> cleaned = cleaned_rates(log, s.outliers);
  s.noise = options.noise ? *options.noise
                          : fit_segment_noise(cleaned, s.segmentation.segments, log.sample_interval_s, options.robust_noise);
  assign_segment_noise(s.noise, log.sample_interval_s, s.segmentation.segments);
  if (options.check_constancy) {
    s.constancy = check_window_constancy(log, cleaned, s.segmentation.segments, s.noise, options.alignment);
  }
  s.result = calibrate_rate_table(s.segmentation.segments, options.calibration);
  check_scale_plausible(s.result.estimate, "rate-table calibration", options.scale_check);
  if (s.alignment.checked) s.result.estimate.notes.push_back(s.alignment.summary);
  {
    std::ostringstream n;
    n << s.outliers.total << " outlier sample" << (s.outliers.total == 1 ? "" : "s") << " rejected (beyond "
      << s.outliers.threshold_sigma << " sigma of the segment's noise)";
    if (s.outliers.total > 0) {
      n << ":";
      for (const Segment& g : s.segmentation.segments) {
        if (g.outliers > 0) n << " step " << g.step + 1 << ": " << g.outliers << ";";
      }
    }
    s.result.estimate.notes.push_back(n.str());
  }
  for (const auto& n : s.segmentation.notes) s.result.estimate.notes.push_back(n);
  s.result.estimate.notes.push_back(options.segmentation.earth_rate
                               ? "Earth rate at the schedule's site is part of the reference rates"
                               : "Earth rate is not compensated (it is up to 15.04 deg/h of error in the reference)");
  return s;
}

}  // namespace imualign::calib
