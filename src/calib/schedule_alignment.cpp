#include "imualign/calib/schedule_alignment.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "imualign/core/errors.hpp"
#include "imualign/core/scale_check.hpp"
#include "imualign/core/units.hpp"
#include "imualign/sim/table_motion.hpp"

namespace imualign::calib {
namespace {

constexpr double kEarthRateRadS = 7.292115e-5;

std::string seconds(double s) {
  std::ostringstream o;
  o.precision(4);
  o << s;
  return o.str();
}

// A log time to the millisecond (what the messages need; stable against noise).
std::string ms(double t) {
  char buf[64];
  const double r = std::round(t * 1000.0) / 1000.0;
  std::snprintf(buf, sizeof buf, "%.3f", r == 0.0 ? 0.0 : r);
  return buf;
}

std::string offset_text(double tau, double sigma) {
  std::ostringstream o;
  o.setf(std::ios::showpos);
  o.precision(5);
  o << tau;
  o.unsetf(std::ios::showpos);
  o.precision(2);
  o << " s +/- " << sigma << " s (1 sigma)";
  return o.str();
}

// Robust per-sample noise per axis: median absolute deviation of first differences
// (a ramp only shifts them by accel * dt) / (0.6745 sqrt 2).
Eigen::Vector3d sample_sigma(const std::vector<Eigen::Vector3d>& g) {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  if (g.size() < 3) return out;
  std::vector<double> d(g.size() - 1);
  for (int ch = 0; ch < 3; ++ch) {
    for (std::size_t k = 0; k + 1 < g.size(); ++k) d[k] = g[k + 1](ch) - g[k](ch);
    auto mid = d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2);
    std::nth_element(d.begin(), mid, d.end());
    const double med = *mid;
    for (double& x : d) x = std::fabs(x - med);
    std::nth_element(d.begin(), mid, d.end());
    out(ch) = *mid / (0.6745 * std::sqrt(2.0));
  }
  return out;
}

// The log's rates with single-sample spikes replaced by the median of their five
// neighbours (a spike beyond 8 sigma of the first-difference noise), so that a glitch
// cannot pull the fit of M and b; a ramp is linear and passes the median unchanged.
std::vector<Eigen::Vector3d> despiked(const std::vector<Eigen::Vector3d>& g, const Eigen::Vector3d& sigma) {
  std::vector<Eigen::Vector3d> out = g;
  if (g.size() < 5) return out;
  std::array<double, 5> w{};
  for (std::size_t k = 2; k + 2 < g.size(); ++k) {
    for (int ch = 0; ch < 3; ++ch) {
      for (std::size_t i = 0; i < 5; ++i) w[i] = g[k - 2 + i](ch);
      std::nth_element(w.begin(), w.begin() + 2, w.end());
      if (std::fabs(g[k](ch) - w[2]) > 8.0 * sigma(ch)) out[k](ch) = w[2];
    }
  }
  return out;
}

struct Fit {
  double chi2 = std::numeric_limits<double>::infinity();  // weighted residual sum
  std::size_t n = 0;
  Eigen::Matrix<double, 4, 3> X = Eigen::Matrix<double, 4, 3>::Zero();  // [M^T; b^T]
  double mean() const { return n ? chi2 / static_cast<double>(n) : std::numeric_limits<double>::infinity(); }
  // M within 0.5 of the identity in every element: the gyro's axes are the table's, as
  // the segmentation's "reads" check needs (within 10 %); this keeps the fit from mapping
  // one step onto another by permuting axes (+x, +y of the schedule onto +y, +z of the log).
  // Columns of M the schedule does not excite (no rotation about that axis) are not tested.
  bool plausible() const {
    if (n == 0) return false;
    const Eigen::Matrix3d D = X.topRows<3>().transpose() - Eigen::Matrix3d::Identity();
    for (int j = 0; j < 3; ++j) {
      if (excited[j] && D.col(j).cwiseAbs().maxCoeff() > 0.5) return false;
    }
    return true;
  }
  std::array<bool, 3> excited{};
};

class ProfileFit {
 public:
  ProfileFit(const std::vector<double>& t, const std::vector<Eigen::Vector3d>& g, const sim::RateTableSchedule& schedule,
             double t0, const Eigen::Vector3d& sigma)
      : t_(t), g_(g), motion_(schedule), t0_(t0), duration_(sim::duration_s(schedule)), w_(sigma.cwiseAbs2().cwiseInverse()) {}

  // Linear fit of g = M c(t - t0 - tau) + b over the samples inside the schedule's span.
  Fit fit(double tau, std::size_t stride) const {
    const auto& t = t_;
    const auto& g = g_;
    const double a = t0_ + tau, b = t0_ + tau + duration_;
    const auto first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), a) - t.begin());
    const auto last = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), b) - t.begin());
    Eigen::Matrix4d S = Eigen::Matrix4d::Zero();
    Eigen::Matrix<double, 4, 3> Sg = Eigen::Matrix<double, 4, 3>::Zero();
    Eigen::Vector3d g2 = Eigen::Vector3d::Zero();
    Fit f;
    for (std::size_t k = first; k < last; k += stride) {
      Eigen::Vector4d x;
      x << motion_.commanded_rad_s(t[k] - a), 1.0;
      S.noalias() += x * x.transpose();
      Sg.noalias() += x * g[k].transpose();
      g2 += g[k].cwiseAbs2();
      ++f.n;
    }
    if (f.n < 8) return f;
    for (int j = 0; j < 3; ++j) f.excited[static_cast<std::size_t>(j)] = S(j, j) > 1e-9 * S.topLeftCorner<3, 3>().trace();
    f.X = S.completeOrthogonalDecomposition().solve(Sg);
    const Eigen::Matrix<double, 4, 3> SX = S * f.X;
    double chi2 = 0.0;
    for (int ch = 0; ch < 3; ++ch) {
      // Sum of squared residuals = g'g - 2 X'Sg + X'SX, per channel.
      const double sse = g2(ch) - 2.0 * f.X.col(ch).dot(Sg.col(ch)) + f.X.col(ch).dot(SX.col(ch));
      chi2 += std::max(0.0, sse) * w_(ch);
    }
    f.chi2 = chi2;
    return f;
  }

  const sim::TableMotion& motion() const { return motion_; }
  const Eigen::Vector3d& weights() const { return w_; }

 private:
  const std::vector<double>& t_;
  const std::vector<Eigen::Vector3d>& g_;
  sim::TableMotion motion_;
  double t0_, duration_;
  Eigen::Vector3d w_;
};

}  // namespace

ScheduleAlignment align_schedule(const io::GyroLog& log, const sim::RateTableSchedule& schedule, double t0,
                                 const ScheduleAlignmentOptions& o) {
  sim::validate(schedule);
  ScheduleAlignment al;
  al.nominal_start_s = t0;
  al.mode = o.mode == ScheduleOffsetMode::kAuto ? "auto" : "fixed";
  const auto& t = log.t_s;
  const std::size_t N = t.size();
  const std::vector<sim::DwellWindow> windows = sim::dwell_windows(schedule);
  if (N < 16 || windows.empty()) return al;
  const double dt = log.sample_interval_s;
  double min_dwell = std::numeric_limits<double>::infinity(), min_period = min_dwell, max_rate = 0.0;
  for (const auto& st : schedule.steps) {
    const double ramp = std::fabs(st.rate_rad_s) / schedule.accel_rad_s2;
    min_dwell = std::min(min_dwell, st.dwell_s);
    min_period = std::min(min_period, st.dwell_s + schedule.settle_s + 2.0 * ramp + schedule.rest_s);
    max_rate = std::max(max_rate, std::fabs(st.rate_rad_s));
  }
  // Offsets for which every window lies in the log, widened by half the shortest dwell.
  const double margin = 0.5 * min_dwell;
  const double lo = t.front() - (t0 + windows.front().t_begin_s) - margin;
  const double hi = t.back() - (t0 + windows.back().t_end_s) + margin;
  if (!(hi >= lo)) return al;
  al.checked = true;

  Eigen::Vector3d sigma = sample_sigma(log.rate_sensor_rad_s);
  const double floor = 1e-9 * std::max(max_rate, 1e-3);
  for (int ch = 0; ch < 3; ++ch) sigma(ch) = std::max(sigma(ch), floor);
  const std::vector<Eigen::Vector3d> g = despiked(log.rate_sensor_rad_s, sigma);
  const ProfileFit pf(t, g, schedule, t0, sigma);
  const std::vector<sim::Phase>& phases = pf.motion().timeline();
  double min_ramp = std::numeric_limits<double>::infinity();
  for (const auto& p : phases) {
    if (p.kind == sim::PhaseKind::kRamp && p.t_end_s > p.t_begin_s) min_ramp = std::min(min_ramp, p.t_end_s - p.t_begin_s);
  }

  // Tolerance (see the header): per window, sqrt(2 f T sigma_mean / accel).
  al.tolerance_s = std::numeric_limits<double>::infinity();
  for (const auto& w : windows) {
    const double T = w.t_end_s - w.t_begin_s;
    const double n = std::max(1.0, T / dt);
    const double sigma_mean = sigma.minCoeff() / std::sqrt(n);
    al.tolerance_s = std::min(al.tolerance_s, std::sqrt(2.0 * o.impact_fraction * T * sigma_mean / schedule.accel_rad_s2));
  }

  std::ostringstream why;  // why the offset is not determined
  double tau = 0.0;
  bool converged = false;
  if (!std::isfinite(min_ramp)) {
    why << "the schedule has no ramps to time the log by";
  } else {
    // Coarse scan over [lo, hi] on a subsample, then finer scans, then Gauss-Newton.
    // The fit only uses the samples inside the schedule's span.
    const auto span_samples = static_cast<std::size_t>(sim::duration_s(schedule) / dt) + 1;
    const std::size_t stride = std::max<std::size_t>(1, std::min(N, span_samples) / 20000);
    double h = std::min(min_ramp, min_dwell) / 4.0;
    if ((hi - lo) / h > 2000.0) h = (hi - lo) / 2000.0;
    const auto J = static_cast<std::size_t>(std::floor((hi - lo) / h)) + 1;
    std::vector<double> cost(J), raw(J);
    std::vector<std::size_t> nused(J);
    bool any_plausible = false;
    for (std::size_t j = 0; j < J; ++j) {
      const Fit f = pf.fit(lo + static_cast<double>(j) * h, stride);
      raw[j] = f.mean();
      cost[j] = f.plausible() ? f.mean() : std::numeric_limits<double>::infinity();
      any_plausible = any_plausible || f.plausible();
      nused[j] = f.n;
    }
    // No offset with the gyro's axes along the table's: take the best fit anyway, the
    // segmentation then says which window does not read its step.
    if (!any_plausible) cost = raw;
    const std::size_t best = static_cast<std::size_t>(std::min_element(cost.begin(), cost.end()) - cost.begin());
    tau = lo + static_cast<double>(best) * h;
    // Rival: the lowest local minimum at least half a step period away.
    for (std::size_t j = 0; j < J; ++j) {
      const bool local = (j == 0 || cost[j] <= cost[j - 1]) && (j + 1 == J || cost[j] <= cost[j + 1]);
      if (!local || std::fabs(static_cast<double>(j) - static_cast<double>(best)) * h < 0.5 * min_period) continue;
      if (!std::isfinite(cost[best]) || cost[best] <= 0) continue;
      // Two offsets fit different samples, whose chi2 differ by about sqrt(2 n) by chance;
      // a rival is a minimum within ambiguity_chi2 plus 5 of those.
      const double n = static_cast<double>(nused[best]);
      const double d = (cost[j] - cost[best]) / cost[best] * n - 5.0 * std::sqrt(2.0 * n);
      if (d < al.rival_delta_chi2) {
        al.rival_delta_chi2 = d;
        al.rival_offset_s = lo + static_cast<double>(j) * h;
      }
    }
    while (h > min_ramp / 4.0) {
      h /= 4.0;
      const std::size_t s = std::max<std::size_t>(1, std::min(N, span_samples) / 50000);
      double best_cost = std::numeric_limits<double>::infinity(), best_tau = tau;
      for (int i = -4; i <= 4; ++i) {
        const Fit f = pf.fit(tau + i * h, s);
        const double c = f.plausible() || !any_plausible ? f.mean() : std::numeric_limits<double>::infinity();
        if (c < best_cost) best_cost = c, best_tau = tau + i * h;
      }
      tau = best_tau;
    }
    // A log that does not show the motion at all (a static table, the wrong log): the
    // commanded rates fit it with a gain near 0 where a gyro gives about 1.
    const Fit at = pf.fit(tau, stride);
    const double gain = at.X.topRows<3>().norm() / std::sqrt(3.0);
    if (!(gain > 0.5)) {
      why << "the log does not show the schedule's motion (the commanded rates fit the measured ones with a gain of "
          << seconds(gain) << " at best, a gyro gives about 1";
      const std::string slip = likely_unit_slip(SensorKind::kGyro, gain);
      if (slip.rfind("the log looks like", 0) == 0) why << "; " << slip;  // a named slip only, not a log at rest
      why << ")";
    }
    // Gauss-Newton on tau with M and b refitted at each step, at full resolution.
    const Eigen::Vector3d& wgt = pf.weights();
    double last_step = std::numeric_limits<double>::infinity();
    // Samples move in and out of the ramps as tau changes, so the Gauss-Newton step can
    // cycle between two values; a step that reverses the previous one is halved (and every
    // later one with it), which settles the cycle between its ends.
    double damping = 1.0, previous_step = 0.0;
    for (int it = 0; it < 40 && why.str().empty(); ++it) {
      const Fit f = pf.fit(tau, 1);
      if (f.n < 8) break;
      const Eigen::Matrix3d M = f.X.topRows<3>().transpose();
      const Eigen::Vector3d b = f.X.row(3).transpose();
      al.ramps.clear();
      double A = 0.0, B = 0.0;
      for (const auto& p : phases) {
        if (p.kind != sim::PhaseKind::kRamp || !(p.t_end_s > p.t_begin_s)) continue;
        const double a = t0 + tau + p.t_begin_s, e = t0 + tau + p.t_end_s;
        if (a < t.front() || e > t.back()) continue;  // only ramps wholly inside the log
        const Eigen::Vector3d cdot = p.axis_global * (p.rate_end_rad_s - p.rate_begin_rad_s) / (p.t_end_s - p.t_begin_s);
        const Eigen::Vector3d edot = M * cdot;
        const auto k0 = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), a) - t.begin());
        const auto k1 = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), e) - t.begin());
        double Aj = 0.0, Bj = 0.0;
        for (std::size_t k = k0; k < k1; ++k) {
          const Eigen::Vector3d r = g[k] - (M * pf.motion().commanded_rad_s(t[k] - t0 - tau) + b);
          Aj += edot.cwiseAbs2().dot(wgt);
          Bj += edot.cwiseProduct(r).dot(wgt);
        }
        if (!(Aj > 0)) continue;
        A += Aj;
        B += Bj;
        RampOffset ro;
        ro.step = p.step;
        ro.up = std::fabs(p.rate_end_rad_s) > std::fabs(p.rate_begin_rad_s);
        ro.t_schedule_s = p.t_begin_s;
        ro.offset_s = tau - Bj / Aj;  // the model moves by -edot per unit tau
        ro.sigma_s = 1.0 / std::sqrt(Aj);
        al.ramps.push_back(ro);
      }
      if (!(A > 0) || al.ramps.empty()) {
        why << "no ramp of the schedule is seen in the log (the log does not show the table's motion)";
        break;
      }
      double step = -B / A;
      const double cap = min_ramp / 4.0;
      step = std::clamp(step, -cap, cap);
      if (step * previous_step < 0) damping *= 0.5;
      previous_step = step;
      step *= damping;
      tau += step;
      al.sigma_offset_s = 1.0 / std::sqrt(A);
      last_step = std::fabs(step);
      // Samples move in and out of the ramps as tau changes, so the last digits may cycle.
      if (last_step < 1e-2 * al.sigma_offset_s || last_step < 1e-12) break;
    }
    converged = !al.ramps.empty() && last_step < 0.3 * al.sigma_offset_s;
    if (!converged && why.str().empty()) why << "the fit of the commanded rate profile did not converge";
  }
  al.found_offset_s = tau;
  std::string found = offset_text(al.found_offset_s, al.sigma_offset_s);
  const std::string where = "schedule t = 0 at log t_s = " + ms(t0) + " s";
  if (converged) {
    for (const auto& r : al.ramps) {
      const double d = r.offset_s - tau;
      if (std::fabs(d) > std::max(o.ramp_sigma * r.sigma_s, al.tolerance_s)) {
        std::ostringstream msg;
        msg << "the ramps are not where the schedule says: the ramp " << (r.up ? "up to" : "down from") << " step "
            << r.step + 1 << " ('" << schedule.steps[static_cast<std::size_t>(r.step)].label << "') is "
            << ms(std::fabs(d)) << " s " << (d > 0 ? "later" : "earlier")
            << " than the others put it; the table did not follow this schedule's timing (another dwell, rate or "
               "acceleration?). Use the schedule that was run, or --segments auto (ramp offset "
            << offset_text(r.offset_s, r.sigma_s) << ", common offset " << found << " from " << where << ")";
        throw InputError(log.path, 0, 0, msg.str());
      }
    }
  }
  if (converged) {
    // Ramp consistency and the sigma, inflated by the ramps' spread beyond noise (Birge ratio).
    for (const auto& r : al.ramps) al.ramp_chi2 += std::pow((r.offset_s - tau) / r.sigma_s, 2);
    al.ramp_dof = static_cast<int>(al.ramps.size()) - 1;
    if (al.ramp_dof > 0) al.sigma_offset_s *= std::sqrt(std::max(1.0, al.ramp_chi2 / al.ramp_dof));
    if (al.rival_delta_chi2 < o.ambiguity_chi2) {
      why << "the fit is ambiguous: an offset of " << seconds(al.rival_offset_s) << " s fits nearly as well (delta chi2 "
          << seconds(al.rival_delta_chi2) << " beyond chance), the schedule repeats itself";
    } else if (!(3.0 * al.sigma_offset_s <= al.tolerance_s)) {
      why << "its 3-sigma uncertainty exceeds the " << seconds(al.tolerance_s)
          << " s a window edge may be off (too few or too noisy ramps)";
    }
  }
  al.determined = converged && why.str().empty();
  found = offset_text(al.found_offset_s, al.sigma_offset_s);

  const double asserted = o.mode == ScheduleOffsetMode::kAuto ? 0.0 : o.fixed_offset_s;
  const double diff = al.found_offset_s - asserted;
  if (o.mode == ScheduleOffsetMode::kAuto) {
    if (!al.determined) {
      std::ostringstream msg;
      msg << "cannot determine the time offset between the schedule and the log: " << why.str()
          << ". Give the log time of schedule t = 0 with --time-offset-s and use --schedule-offset 0 (the windows are "
             "then only checked for constant rate), or --segments auto (best fit "
          << found << " from " << where << ")";
      throw InputError(log.path, 0, 0, msg.str());
    }
    al.significant = std::fabs(diff) > o.significance_sigma * al.sigma_offset_s;
    al.applied_offset_s = al.significant ? al.found_offset_s : 0.0;
  } else {
    al.applied_offset_s = o.fixed_offset_s;
    if (al.determined) {
      al.significant = std::fabs(diff) > std::max(o.significance_sigma * al.sigma_offset_s, al.tolerance_s);
      if (al.significant) {
        std::ostringstream msg;
        msg << "the log does not start where --schedule-offset " << seconds(o.fixed_offset_s)
            << " puts the schedule: the ramps put schedule t = 0 at log t_s = " << ms(t0 + al.found_offset_s) << " s, "
            << ms(std::fabs(diff)) << " s " << (diff > 0 ? "later" : "earlier") << ". Use --schedule-offset auto, or "
            << "--time-offset-s " << ms(t0 + al.found_offset_s) << " --schedule-offset 0 (offset found " << found
            << " from t_s = " << ms(t0) << " s)";
        throw InputError(log.path, 0, 0, msg.str());
      }
    }
  }
  std::ostringstream s;
  if (al.determined) {
    s << "schedule offset " << found << " from " << al.ramps.size() << " ramps (" << where << "; ramp chi2 "
      << seconds(al.ramp_chi2) << " for " << al.ramp_dof << " dof); ";
    if (o.mode == ScheduleOffsetMode::kAuto) {
      s << (al.significant ? "significant: applied, schedule t = 0 taken at log t_s = " +
                                 seconds(t0 + al.applied_offset_s) + " s"
                           : "consistent with 0: not applied");
    } else {
      s << "agrees with --schedule-offset " << seconds(o.fixed_offset_s);
    }
  } else {
    s << "schedule offset not determined from the ramps (" << why.str() << "); --schedule-offset "
      << seconds(o.fixed_offset_s) << " used as given, windows checked for constant rate only";
  }
  al.summary = s.str();
  return al;
}

std::vector<WindowConstancy> check_window_constancy(const io::GyroLog& log, const std::vector<Eigen::Vector3d>& rate,
                                                    const std::vector<Segment>& segments, const SegmentNoiseFit& noise,
                                                    const ScheduleAlignmentOptions& o) {
  static const char* kAxis[3] = {"x", "y", "z"};
  const double dt = log.sample_interval_s;
  // Rate changes below the Earth rate are not tested: a turning platform sees the Earth
  // rate turn in its frame (up to 2 Omega_e between two pieces).
  const double var_floor = std::pow(2.0 * kEarthRateRadS / o.constancy_sigma, 2);
  // Pooled over all windows, the median of d^2 for adjacent L-sample means / 0.4549 (the
  // median of chi2_1): the variance of d the data show, robust to one disturbed window.
  // It is used where it exceeds the noise model (a vibration the model does not follow).
  std::vector<std::vector<Eigen::Vector3d>> cum(segments.size());
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const Segment& s = segments[i];
    cum[i].assign(s.count + 1, Eigen::Vector3d::Zero());
    for (std::size_t k = 0; k < s.count; ++k) cum[i][k + 1] = cum[i][k] + (rate[s.first + k] - s.mean_measured_rad_s);
  }
  std::map<std::size_t, Eigen::Vector3d> pooled;
  const auto pooled_var = [&](std::size_t L) {
    auto it = pooled.find(L);
    if (it != pooled.end()) return it->second;
    std::array<std::vector<double>, 3> d2;
    const std::size_t stride = std::max<std::size_t>(1, L / 4);
    for (std::size_t i = 0; i < segments.size(); ++i) {
      const auto& c = cum[i];
      for (std::size_t j = 0; j + 2 * L <= segments[i].count; j += stride) {
        const Eigen::Vector3d d = (c[j + 2 * L] - 2.0 * c[j + L] + c[j]) / static_cast<double>(L);
        for (int ch = 0; ch < 3; ++ch) d2[static_cast<std::size_t>(ch)].push_back(d(ch) * d(ch));
      }
    }
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (int ch = 0; ch < 3; ++ch) {
      auto& x = d2[static_cast<std::size_t>(ch)];
      if (x.empty()) continue;
      auto mid = x.begin() + static_cast<std::ptrdiff_t>(x.size() / 2);
      std::nth_element(x.begin(), mid, x.end());
      v(ch) = *mid / 0.454936423119572;
    }
    pooled[L] = v;
    return v;
  };
  std::vector<WindowConstancy> out;
  for (const Segment& s : segments) {
    WindowConstancy w;
    w.step = s.step;
    w.label = s.label;
    const auto mean = [&](std::size_t a, std::size_t len) {
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      for (std::size_t k = s.first + a; k < s.first + a + len; ++k) m += rate[k];
      return Eigen::Vector3d(m / static_cast<double>(len));
    };
    struct Test {
      const char* name;
      std::size_t a, b, len;  // compare [a, a+len) with [b, b+len) (window-relative)
    };
    std::vector<Test> tests;
    const std::size_t n = s.count;
    if (n >= 8) tests.push_back({"halves", 0, n / 2, n / 2});
    if (n / 8 >= 4) {
      tests.push_back({"first eighth", 0, n / 8, n / 8});
      tests.push_back({"last eighth", n - 2 * (n / 8), n - n / 8, n / 8});
    }
    for (const Test& te : tests) {
      const Eigen::Vector3d d = mean(te.b, te.len) - mean(te.a, te.len);
      const Eigen::Vector3d var =
          (2.0 * noise.variance_rad2_s2(static_cast<double>(te.len) * dt)).cwiseMax(pooled_var(te.len));
      for (int ch = 0; ch < 3; ++ch) {
        const double z = std::fabs(d(ch)) / std::sqrt(std::max(var(ch), var_floor));
        if (z > w.worst_z) {
          w.worst_z = z;
          w.worst_test = std::string(te.name) + ", gyro " + kAxis[ch];
        }
      }
    }
    w.constant = !(w.worst_z > o.constancy_sigma);
    if (!w.constant) {
      std::ostringstream msg;
      msg.precision(3);
      msg << "the rate inside the window of step " << s.step + 1 << " ('" << s.label << "', t_s = [" << s.t_begin_s
          << ", " << s.t_end_s << "] s) is not constant: its " << w.worst_test << " differ by " << w.worst_z
          << " sigma of the noise (limit " << o.constancy_sigma
          << "); the window holds a ramp or the table moved. Check the schedule and the time offset (--time-offset-s, "
             "--schedule-offset), or try --segments auto";
      throw InputError(log.path, log.line[s.first], 0, msg.str());
    }
    out.push_back(w);
  }
  return out;
}

}  // namespace imualign::calib
