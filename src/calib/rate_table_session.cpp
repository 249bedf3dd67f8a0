#include "imualign/calib/rate_table_session.hpp"

namespace imualign::calib {

RateTableSession calibrate_rate_table_log(const io::GyroLog& log, const sim::RateTableSchedule& schedule,
                                          const RateTableSessionOptions& options) {
  RateTableSession s;
  s.segmentation = segment_log(log, schedule, options.segmentation);
  s.noise = options.noise ? *options.noise
                          : fit_segment_noise(log.rate_sensor_rad_s, s.segmentation.segments, log.sample_interval_s);
  assign_segment_noise(s.noise, log.sample_interval_s, s.segmentation.segments);
  s.result = calibrate_rate_table(s.segmentation.segments, options.calibration);
  for (const auto& n : s.segmentation.notes) s.result.estimate.notes.push_back(n);
  s.result.estimate.notes.push_back(options.segmentation.earth_rate
                               ? "Earth rate at the schedule's site is part of the reference rates"
                               : "Earth rate is not compensated (it is up to 15.04 deg/h of error in the reference)");
  return s;
}

}  // namespace imualign::calib
