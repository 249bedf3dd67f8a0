#pragma once
// Dominant power-law noise type at one averaging time, the way Stable32 picks it for its
// automatic confidence intervals:
//  - with at least 30 rate averages (N - 1) / m at that tau (30 decimated phase points are
//    29 averages, not enough): the lag-1 autocorrelation method (W. J. Riley and
//    C. A. Greenhall, "Power law noise identification using the lag 1 autocorrelation",
//    EFTF 2004): difference the decimated series until delta = r1 / (1 + r1) < 0.25, then
//    alpha = -2 (delta + d) (+2 for phase data);
//  - with fewer: the B1 bias ratio (Barnes; Howe, Beard, Greenhall and Riley, PTTI 2000,
//    tables 3-4), standard variance over Allan variance of the tau-averages compared with
//    its expected value per noise type (boundaries at geometric means), with the R(n)
//    ratio MVAR/AVAR separating white from flicker phase (every estimator, as Stable32);
//  - with fewer than 8 averages (10 for ADEV and HDEV): the previous tau's type carried forward.
#include <span>
#include <string_view>
#include <vector>

#include "imualign/noise/estimator.hpp"
#include "imualign/noise/phase.hpp"

namespace imualign::noise {

struct NoiseId {
  int alpha = 0;               // rounded noise type, clamped to what the estimator converges for
  double alpha_estimate = 0;   // lag-1 estimate before rounding (NaN for B1)
  std::string_view method;     // "acf", "b1", "carried" (previous tau's type) or "default"
};

// `type` is the kind of the original samples (it decides decimation vs averaging, as
// Stable32 does). m must leave at least 2 rate averages at tau (throws std::invalid_argument).
// With fewer than 8 averages at tau the type cannot be identified: `previous` (the result
// at the preceding tau of the curve) is carried forward, white rate noise (alpha 0) without.
NoiseId identify_noise(const PhaseSeries& phase, DataType type, Estimator e, long long m,
                       const NoiseId* previous = nullptr);
// A whole curve in the order of `ms`, each tau carrying its predecessor forward (Stable32).
std::vector<NoiseId> identify_noise(const PhaseSeries& phase, DataType type, Estimator e, std::span<const long long> ms);

}  // namespace imualign::noise
