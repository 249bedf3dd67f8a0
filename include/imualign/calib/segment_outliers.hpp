#pragma once
// Robust segment statistics (issue 12, item 3): a glitch sample (a spike, a corrupted
// word) inside a segment is found against the segment's own noise and left out of its
// mean, so that one bad sample cannot move M. A sample is compared with the median of its
// eight neighbours inside the segment (four each side, fewer at the edges), which follows
// any motion slower than a few samples, so that a real change of rate is never taken for
// glitches (the constancy check catches it instead); the noise is the segment's
// per-sample white noise sigma from the median absolute first difference / (0.6745 sqrt 2),
// and x - median has sigma * sqrt(1 + pi / 16). A sample more than threshold_sigma of that
// from the median on any axis is rejected (all three axes of the sample). Up to four
// adjacent glitch samples are found. With Gaussian noise the false rejection rate per
// sample and axis is 2 Phi(-threshold): 2e-9 at the default 6 sigma.
#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "imualign/calib/segment.hpp"
#include "imualign/io/gyro_log.hpp"

namespace imualign::calib {

struct OutlierOptions {
  bool enabled = true;
  double threshold_sigma = 6.0;  // rejection threshold, in sigma of the segment's noise
  // More rejected samples than this fraction of a window is not a glitch but a disturbed
  // window: segmentation refuses it (InputError naming the step).
  double max_fraction = 0.01;
};

struct OutlierReport {
  std::vector<std::size_t> per_segment;  // rejected samples, in segment order
  std::vector<std::size_t> rejected;     // log indices of the rejected samples
  std::size_t total = 0;
  double threshold_sigma = 6.0;
};

// Sets each segment's `outliers` and mean_measured (the mean over the kept samples).
OutlierReport reject_segment_outliers(const io::GyroLog& log, std::vector<Segment>& segments,
                                      const OutlierOptions& options = {});

// The log's rates with each rejected sample replaced by the median of its neighbours (for
// the noise estimate and the constancy checks).
std::vector<Eigen::Vector3d> cleaned_rates(const io::GyroLog& log, const OutlierReport& report);

}  // namespace imualign::calib
