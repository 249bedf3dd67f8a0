#include "imualign/calib/segmentation.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "imualign/core/errors.hpp"
#include "imualign/core/scale_check.hpp"
#include "imualign/core/units.hpp"
#include "imualign/sim/table_motion.hpp"

namespace imualign::calib {
namespace {

std::string dps(const Eigen::Vector3d& v_rad_s) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  s << "(" << units::rad_s_to_dps(v_rad_s(0)) << ", " << units::rad_s_to_dps(v_rad_s(1)) << ", "
    << units::rad_s_to_dps(v_rad_s(2)) << ") dps";
  return s.str();
}

std::string step_name(const sim::RateTableSchedule& s, int k) {
  return "step " + std::to_string(k + 1) + " ('" + s.steps[static_cast<std::size_t>(k)].label + "')";
}

Eigen::Vector3d commanded(const sim::ScheduleStep& st) { return st.rate_rad_s * st.axis_global; }

bool reads(const Eigen::Vector3d& mean, const Eigen::Vector3d& expected, const SegmentationOptions& o) {
  return (mean - expected).norm() <= o.match_absolute_rad_s + o.match_relative * expected.norm();
}

// Robust per-sample noise level: median absolute first difference / (0.6745 sqrt 2), max over axes.
double sample_noise(const io::GyroLog& log) {
  double worst = 0.0;
  std::vector<double> d(log.rate_sensor_rad_s.size() - 1);
  for (int ch = 0; ch < 3; ++ch) {
    for (std::size_t k = 0; k + 1 < log.rate_sensor_rad_s.size(); ++k) {
      d[k] = std::fabs(log.rate_sensor_rad_s[k + 1](ch) - log.rate_sensor_rad_s[k](ch));
    }
    std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
    worst = std::max(worst, d[d.size() / 2] / (0.6745 * std::sqrt(2.0)));
  }
  return worst;
}

struct Plateau {
  std::size_t begin = 0;  // sample indices [begin, end)
  std::size_t end = 0;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
};

std::vector<Plateau> find_plateaus(const io::GyroLog& log, const sim::RateTableSchedule& schedule,
                                   const SegmentationOptions& o) {
  const std::size_t n = log.rate_sensor_rad_s.size();
  const double dt = log.sample_interval_s;
  const auto w = static_cast<std::size_t>(std::max(3.0, std::round(o.smoothing_s / dt)));
  if (n < 4 * w) return {};
  std::vector<Eigen::Vector3d> cum(n + 1, Eigen::Vector3d::Zero());
  for (std::size_t k = 0; k < n; ++k) cum[k + 1] = cum[k] + log.rate_sensor_rad_s[k];
  double max_rate = 0.0;
  for (const auto& st : schedule.steps) max_rate = std::max(max_rate, std::fabs(st.rate_rad_s));
  // Two adjacent w-sample means differ by noise * sqrt(2 / w) when the rate is constant;
  // allow 6 sigma, and never less than 0.2 % of the largest scheduled rate.
  const double threshold = std::max(6.0 * sample_noise(log) * std::sqrt(2.0 / static_cast<double>(w)),
                                    std::max(2e-3 * max_rate, 1e-9));
  std::vector<Plateau> out;
  std::size_t run_begin = 0;
  bool in_run = false;
  const auto close_run = [&](std::size_t run_end) {
    // Steady points k in [run_begin, run_end) have both windows [k-w, k) and [k, k+w)
    // nearly equal, so the constant stretch is about [run_begin - w, run_end - 1 + w); the
    // windows hide the first few samples of a ramp, so half a window is kept as a guard.
    Plateau p;
    p.begin = run_begin - w / 2;
    p.end = run_end - 1 + w / 2;
    p.mean = (cum[p.end] - cum[p.begin]) / static_cast<double>(p.end - p.begin);
    out.push_back(p);
  };
  for (std::size_t k = w; k + w <= n; ++k) {
    const Eigen::Vector3d before = (cum[k] - cum[k - w]) / static_cast<double>(w);
    const Eigen::Vector3d after = (cum[k + w] - cum[k]) / static_cast<double>(w);
    const bool steady = (after - before).norm() < threshold;
    if (steady && !in_run) {
      run_begin = k;
      in_run = true;
    } else if (!steady && in_run) {
      close_run(k);
      in_run = false;
    }
  }
  if (in_run) close_run(n - w + 1);
  return out;
}

}  // namespace

SegmentationResult segment_log(const io::GyroLog& log, const sim::RateTableSchedule& schedule,
                               const SegmentationOptions& o) {
  sim::validate(schedule);
  if (o.earth_rate && !schedule.earth.enabled) {
    throw std::invalid_argument(
        "Earth-rate compensation needs the table's site: add \"site\": {\"latitude_deg\": ...} to the schedule");
  }
  if (log.rate_sensor_rad_s.size() < 2) throw InputError(log.path, 0, 0, "the log has too few samples");
  const std::vector<sim::DwellWindow> windows = sim::dwell_windows(schedule);
  const double dt = log.sample_interval_s;
  SegmentationResult res;
  std::vector<Segment>& segs = res.segments;

  if (o.mode == SegmentationMode::kScheduleTimes) {
    res.time_offset_s = std::isnan(o.time_offset_s) ? log.t_s.front() : o.time_offset_s;
    for (const sim::DwellWindow& win : windows) {
      const double a = win.t_begin_s + res.time_offset_s;
      const double b = win.t_end_s + res.time_offset_s;
      const auto first = static_cast<std::size_t>(std::lower_bound(log.t_s.begin(), log.t_s.end(), a) - log.t_s.begin());
      const auto last = static_cast<std::size_t>(std::upper_bound(log.t_s.begin(), log.t_s.end(), b) - log.t_s.begin());
      if (b > log.t_s.back() + 0.5 * dt || a < log.t_s.front() - 0.5 * dt || last <= first + 1) {
        std::ostringstream msg;
        msg << "the schedule does not match the log: " << step_name(schedule, win.step) << " needs t_s in [" << a
            << ", " << b << "] s but the log covers [" << log.t_s.front() << ", " << log.t_s.back()
            << "] s (schedule length " << sim::duration_s(schedule) << " s); check the schedule, or --time-offset-s";
        throw InputError(log.path, 0, 0, msg.str());
      }
      Segment s;
      s.step = win.step;
      s.label = schedule.steps[static_cast<std::size_t>(win.step)].label;
      s.first = first;
      s.count = last - first;
      segs.push_back(s);
    }
  } else {
    const std::vector<Plateau> plateaus = find_plateaus(log, schedule, o);
    std::size_t k = 0;
    std::vector<double> offsets;
    for (const Plateau& p : plateaus) {
      const double t0 = log.t_s[p.begin], t1 = log.t_s[p.end - 1];
      const double length = t1 - t0;
      if (k < schedule.steps.size()) {
        const sim::ScheduleStep& st = schedule.steps[k];
        if (reads(p.mean, commanded(st), o) && length >= o.min_plateau_fraction * st.dwell_s) {
          // Use the last dwell_s of the plateau (the settle time comes first).
          const auto want = static_cast<std::size_t>(std::llround(st.dwell_s / dt));
          Segment s;
          s.step = static_cast<int>(k);
          s.label = st.label;
          s.count = std::min(want, p.end - p.begin);
          s.first = p.end - s.count;
          segs.push_back(s);
          offsets.push_back(log.t_s[p.end - 1] - windows[k].t_end_s);
          ++k;
          continue;
        }
      }
      if (p.mean.norm() <= o.match_absolute_rad_s) continue;  // rest between steps
      if (length < 0.5 * o.smoothing_s + 2 * dt) continue;     // too short to be a step (a turnaround)
      std::ostringstream msg;
      msg << "automatic segmentation: the constant-rate stretch at t_s = [" << t0 << ", " << t1 << "] s reads "
          << dps(p.mean);
      if (k > 0 && reads(p.mean, commanded(schedule.steps[k - 1]), o)) {
        msg << ", the same as " << step_name(schedule, static_cast<int>(k - 1))
            << " found just before it: the match is ambiguous (a dwell interrupted?)";
      } else if (k < schedule.steps.size()) {
        msg << ", which is neither rest nor the next " << step_name(schedule, static_cast<int>(k)) << " (about "
            << dps(commanded(schedule.steps[k])) << " for " << schedule.steps[k].dwell_s << " s)";
      } else {
        msg << " after all " << schedule.steps.size() << " steps were found: the log has more steps than the schedule";
      }
      msg << ". Use the schedule that was run, or --segments schedule with --time-offset-s";
      throw InputError(log.path, log.line[p.begin], 0, msg.str());
    }
    if (k < schedule.steps.size()) {
      std::ostringstream msg;
      msg << "automatic segmentation: " << step_name(schedule, static_cast<int>(k)) << " (about "
          << dps(commanded(schedule.steps[k])) << " for " << schedule.steps[k].dwell_s
          << " s) was not found in the log after " << (segs.empty() ? std::string("its start") : "t_s = " + std::to_string(log.t_s[segs.back().first + segs.back().count - 1]) + " s")
          << "; " << plateaus.size() << " constant-rate stretches were found in all. Check that the schedule is the one run";
      throw InputError(log.path, 0, 0, msg.str());
    }
    std::sort(offsets.begin(), offsets.end());
    res.time_offset_s = offsets[offsets.size() / 2];
    std::ostringstream note;
    note << "automatic segmentation: " << segs.size() << " steps matched among " << plateaus.size()
         << " constant-rate stretches; schedule t = 0 at log t_s = " << res.time_offset_s << " s";
    res.notes.push_back(note.str());
  }

  // Means (glitch samples left out), schedule check, saturation check, outlier count check.
  for (Segment& s : segs) {
    s.t_begin_s = log.t_s[s.first];
    s.t_end_s = log.t_s[s.first + s.count - 1];
  }
  res.outliers = reject_segment_outliers(log, segs, o.outliers);
  double range = std::isnan(o.range_rad_s) ? log.layout.range_rad_s : o.range_rad_s;
  for (Segment& s : segs) {
    const Eigen::Vector3d expected = commanded(schedule.steps[static_cast<std::size_t>(s.step)]);
    if (!reads(s.mean_measured_rad_s, expected, o)) {
      std::ostringstream msg;
      msg << "the schedule does not match the log: " << step_name(schedule, s.step) << " expects about "
          << dps(expected) << " over t_s = [" << s.t_begin_s << ", " << s.t_end_s << "] s, the log reads "
          << dps(s.mean_measured_rad_s) << ". ";
      const double ratio = expected.norm() > 0 ? s.mean_measured_rad_s.norm() / expected.norm() : 1.0;
      const std::string slip = likely_unit_slip(SensorKind::kGyro, ratio);
      if (ratio > 2.0 || (ratio < 0.5 && slip.rfind("the log looks like", 0) == 0)) {  // not a log at rest
        msg.precision(4);
        msg << "The log reads " << ratio << " times the schedule's rate: " << slip
            << ". Otherwise c";
      } else {
        msg << "C";
      }
      msg << "heck the schedule's order and axes, the time offset, or try --segments auto";
      throw InputError(log.path, log.line[s.first], 0, msg.str());
    }
    if (std::isfinite(range)) {
      for (std::size_t k = s.first; k < s.first + s.count; ++k) {
        const Eigen::Vector3d& g = log.rate_sensor_rad_s[k];
        for (int ch = 0; ch < 3; ++ch) {
          if (std::fabs(g(ch)) >= range * (1.0 - 1e-9)) {
            std::ostringstream msg;
            msg << "saturated sample inside " << step_name(schedule, s.step) << ": column '"
                << log.layout.columns[log.layout.gyro_columns[static_cast<std::size_t>(ch)]] << "' reads "
                << units::rad_s_to_dps(g(ch)) << " dps, at the full-scale range of " << units::rad_s_to_dps(range)
                << " dps. Lower the table rate below the range, or use a sensor with a larger range";
            throw InputError(log.path, log.line[k], 0, msg.str());
          }
        }
      }
    }
    if (static_cast<double>(s.outliers) > o.outliers.max_fraction * static_cast<double>(s.count)) {
      std::ostringstream msg;
      msg << s.outliers << " of the " << s.count << " samples inside " << step_name(schedule, s.step)
          << " lie beyond " << o.outliers.threshold_sigma << " sigma of the noise from their neighbours (more than "
          << 100.0 * o.outliers.max_fraction
          << " %): the window is disturbed (spikes, a bad connection, interference), not a few glitches. Re-record it";
      throw InputError(log.path, log.line[s.first], 0, msg.str());
    }
  }
  // Reference rates: the step's commanded rate, plus the Earth rate seen by the platform
  // (its attitude follows the schedule) averaged over the same samples as the gyro output.
  sim::RateTableSchedule ref = schedule;
  ref.earth.enabled = o.earth_rate;
  sim::TableMotion motion(ref);
  std::vector<std::size_t> order(segs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return segs[a].first < segs[b].first; });
  for (std::size_t i : order) {
    Segment& s = segs[i];
    Eigen::Vector3d earth = Eigen::Vector3d::Zero();
    if (o.earth_rate) {
      for (std::size_t k = s.first; k < s.first + s.count; ++k) {
        const double t = std::max(0.0, log.t_s[k] - res.time_offset_s);
        earth += motion.omega_global_rad_s(t) - motion.commanded_rad_s(t);
      }
      earth /= static_cast<double>(s.count);
    }
    s.omega_global_rad_s = commanded(schedule.steps[static_cast<std::size_t>(s.step)]) + earth;
  }
  return res;
}

}  // namespace imualign::calib
