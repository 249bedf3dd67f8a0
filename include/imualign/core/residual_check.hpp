#pragma once
// Residual check of an estimate (docs/trust.md, "Numerical honesty"): do the residuals of
// the fit agree with the noise they must carry? With residuals r_k normalised by the
// 1-sigma s_k predicted from the sensor noise before the fit (never from the residuals
// themselves), chi2 = sum (r_k / s_k)^2 follows a chi-squared law with dof = residuals -
// parameters when the model and the noise are right. A p-value P(chi2_dof > chi2) below
// the threshold means the data hold an error the model does not describe (a disturbed
// segment, a wrong reference, an unmodelled sensor error): the estimate is SUSPECT.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace imualign {

// Default threshold: on consistent data one test in a thousand fails (a per-axis check runs
// three tests, so about three results in a thousand are flagged).
inline constexpr double kDefaultSuspectPValue = 1e-3;

struct ResidualCheck {
  bool tested = false;   // false: no noise level known before the fit, or no redundancy (dof 0)
  double chi2 = 0.0;     // of the worst axis for per-axis checks
  int dof = 0;
  double p_value = 1.0;  // P(chi2_dof > chi2); 1 when not tested
  bool suspect = false;  // tested and p_value < the threshold
  std::string summary;   // one line for people: what was compared and the outcome, or why untested
};

// One chi-squared test. `against` says what the residuals were normalised by, e.g. "the
// gyro angle random walk". dof <= 0 gives an untested check.
ResidualCheck chi2_check(double chi2, int dof, double suspect_p_value, const std::string& against);

// Three channels tested separately (each with dof degrees of freedom); the result carries
// the channel with the smallest p-value and is suspect when any channel is.
ResidualCheck chi2_check_per_axis(const Eigen::Vector3d& chi2, int dof, double suspect_p_value,
                                  const std::string& against);

// A check that could not run, and why (shown to the user).
ResidualCheck untested_check(const std::string& why);

// Keeps the result's notes in step with its check: removes an earlier "SUSPECT: ..." note
// and, when the check is suspect, adds its summary followed by "; " and `advice` (what to
// look at or change).
void note_suspect(std::vector<std::string>& notes, const ResidualCheck& check, const std::string& advice);

}  // namespace imualign
