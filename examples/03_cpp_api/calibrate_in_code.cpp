// The library from C++: simulate a rate-table session, calibrate it, correct one sample.
// Built with the project (build/bin/example_calibrate_in_code); no files are written.
#include <cmath>
#include <cstdio>

#include "imualign/calib/rate_table_session.hpp"
#include "imualign/core/decomposition.hpp"
#include "imualign/core/units.hpp"
#include "imualign/sim/gyro_simulator.hpp"

using namespace imualign;

int main() {
  // 1. The schedule: +/-x, +/-y, +/-z at 100 deg/s, 10 s each.
  sim::RateTableSchedule schedule;
  for (const char* axis : {"+x", "-x", "+y", "-y", "+z", "-z"}) {
    sim::ScheduleStep step;
    sim::parse_axis_name(axis, step.axis_global);
    step.rate_rad_s = units::dps_to_rad_s(100.0);
    step.dwell_s = 10.0;
    step.label = axis;
    schedule.steps.push_back(step);
  }
  // 2. A gyro with 0.5 deg of rigid misalignment about z and ADIS16485-class noise.
  sim::GyroSimOptions sim_options;
  sim_options.sample_rate_hz = 1000.0;
  sim_options.truth.M = rotation_from_vector(Eigen::Vector3d(0, 0, units::deg_to_rad(0.5)));
  sim_options.noise.arw_rad_rts = units::deg_rthr_to_rad_rts(0.3);
  sim_options.noise.bias_instability_rad_s = units::deg_h_to_rad_s(6.25);
  io::GyroLog log;
  sim::simulate_rate_table(schedule, sim_options, [&](const sim::GyroSample& s) {
    log.t_s.push_back(s.t_s);
    log.rate_sensor_rad_s.push_back(s.measured_rad_s);
    log.line.push_back(log.line.size() + 2);
  });
  log.sample_interval_s = 1.0 / sim_options.sample_rate_hz;

  // 3. Calibrate (least squares, segments from the schedule's times, noise from the log).
  const calib::RateTableSession session = calib::calibrate_rate_table_log(log, schedule);
  const calib::RateTableResult& r = session.result;
  std::printf("rotation about z: %.5f deg +/- %.5f (truth 0.5)\n",
              units::rad_to_deg(r.estimate.decomposition.rotation_vector_rad(2)),
              units::rad_to_deg(r.estimate.sigma_decomposition.rotation_vector_rad(2)));

  // 4. Correct a measurement: omega = A (G - b).
  const Correction correction = make_correction(r.estimate.model());
  const Eigen::Vector3d measured = sim_options.truth.measure(Eigen::Vector3d(0, units::dps_to_rad_s(30), 0));
  const Eigen::Vector3d corrected = correction.correct(measured);
  std::printf("30 deg/s about y reads (%.4f, %.4f, %.4f) deg/s, corrected (%.4f, %.4f, %.4f) deg/s\n",
              units::rad_s_to_dps(measured(0)), units::rad_s_to_dps(measured(1)), units::rad_s_to_dps(measured(2)),
              units::rad_s_to_dps(corrected(0)), units::rad_s_to_dps(corrected(1)), units::rad_s_to_dps(corrected(2)));
  return 0;
}
