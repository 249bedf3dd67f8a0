#pragma once
// Central-difference Jacobian of a function of a fixed-size vector (the num_diff habit of
// Sophus): column c is (f(x + h e_c) - f(x - h e_c)) / (2 h), h = 1e-7 max(1, |x_c|). `f`
// returns a fixed-size Eigen column vector; a scalar function returns a 1-vector.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace imualign {

template <int N, class F>
auto central_difference_jacobian(const F& f, const Eigen::Matrix<double, N, 1>& x) {
  using Value = decltype(f(x));
  Eigen::Matrix<double, Value::RowsAtCompileTime, N> J;
  for (int c = 0; c < N; ++c) {
    const double h = 1e-7 * std::max(1.0, std::fabs(x(c)));
    Eigen::Matrix<double, N, 1> xp = x, xm = x;
    xp(c) += h;
    xm(c) -= h;
    J.col(c) = (f(xp) - f(xm)) / (2.0 * h);
  }
  return J;
}

}  // namespace imualign
