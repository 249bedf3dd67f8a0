#pragma once
// The modified total deviations of the Stable32 family (issue 13 item 3):
//  - MTOTDEV (NIST SP1065 eq. 27; Howe and Vernotte 1999): for each of the N - 3m + 1
//    subsequences of 3m phase points, remove the linear trend whose slope is the difference
//    of the means of its first and last halves over their distance, extend it at both ends
//    by its mirror image (9m points), and average the squared modified second differences
//    of its 6m m-point cluster sums; MTOTVAR = mean over subsequences / (2 tau^2).
//  - TTOTDEV = tau / sqrt(3) MTOTDEV (SP1065 eq. 28, with tau^2 / 3 on the variance), a
//    time (angle) deviation.
// Cost O(N m) per tau. No bias correction is applied here (Stable32 1.60 prints them so);
// Stable32 1.53 divided the variance by mtotvar_bias(alpha).
#include <span>
#include <vector>

#include "imualign/noise/deviation.hpp"
#include "imualign/noise/phase.hpp"

namespace imualign::noise {

// Largest m with one subsequence: floor(N / 3).
long long mtotdev_max_m(long long phase_points);

// E[MTOTVAR] / MVAR per noise type (Howe and Vernotte; SP1065 section 5.2.12): 0.94 white
// phase, 0.83 flicker phase, 0.73 white rate, 0.70 flicker rate, 0.69 random-walk rate
// (alpha 2 .. -2). Also for TTOTVAR. Throws std::invalid_argument outside -2..2.
double mtotvar_bias(int alpha);

// One value per m (same order), n = N - 3m + 1; deviations in the rate unit (MTOTDEV) or the
// angle unit (TTOTDEV) of the series. Throws std::invalid_argument for m outside 1..N/3.
std::vector<RawDeviation> mtotdev(const PhaseSeries& phase, std::span<const long long> ms);
std::vector<RawDeviation> ttotdev(const PhaseSeries& phase, std::span<const long long> ms);

// HTOTDEV (Howe, Beard, Greenhall, Riley, PTTI 2000; SP1065 section 5.2.14): the MTOTDEV
// construction applied to the N - 1 rates y (each 3m-point rate subsequence loses its
// half-average linear trend and is mirrored at both ends to 9m points), HTOTVAR = mean over
// the N - 3m subsequences of (1/6) <(ybar1 - 2 ybar2 + ybar3)^2> over their 6m positions;
// m = 1 is the overlapping Hadamard deviation (n = N - 3). Without bias correction; with it,
// divide the variance by htotvar_bias(alpha) (what Stable32 does by default, from m = 2).
std::vector<RawDeviation> htotdev(const PhaseSeries& phase, std::span<const long long> ms);
long long htotdev_max_m(long long phase_points);  // floor((N - 1) / 3)
// E[HTOTVAR] / HVAR: 0.995 white rate, 0.851 flicker rate, 0.771 random-walk rate, 0.717
// flicker walk, 0.679 random run (alpha 0 .. -4); 1 for phase noise (alpha 1, 2).
double htotvar_bias(int alpha);

}  // namespace imualign::noise
