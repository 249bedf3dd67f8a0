#pragma once
// Noise of a segment mean, from the log itself. Within every segment the overlapping Allan
// variance (docs/math.md section 4) is computed at cluster sizes 1, 2, 4, ... up to a quarter of the
// segment; the segments are pooled per channel, and the model
//   sigma^2(tau) = q / tau^2 + w / tau + f + r * tau        (q, w, f, r >= 0)
// (quantisation, white rate noise, bias-instability floor, rate random walk) is fitted to
// the pooled curve. A segment of length T then gets noise variance sigma^2(T): the Allan
// variance is half the mean square difference of two adjacent T-averages, which is what
// the calibration contrasts (the common part goes into the bias).
#include <Eigen/Core>
#include <vector>

#include "imualign/calib/segment.hpp"

namespace imualign::calib {

struct SegmentNoiseFit {
  // Per channel (x, y, z): coefficients of the model above, SI (rad^2/s^2 times powers of s).
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  int points = 0;  // cluster sizes used in the fit

  Eigen::Vector3d variance_rad2_s2(double tau_s) const {
    return q / (tau_s * tau_s) + w / tau_s + f + r * tau_s;
  }
};

// rate_rad_s: the whole log's samples; segments index into it. Needs segments of at
// least 8 samples; returns an all-zero fit for noise-free data.
// robust: the Allan variance at each cluster size is the median of the pooled squared
// differences / (2 * 0.4549) (the median of chi-squared with 1 dof) instead of their
// mean, so that a ramp or a step inside one window, or a glitch, which disturbs a
// minority of the differences, does not pass for noise (issue 12).
SegmentNoiseFit fit_segment_noise(const std::vector<Eigen::Vector3d>& rate_rad_s, const std::vector<Segment>& segments,
                                  double sample_interval_s, bool robust = false);

// The same model from known noise terms (IEEE 952, docs/math.md section 4): quantisation Q (rad),
// angle random walk N (rad/sqrt(s)), bias instability B (rad/s), rate random walk
// K (rad/s/sqrt(s)): q = 3 Q^2, w = N^2, f = (2 ln 2 / pi) B^2, r = K^2 / 3; equal on all axes.
SegmentNoiseFit noise_fit_from_terms(double quantization_rad, double arw_rad_rts, double bias_instability_rad_s,
                                     double rrw_rad_s_rts);

// Sets each segment's noise_var_rad2_s2 to the fit's variance at its length.
void assign_segment_noise(const SegmentNoiseFit& fit, double sample_interval_s, std::vector<Segment>& segments);

}  // namespace imualign::calib
