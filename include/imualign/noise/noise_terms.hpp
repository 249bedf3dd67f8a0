#pragma once
// IEEE Std 952 noise terms from an Allan deviation curve (docs/math.md section 4):
//
//   sigma^2(tau) = 3 Q^2 / tau^2 + N^2 / tau + (2 ln 2 / pi) B^2 + K^2 tau / 3 + R^2 tau^2 / 2
//
// fitted to the curve's variances by non-negative weighted least squares (every subset of
// the five terms is solved and the best non-negative one kept), each point weighted by the
// inverse of its variance's variance 2 sigma^4 / edf, with sigma^2 from the model of the
// previous pass (iteratively reweighted, so points that fell low by chance do not pull the
// fit). Term uncertainties come from the weighted normal matrix, inflated by the reduced
// chi-squared when it exceeds 1 (neighbouring overlapping points are correlated, so these
// are lower bounds). Plus the classic slope read-outs for comparison.
//
// Units follow the curve's rate unit u (rad/s for gyros, m/s^2 for accelerometers):
// Q [u s], N [u sqrt(s)], B [u], K [u / sqrt(s)], R [u / s].
#include <optional>

#include "imualign/noise/allan.hpp"

namespace imualign::noise {

struct NoiseTerm {
  double value = 0.0;  // >= 0
  double sigma = 0.0;  // 1-sigma uncertainty; 0 when the term sits at its bound (value 0)
  bool at_bound = true;
};

struct NoiseTerms {
  NoiseTerm Q;  // quantisation (angle / velocity), slope -1
  NoiseTerm N;  // angle / velocity random walk, slope -1/2
  NoiseTerm B;  // bias instability, slope 0 (floor 0.664 B)
  NoiseTerm K;  // rate random walk, slope +1/2
  NoiseTerm R;  // rate ramp, slope +1
  double reduced_chi2 = 0.0;
  int points = 0;
};

struct NoiseFitOptions {
  double min_tau_s = 0.0;  // fit only points with min_tau_s <= tau <= max_tau_s
  double max_tau_s = 1e300;
  bool fit_quantization = true;
  bool fit_rate_ramp = true;
  int iterations = 5;  // reweighting passes
};

// Throws std::invalid_argument for estimators other than ADEV, OADEV and TOTDEV (the model
// is that of the Allan variance) or fewer than 2 usable points.
NoiseTerms fit_noise_terms(const AllanCurve& curve, const NoiseFitOptions& options = {});

// The model's Allan deviation at tau.
double model_deviation(const NoiseTerms& terms, double tau_s);

// Classic read-outs: N is the -1/2 line through the point whose local log-log slope is
// closest to -1/2, read at tau = 1 s; K the +1/2 line through the point closest to +1/2,
// read at tau = 3 s; B the curve minimum / 0.664 (= sqrt(2 ln 2 / pi)). A read-out is empty
// when no point's slope is within 0.25 of the line's.
struct SlopeReadouts {
  std::optional<double> N;
  std::optional<double> K;
  std::optional<double> B;
  double tau_at_minimum_s = 0.0;
};
SlopeReadouts slope_readouts(const AllanCurve& curve);

}  // namespace imualign::noise
