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

std::string fixed_time(double t_s) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  s << t_s;
  return s.str();
}

// Centred moving mean and variance trace (sum of the per-axis sample variances) of x over
// w samples (w odd); NaN within half a window of the ends. Running sums about a shift.
void windowed_mean_var(const std::vector<Eigen::Vector3d>& x, std::size_t w, std::vector<Eigen::Vector3d>& mean,
                       std::vector<double>& var_trace) {
  const std::size_t n = x.size();
  mean.assign(n, Eigen::Vector3d::Constant(std::nan("")));
  var_trace.assign(n, std::nan(""));
  if (w % 2 == 0) ++w;
  if (w >= n) return;
  const std::size_t h = w / 2;
  const Eigen::Vector3d shift = x[0];
  Eigen::Vector3d s1 = Eigen::Vector3d::Zero(), s2 = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < w; ++i) {
    const Eigen::Vector3d d = x[i] - shift;
    s1 += d;
    s2 += d.cwiseAbs2();
  }
  const double nw = static_cast<double>(w);
  for (std::size_t c = h;; ++c) {
    mean[c] = shift + s1 / nw;
    var_trace[c] = ((s2 - s1.cwiseAbs2() / nw) / (nw - 1.0)).cwiseMax(0.0).sum();
    if (c + h + 1 >= n) break;
    const Eigen::Vector3d add = x[c + h + 1] - shift;
    const Eigen::Vector3d drop = x[c - h] - shift;
    s1 += add - drop;
    s2 += add.cwiseAbs2() - drop.cwiseAbs2();
  }
}

// The gyro bias estimate of E67: among the window means m (of the accelerometer-quiet
// samples), the one with the most others within radius r (on a subsample of at most
// ~2000 points), then the mean of all of them within r of it. Rests share one bias and
// crowd together; turns spread out, so the rests win even when they fill less than half.
Eigen::Vector3d densest_mean(const std::vector<Eigen::Vector3d>& m, double r) {
  const std::size_t stride = std::max<std::size_t>(1, (m.size() + 1999) / 2000);
  std::vector<Eigen::Vector3d> sub;
  for (std::size_t i = 0; i < m.size(); i += stride) sub.push_back(m[i]);
  std::size_t best = 0, best_count = 0;
  for (std::size_t i = 0; i < sub.size(); ++i) {
    std::size_t c = 0;
    for (const auto& y : sub) c += (y - sub[i]).norm() < r ? 1 : 0;
    if (c > best_count) best_count = c, best = i;
  }
  Eigen::Vector3d centre = sub[best];
  for (int pass = 0; pass < 2; ++pass) {  // re-centre on the members' mean
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double k = 0;
    for (const auto& y : m) {
      if ((y - centre).norm() < r) sum += y, k += 1;
    }
    if (k > 0) centre = sum / k;
  }
  return centre;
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
  std::vector<char> quiet(n, 0);
  for (std::size_t i = 0; i < n; ++i) quiet[i] = !std::isnan(v[i]) && v[i] < d.threshold_var_norm;
  if (!(o.gyro_rate_sigma > 0) || !(o.gyro_rate_floor_rad_s >= 0) || !(o.rotation_sigma > 0) ||
      !(o.unmodelled_rate_rad_s >= 0)) {
    throw std::invalid_argument(
        "static detection: gyro_rate_sigma and rotation_sigma must be positive, gyro_rate_floor_rad_s and "
        "unmodelled_rate_rad_s not negative");
  }
  // E67: the windowed mean rate, less the bias estimate, within k sigma of the mean (or the
  // floor). The bias estimate is made even when use_gyro is false: the rotation check uses it.
  std::vector<Eigen::Vector3d> gm;
  std::vector<double> gv;
  windowed_mean_var(log.gyro_rad_s, w, gm, gv);
  std::vector<Eigen::Vector3d> quiet_means;
  std::vector<double> quiet_vars;
  for (std::size_t i = 0; i < n; ++i) {
    if (quiet[i] && !std::isnan(gv[i])) quiet_means.push_back(gm[i]), quiet_vars.push_back(gv[i]);
  }
  if (!quiet_means.empty()) {
    d.gyro_reference_var_trace_rad2_s2 = median(quiet_vars);
    d.gyro_rate_threshold_rad_s =
        std::max(o.gyro_rate_sigma * std::sqrt(d.gyro_reference_var_trace_rad2_s2 / static_cast<double>(w)),
                 o.gyro_rate_floor_rad_s);
    d.gyro_bias_estimate_rad_s = densest_mean(quiet_means, d.gyro_rate_threshold_rad_s);
    d.has_gyro_bias_estimate = true;
  }
  if (o.use_gyro && d.has_gyro_bias_estimate) {
    std::size_t rejected = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (quiet[i] && !((gm[i] - d.gyro_bias_estimate_rad_s).norm() < d.gyro_rate_threshold_rad_s)) {
        quiet[i] = 0;
        ++rejected;
      }
    }
    d.gyro_rejected_s = static_cast<double>(rejected) * log.sample_interval_s;
    std::ostringstream note;
    note.precision(3);
    note << "gyro test (E67): static windows keep their mean rate within " << units::rad_to_deg(d.gyro_rate_threshold_rad_s)
         << " deg/s of the bias estimate";
    if (rejected > 0) {
      note << "; " << d.gyro_rejected_s
           << " s that the accelerometer calls quiet turn faster (turns about the vertical, or steady turns): motion";
    }
    d.notes.push_back(note.str());
  }
  const auto min_count = static_cast<std::size_t>(std::llround(o.min_static_s / log.sample_interval_s));
  std::size_t start = 0;
  bool inside = false;
  for (std::size_t i = 0; i <= n; ++i) {
    const bool quiet_i = i < n && quiet[i];
    if (quiet_i && !inside) {
      start = i;
      inside = true;
    } else if (!quiet_i && inside) {
      inside = false;
      if (i - start >= min_count) d.intervals.push_back(summarize_interval(log, start, i - start));
    }
  }
  check_static_rotation(log, d, o);
  return d;
}

void check_static_rotation(const io::ImuLog& log, StaticDetection& d, const StaticDetectionOptions& o) {
  d.rotation.assign(d.intervals.size(), StaticRotationCheck{});
  d.warnings.clear();
  // Bias b and pooled white-noise variance s_i^2 over all intervals (each about its own mean).
  double total = 0.0;
  Eigen::Vector3d b = Eigen::Vector3d::Zero(), ss = Eigen::Vector3d::Zero();
  for (const auto& s : d.intervals) {
    total += static_cast<double>(s.count);
    b += s.mean_gyro_rad_s * static_cast<double>(s.count);
    ss += s.gyro_var_rad2_s2 * (static_cast<double>(s.count) - 1.0);
  }
  const double dof = total - static_cast<double>(d.intervals.size());
  if (d.intervals.empty() || !(dof > 0)) return;
  b /= total;
  // A turn hidden in an interval shifts the intervals' mean: b is robust instead. With 3 or
  // more intervals, the per-axis median of the interval means (the rests outvote an
  // interval that turns); with fewer, the gyro test's estimate (densest quiet windows).
  if (d.intervals.size() >= 3) {
    for (int a = 0; a < 3; ++a) {
      std::vector<double> m;
      for (const auto& s : d.intervals) m.push_back(s.mean_gyro_rad_s(a));
      std::sort(m.begin(), m.end());
      const std::size_t h = m.size() / 2;
      b(a) = m.size() % 2 ? m[h] : 0.5 * (m[h - 1] + m[h]);
    }
  } else if (d.has_gyro_bias_estimate) {
    b = d.gyro_bias_estimate_rad_s;
  }
  const Eigen::Vector3d var = ss / dof;
  const double dt = log.sample_interval_s;
  std::vector<double> z;
  for (std::size_t k = 0; k < d.intervals.size(); ++k) {
    const StaticInterval& s = d.intervals[k];
    const double T = static_cast<double>(s.count) * dt;
    StaticRotationCheck& c = d.rotation[k];
    c.angle_rad = ((s.mean_gyro_rad_s - b) * T).norm();
    // ARW: N_i^2 T = s_i^2 dt T; bias uncertainty: (s_i^2 / total) T^2.
    c.sigma_rad = std::sqrt((var * dt * T + var / total * T * T).sum());
    if (c.sigma_rad > 0) z.push_back(c.angle_rad / c.sigma_rad);
  }
  // Real gyros are not white (bias instability, quantisation): the interval means scatter
  // more than ARW says. With 5 or more intervals, sigma is scaled by the median excess
  // (|theta| / sigma has median 0.888 for white noise, sqrt of chi2_3's median over 3), so
  // only an interval that rotates beyond the log's own scatter is named.
  d.rotation_noise_factor = z.size() >= 5 ? std::max(1.0, median(z) / 0.8880) : 1.0;
  if (d.rotation_noise_factor > 1.5) {
    std::ostringstream note;
    note.precision(3);
    note << "the static intervals' mean rates scatter " << d.rotation_noise_factor
         << " times what white noise gives (bias instability); the rotation check (E67) allows for it";
    d.notes.push_back(note.str());
  }
  for (std::size_t k = 0; k < d.intervals.size(); ++k) {
    const StaticInterval& s = d.intervals[k];
    const double T = static_cast<double>(s.count) * dt;
    StaticRotationCheck& c = d.rotation[k];
    c.sigma_rad *= d.rotation_noise_factor;
    c.limit_rad = o.rotation_sigma * c.sigma_rad + o.unmodelled_rate_rad_s * T;
    c.rotates = c.angle_rad > c.limit_rad;
    if (c.rotates) {
      std::ostringstream msg;
      msg.precision(3);
      msg << "static interval " << k + 1 << " (t_s " << fixed_time(s.t_begin_s) << " to " << fixed_time(s.t_end_s)
          << ") rotates: the gyro integrates "
          << units::rad_to_deg(c.angle_rad) << " deg over it beyond the rests' bias, above the "
          << units::rad_to_deg(c.limit_rad) << " deg that noise allows (" << o.rotation_sigma
          << " sigma of angle random walk and bias, plus Earth rate; E67). A turn the detector did not see corrupts the "
             "gyro bias: cut it out in the segment table, or record the rest again";
      d.warnings.push_back(msg.str());
    }
  }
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
  m.warnings = m.statics.warnings;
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
