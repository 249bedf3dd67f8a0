#pragma once
// Coverage of reported 1-sigma uncertainties, per parameter block (issue 18): the mean of
// z^2 = ((estimate - truth) / sigma)^2 over the seeds must be near 1 for each block on its
// own (a pooled mean lets one block's sigma be off by x10 while the others hide it). A
// sigma that is <= 0 or not finite is a failure, never skipped, and the number of entries
// is asserted so nothing drops out silently.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <string>

namespace imualign::test {

struct ZBlock {
  std::string name;
  double sum = 0.0;
  int n = 0;
  int invalid = 0;  // entries whose sigma was <= 0 or NaN
  explicit ZBlock(std::string block) : name(std::move(block)) {}
  void add(double est, double truth, double sigma) {
    if (!(sigma > 0.0) || !std::isfinite(sigma)) {
      ++invalid;
      return;
    }
    sum += std::pow((est - truth) / sigma, 2);
    ++n;
  }
  void add(const Eigen::MatrixXd& est, const Eigen::MatrixXd& truth, const Eigen::MatrixXd& sigma) {
    for (Eigen::Index i = 0; i < est.size(); ++i) add(est(i), truth(i), sigma(i));
  }
  double mean() const { return n ? sum / n : 0.0; }
};

// Bounds lo..hi on the block's mean z^2, and exactly `expected` valid entries.
inline void expect_coverage(const ZBlock& z, int expected, double lo, double hi) {
  std::printf("coverage %-10s mean z^2 %.3f over %d entries\n", z.name.c_str(), z.mean(), z.n);
  EXPECT_EQ(z.invalid, 0) << z.name << ": entries with sigma <= 0 or NaN";
  EXPECT_EQ(z.n, expected) << z.name;
  EXPECT_GT(z.mean(), lo) << z.name << ": sigma too large";
  EXPECT_LT(z.mean(), hi) << z.name << ": sigma too small";
}

}  // namespace imualign::test
