#include "imualign/core/residual_check.hpp"

#include <cmath>
#include <sstream>

#include "imualign/core/statistics.hpp"

namespace imualign {

namespace {

const char* const kAxisNames[3] = {"x", "y", "z"};

std::string describe(const ResidualCheck& c, const std::string& channel, const std::string& against) {
  std::ostringstream s;
  s.precision(3);
  if (c.suspect) s << "SUSPECT: ";
  s << "chi2 " << c.chi2 << " for " << c.dof << " degrees of freedom" << channel << ", p = " << c.p_value << ": the residuals are "
    << (c.suspect ? "inconsistent" : "consistent") << " with " << against;
  return s.str();
}

}  // namespace

void note_suspect(std::vector<std::string>& notes, const ResidualCheck& check, const std::string& advice) {
  std::erase_if(notes, [](const std::string& s) { return s.rfind("SUSPECT:", 0) == 0; });
  if (check.suspect) notes.push_back(check.summary + "; " + advice);
}

ResidualCheck untested_check(const std::string& why) {
  ResidualCheck c;
  c.summary = "not tested: " + why;
  return c;
}

ResidualCheck chi2_check(double chi2, int dof, double suspect_p_value, const std::string& against) {
  if (dof <= 0) return untested_check("no redundancy (as many parameters as measurements)");
  ResidualCheck c;
  c.tested = true;
  c.chi2 = chi2;
  c.dof = dof;
  // A NaN, infinite or negative chi2 means a broken fit: p = 0 (suspect unless the threshold is 0).
  c.p_value = std::isfinite(chi2) && chi2 >= 0 ? chi2_sf(chi2, dof) : 0.0;
  c.suspect = c.p_value < suspect_p_value;
  c.summary = describe(c, "", against);
  return c;
}

ResidualCheck chi2_check_per_axis(const Eigen::Vector3d& chi2, int dof, double suspect_p_value, const std::string& against) {
  if (dof <= 0) return untested_check("no redundancy (as many parameters as measurements)");
  ResidualCheck worst;
  for (int i = 0; i < 3; ++i) {
    ResidualCheck c = chi2_check(chi2(i), dof, suspect_p_value, against);
    if (i == 0 || c.p_value < worst.p_value) {
      worst = c;
      worst.summary = describe(c, std::string(" on axis ") + kAxisNames[i], against);
    }
  }
  return worst;
}

}  // namespace imualign
