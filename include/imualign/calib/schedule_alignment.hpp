#pragma once
// The time axis of a rate-table log against its schedule (issue 12, item 1). Before the
// schedule's windows are cut from a log, the log is made to show where the schedule is:
//  - align_schedule() fits the commanded rate profile (sim::TableMotion, ramps included)
//    to the measured rates, g(t) = M c(t - t0 - tau) + b with M and b free (so any
//    mounting and scale error is allowed for) and the offset tau found by a scan of the
//    whole range in which the windows fit in the log, then Gauss-Newton. Each ramp of the
//    schedule gives its own offset tau_j with sigma_j from the per-sample noise (robust,
//    from first differences); their spread says whether the ramps are where the schedule
//    says (one common offset) and inflates sigma(tau) when they scatter more than noise.
//  - check_window_constancy() tests, after the cut, that the rate inside each window is
//    constant: the means of the window's halves and of its first and last eighths against
//    the piece next to them, each against the noise the segments' (robust) noise fit
//    predicts for that length, sigma^2 = 2 sigma_A^2(L) (never from the window's own
//    scatter about its mean, which a ramp would inflate).
// A window edge that is epsilon late slides epsilon into the ramp down and biases the
// window mean by accel * epsilon^2 / (2 T); the tolerance for the offset is the epsilon
// at which that bias reaches impact_fraction of the mean's white-noise sigma.
#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "imualign/calib/segment.hpp"
#include "imualign/calib/segment_noise.hpp"
#include "imualign/io/gyro_log.hpp"
#include "imualign/sim/schedule.hpp"

namespace imualign::calib {

enum class ScheduleOffsetMode {
  kAuto,   // use the offset found when it is significant (default); refuse when it cannot be determined
  kFixed,  // use fixed_offset_s (0: the nominal start as given); refuse when the log shows another offset
};

struct ScheduleAlignmentOptions {
  ScheduleOffsetMode mode = ScheduleOffsetMode::kAuto;
  double fixed_offset_s = 0.0;     // kFixed: schedule t = 0 at log time nominal + this
  double significance_sigma = 3.0; // |found| above this many sigma is a significant offset
  // Another minimum of the fit (e.g. one period of a repetitive schedule away) whose
  // chi-squared exceeds the best by less than this makes the offset ambiguous.
  double ambiguity_chi2 = 25.0;
  // Tolerance: a window-edge error that biases a window mean by at most this fraction of
  // the mean's white-noise sigma is harmless.
  double impact_fraction = 0.1;
  // A ramp whose own offset lies more than max(ramp_sigma * sigma_j, tolerance) from the
  // common offset is not where the schedule says.
  double ramp_sigma = 5.0;
  // check_window_constancy: largest |z| accepted on any of a window's tests.
  double constancy_sigma = 5.0;
};

struct RampOffset {
  int step = -1;            // schedule step (0-based)
  bool up = true;           // ramp up to the step's rate (false: down to rest)
  double t_schedule_s = 0;  // start of the ramp in schedule time
  double offset_s = 0.0;    // this ramp's own offset (same convention as found_offset_s)
  double sigma_s = 0.0;     // its 1 sigma from the per-sample noise
};

struct ScheduleAlignment {
  bool checked = false;            // false: not run (automatic segmentation finds its own windows)
  double nominal_start_s = 0.0;    // log time of schedule t = 0 as given (--time-offset-s or the first time stamp)
  double found_offset_s = 0.0;     // the log shows schedule t = 0 at log time nominal_start_s + found_offset_s
  double sigma_offset_s = std::numeric_limits<double>::infinity();  // its 1 sigma
  double applied_offset_s = 0.0;   // the correction used for the windows
  double tolerance_s = 0.0;        // largest harmless window-edge error (see above)
  bool determined = false;         // unique, converged and 3 sigma <= tolerance
  bool significant = false;        // |found - asserted| beyond significance_sigma sigma (and the tolerance in kFixed)
  std::string mode;                // "auto" or "fixed"
  double rival_offset_s = std::numeric_limits<double>::quiet_NaN();  // best other minimum, if any
  double rival_delta_chi2 = std::numeric_limits<double>::infinity();
  std::vector<RampOffset> ramps;   // per ramp inside the log
  double ramp_chi2 = 0.0;          // sum ((tau_j - tau) / sigma_j)^2
  int ramp_dof = 0;
  std::string summary;             // one line for people
};

// nominal_start_s: the log time at which the schedule starts as given. Throws InputError
// (exit 1) when the offset cannot be determined (kAuto), when the ramps do not share one
// offset, or when a kFixed offset disagrees with the log. A log too short for the windows
// at every offset returns checked = false (segmentation then names the missing window).
ScheduleAlignment align_schedule(const io::GyroLog& log, const sim::RateTableSchedule& schedule, double nominal_start_s,
                                 const ScheduleAlignmentOptions& options = {});

struct WindowConstancy {
  int step = -1;
  std::string label;
  double worst_z = 0.0;    // largest |z| over the window's tests and axes
  std::string worst_test;  // e.g. "halves, gyro y"
  bool constant = true;
};

// rate_rad_s: the log's rates with rejected outliers replaced (see segment_outliers.hpp).
// Throws InputError naming the first window that is not constant, with what to do.
std::vector<WindowConstancy> check_window_constancy(const io::GyroLog& log, const std::vector<Eigen::Vector3d>& rate_rad_s,
                                                    const std::vector<Segment>& segments, const SegmentNoiseFit& noise,
                                                    const ScheduleAlignmentOptions& options = {});

}  // namespace imualign::calib
