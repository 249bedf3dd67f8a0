#pragma once
// THEO1 (Howe and Peppler 2003; NIST SP1065 eq. 30) at even averaging factors m (2 <= m <=
// N - 1), tau = 0.75 m tau0:
//   Theo1(m) = 1 / (0.75 (m tau0)^2 (N - m)) sum_{i=0}^{N-m-1} sum_{d=0}^{m/2-1}
//              [(x_i - x_{i-d+m/2}) + (x_{i+m} - x_{i+d+m/2})]^2 / (m/2 - d),
// n = (N - m) m / 2 terms (Stable32's '#'). No bias correction (Stable32 prints it so for
// alpha = 0). O(N m) per tau.
#include <span>
#include <vector>

#include "imualign/noise/deviation.hpp"
#include "imualign/noise/phase.hpp"

namespace imualign::noise {

// One value per m (same order); deviation in the rate unit of the series, tau_s = 0.75 m tau0.
// Throws std::invalid_argument for an odd m or one outside 2..N-1.
std::vector<RawDeviation> theo1(const PhaseSeries& phase, std::span<const long long> ms);

}  // namespace imualign::noise
