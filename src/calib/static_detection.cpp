#include "imualign/calib/static_detection.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"

namespace imualign::calib {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

std::size_t window_samples(const io::ImuLog& log, double window_s) {
  const auto n = static_cast<std::size_t>(std::llround(window_s / log.sample_interval_s));
  return std::max<std::size_t>(11, n | 1u);  // odd, at least 11 (imu_tk's lower bound)
}

}  // namespace

std::vector<double> accel_variance_norm(const io::ImuLog& log, std::size_t w) {
  const std::size_t n = log.accel_m_s2.size();
  std::vector<double> out(n, std::nan(""));
  if (w % 2 == 0) ++w;
  if (w >= n) return out;
  const std::size_t h = w / 2;
  // Running sums about a shift (the first sample) to keep the variance accurate.
  const Eigen::Vector3d shift = log.accel_m_s2[0];
  Eigen::Vector3d s1 = Eigen::Vector3d::Zero(), s2 = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < w; ++i) {
    const Eigen::Vector3d d = log.accel_m_s2[i] - shift;
    s1 += d;
    s2 += d.cwiseAbs2();
  }
  const double nw = static_cast<double>(w);
  for (std::size_t c = h;; ++c) {
    const Eigen::Vector3d var = ((s2 - s1.cwiseAbs2() / nw) / (nw - 1.0)).cwiseMax(0.0);  // sample variance (imu_tk)
    out[c] = var.norm();
    if (c + h + 1 >= n) break;
    const Eigen::Vector3d add = log.accel_m_s2[c + h + 1] - shift;
    const Eigen::Vector3d drop = log.accel_m_s2[c - h] - shift;
    s1 += add - drop;
    s2 += add.cwiseAbs2() - drop.cwiseAbs2();
  }
  return out;
}

StaticInterval summarize_interval(const io::ImuLog& log, std::size_t first, std::size_t count, std::string label) {
  if (count < 2 || first + count > log.t_s.size()) {
    throw std::invalid_argument("summarize_interval: interval outside the log or shorter than 2 samples");
  }
  StaticInterval s;
  s.first = first;
  s.count = count;
  s.t_begin_s = log.t_s[first];
  s.t_end_s = log.t_s[first + count - 1];
  s.label = std::move(label);
  const double n = static_cast<double>(count);
  for (std::size_t i = first; i < first + count; ++i) {
    s.mean_accel_m_s2 += log.accel_m_s2[i] / n;
    s.mean_gyro_rad_s += log.gyro_rad_s[i] / n;
  }
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = first; i < first + count; ++i) {
    const Eigen::Vector3d da = log.accel_m_s2[i] - s.mean_accel_m_s2;
    const Eigen::Vector3d dg = log.gyro_rad_s[i] - s.mean_gyro_rad_s;
    cov += da * da.transpose();
    s.gyro_var_rad2_s2 += dg.cwiseAbs2();
  }
  cov /= (n - 1.0);
  s.gyro_var_rad2_s2 /= (n - 1.0);
  s.accel_var_m2_s4 = cov.diagonal();
  s.accel_cov_of_mean_m2_s4 = cov / n;  // white-noise assumption for the mean
  return s;
}

StaticDetection detect_static_intervals(const io::ImuLog& log, const StaticDetectionOptions& o) {
  if (!(o.window_s > 0) || !(o.min_static_s > 0)) throw std::invalid_argument("static detection: window_s and min_static_s must be positive");
  StaticDetection d;
  const std::size_t w = window_samples(log, o.window_s);
  const std::vector<double> v = accel_variance_norm(log, w);
  const std::size_t n = v.size();
  if (w >= n) {
    throw InputError(log.path, log.line.empty() ? 0 : log.line.back(), 0,
                     "the log is shorter than one static-detection window; record the static poses for longer");
  }
  if (!std::isnan(o.init_static_s)) {
    // imu_tk: variance of the whole initial rest (per axis, norm of the vector).
    const auto n0 = static_cast<std::size_t>(std::llround(o.init_static_s / log.sample_interval_s));
    if (n0 < 3 || n0 > n) throw std::invalid_argument("static detection: init_static_s outside the log");
    d.reference_var_norm = summarize_interval(log, 0, n0).accel_var_m2_s4.norm();
    std::ostringstream note;
    note << "noise reference from the first " << o.init_static_s << " s (the initial rest)";
    d.notes.push_back(note.str());
  } else {
    std::vector<double> valid;
    for (double x : v) {
      if (!std::isnan(x)) valid.push_back(x);
    }
    d.reference_var_norm = median(valid);
    d.notes.push_back(
        "noise reference = median moving-window accelerometer variance (assumes the IMU rests for more than half "
        "the log; give init_static_s otherwise)");
  }
  d.threshold_multiplier = std::isnan(o.threshold_multiplier) ? 2.0 : o.threshold_multiplier;
  d.threshold_var_norm = d.threshold_multiplier * d.reference_var_norm;
  const auto min_count = static_cast<std::size_t>(std::llround(o.min_static_s / log.sample_interval_s));
  std::size_t start = 0;
  bool inside = false;
  for (std::size_t i = 0; i <= n; ++i) {
    const bool quiet = i < n && !std::isnan(v[i]) && v[i] < d.threshold_var_norm;
    if (quiet && !inside) {
      start = i;
      inside = true;
    } else if (!quiet && inside) {
      inside = false;
      if (i - start >= min_count) d.intervals.push_back(summarize_interval(log, start, i - start));
    }
  }
  return d;
}

void check_static_intervals(const io::ImuLog& log, const std::vector<StaticInterval>& intervals,
                            const StaticCheckOptions& o) {
  const double range = std::isnan(o.accel_range_m_s2) ? log.accel_range_m_s2 : o.accel_range_m_s2;
  const char* axes = "xyz";
  for (std::size_t k = 0; k < intervals.size(); ++k) {
    const StaticInterval& s = intervals[k];
    if (!std::isfinite(range)) break;
    for (std::size_t i = s.first; i < s.first + s.count; ++i) {
      for (int a = 0; a < 3; ++a) {
        if (std::fabs(log.accel_m_s2[i](a)) >= range * (1.0 - 1e-12)) {
          std::ostringstream msg;
          msg << "saturated accelerometer sample in static interval " << k + 1 << (s.label.empty() ? "" : " '" + s.label + "'")
              << " (t_s " << s.t_begin_s << " to " << s.t_end_s << "): accel_" << axes[a] << " = " << log.accel_m_s2[i](a)
              << " m/s^2 reaches the range " << range
              << " m/s^2. Record this pose again with a larger accelerometer range (or hold the IMU still, without "
                 "knocks)";
          throw InputError(log.path, log.line[i], 0, msg.str());
        }
      }
    }
  }
  if (intervals.size() < 3) return;
  std::vector<double> av, gv;
  for (const auto& s : intervals) {
    av.push_back(s.accel_var_m2_s4.norm());
    gv.push_back(s.gyro_var_rad2_s2.norm());
  }
  const double am = median(av), gm = median(gv);
  for (std::size_t k = 0; k < intervals.size(); ++k) {
    const StaticInterval& s = intervals[k];
    const bool acc_moves = am > 0 && av[k] > o.motion_factor * am;
    const bool gyro_moves = gm > 0 && gv[k] > o.motion_factor * gm;
    if (acc_moves || gyro_moves) {
      std::ostringstream msg;
      msg.precision(3);
      msg << "motion during static interval " << k + 1 << (s.label.empty() ? "" : " '" + s.label + "'") << " (t_s "
          << s.t_begin_s << " to " << s.t_end_s << "): its " << (acc_moves ? "accelerometer" : "gyro")
          << " variance is " << (acc_moves ? av[k] / am : gv[k] / gm)
          << " times the median of the static intervals. Record this pose again with the IMU at rest (or shorten the "
             "interval in the segment table)";
      throw InputError(log.path, log.line[s.first], 0, msg.str());
    }
  }
}

MotionSegmentation segment_motion(const io::ImuLog& log, const MotionSegmentationOptions& o) {
  MotionSegmentation m;
  m.statics = detect_static_intervals(log, o.statics);
  const auto& st = m.statics.intervals;
  if (st.empty()) {
    throw GeometryError("no static interval found in " + log.path +
                        ": record rests of at least a second between the motions (the gyro bias comes from them)");
  }
  for (std::size_t k = 0; k < st.size(); ++k) {
    if (st[k].mean_gyro_rad_s.norm() > o.max_static_rate_rad_s) {
      std::ostringstream msg;
      msg.precision(4);
      msg << "static interval " << k + 1 << " of " << log.path << " (t_s " << st[k].t_begin_s << " to " << st[k].t_end_s
          << ") turns at " << units::rad_to_deg(st[k].mean_gyro_rad_s.norm())
          << " deg/s: the IMU never rests there (a log without rests fools the noise reference). Record rests of at "
             "least a second between the motions";
      throw GeometryError(msg.str());
    }
  }
  double n_static = 0;
  for (const auto& s : st) n_static += static_cast<double>(s.count);
  for (const auto& s : st) m.gyro_bias_rad_s += s.mean_gyro_rad_s * static_cast<double>(s.count) / n_static;
  m.notes = m.statics.notes;
  m.notes.push_back("gyro bias = mean over all static intervals (Earth rate ignored)");
  const auto moving = [&](std::size_t first, std::size_t end) {
    MotionSegment seg;
    seg.first = first;
    seg.count = end - first;
    seg.t_begin_s = log.t_s[first];
    seg.t_end_s = log.t_s[end - 1];
    Eigen::MatrixXd W(static_cast<Eigen::Index>(seg.count), 3);
    Eigen::Vector3d theta = Eigen::Vector3d::Zero();
    std::vector<double> mags;
    for (std::size_t i = first; i < end; ++i) {
      const Eigen::Vector3d w = log.gyro_rad_s[i] - m.gyro_bias_rad_s;
      W.row(static_cast<Eigen::Index>(i - first)) = w.transpose();
      seg.mean_accel_m_s2 += log.accel_m_s2[i] / static_cast<double>(seg.count);
      seg.mean_gyro_rad_s += log.gyro_rad_s[i] / static_cast<double>(seg.count);
      if (i + 1 < end) theta += 0.5 * (w + log.gyro_rad_s[i + 1] - m.gyro_bias_rad_s) * (log.t_s[i + 1] - log.t_s[i]);
      mags.push_back(w.norm());
    }
    seg.kind = SegmentKind::kMotion;
    if (seg.count >= 3) {
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(W, Eigen::ComputeThinV);
      const Eigen::Vector3d sv = svd.singularValues();
      if (sv(0) > 0 && sv(1) < std::sin(o.axis_tolerance_rad) * sv(0)) {
        seg.kind = SegmentKind::kRotation;
        seg.axis_sensor = svd.matrixV().col(0);
        if (seg.axis_sensor.dot(theta) < 0) seg.axis_sensor = -seg.axis_sensor;
        seg.angle_rad = seg.axis_sensor.dot(theta);
        // Constant rate: the central half of the segment keeps |rate| within rate_tolerance.
        const std::size_t q = seg.count / 4;
        double lo = 1e300, hi = 0.0;
        for (std::size_t i = q; i < seg.count - q; ++i) {
          lo = std::min(lo, mags[i]);
          hi = std::max(hi, mags[i]);
        }
        if (hi > 0 && (hi - lo) < o.rate_tolerance * hi) seg.kind = SegmentKind::kConstantRate;
      }
    }
    return seg;
  };
  std::size_t cursor = 0;
  for (const auto& s : st) {
    if (s.first > cursor) m.segments.push_back(moving(cursor, s.first));
    MotionSegment seg;
    seg.kind = SegmentKind::kStatic;
    seg.first = s.first;
    seg.count = s.count;
    seg.t_begin_s = s.t_begin_s;
    seg.t_end_s = s.t_end_s;
    seg.mean_accel_m_s2 = s.mean_accel_m_s2;
    seg.mean_gyro_rad_s = s.mean_gyro_rad_s;
    m.segments.push_back(seg);
    cursor = s.first + s.count;
  }
  if (cursor < log.t_s.size()) m.segments.push_back(moving(cursor, log.t_s.size()));
  return m;
}

}  // namespace imualign::calib
