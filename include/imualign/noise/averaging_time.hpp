#pragma once
// How long to average for a given rms level: the shortest tau at which the deviation is at
// or below the target (docs/math.md section 4 and worked case 3: ARW 0.3 deg/sqrt(h) gives 56.9 deg/h
// at tau = 0.1 s, below a 62.8 deg/h target).
#include <optional>

#include "imualign/noise/allan.hpp"
#include "imualign/noise/noise_terms.hpp"

namespace imualign::noise {

struct AveragingTime {
  double tau_s = 0.0;       // where the curve crosses the target (log-log interpolation)
  double grid_tau_s = 0.0;  // the shortest whole number of samples at or after it
  double dev_at_grid = 0.0; // deviation there
};

// From the measured curve: the first crossing below `target` between two curve points
// (or the first point if it is already below). Empty when the curve never gets there.
std::optional<AveragingTime> averaging_time(const AllanCurve& curve, double target);

// From fitted terms: the smallest tau >= tau0_s where the model is at or below `target`,
// searched up to max_tau_s. Empty when the model stays above.
std::optional<AveragingTime> averaging_time(const NoiseTerms& terms, double target, double tau0_s, double max_tau_s);

}  // namespace imualign::noise
