#include "imualign/noise/noise_terms.hpp"

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "imualign/noise/edf.hpp"

namespace imualign::noise {

namespace {

constexpr int kTerms = 5;
const double kFlicker = 2.0 * std::numbers::ln2 / std::numbers::pi;  // B^2 coefficient, IEEE 952

// Basis of the model in the squared terms c = (Q^2, N^2, B^2, K^2, R^2) (docs/math.md E54).
std::array<double, kTerms> basis(double tau) {
  return {3.0 / (tau * tau), 1.0 / tau, kFlicker, tau / 3.0, tau * tau / 2.0};
}

}  // namespace

double model_deviation(const NoiseTerms& t, double tau_s) {
  const auto b = basis(tau_s);
  const double c[kTerms] = {t.Q.value * t.Q.value, t.N.value * t.N.value, t.B.value * t.B.value,
                            t.K.value * t.K.value, t.R.value * t.R.value};
  double v = 0;
  for (int j = 0; j < kTerms; ++j) v += b[j] * c[j];
  return std::sqrt(v);
}

NoiseTerms fit_noise_terms(const AllanCurve& curve, const NoiseFitOptions& o) {
  if (curve.estimator != Estimator::kAdev && curve.estimator != Estimator::kOadev &&
      curve.estimator != Estimator::kTotdev) {
    throw std::invalid_argument("noise terms: the IEEE 952 model is that of the Allan variance; use adev, oadev or totdev, not " +
                                std::string(name(curve.estimator)));
  }
  std::vector<double> tau, var, edf;
  for (const auto& p : curve.points) {
    if (p.tau_s < o.min_tau_s || p.tau_s > o.max_tau_s || !(p.dev > 0)) continue;
    tau.push_back(p.tau_s);
    var.push_back(p.dev * p.dev);
    const long long np = curve.type == DataType::kRate ? curve.samples + 1 : curve.samples;
    edf.push_back(p.edf > 0 ? p.edf : equivalent_dof(curve.estimator, {0, p.m, np}));
  }
  const int n = static_cast<int>(tau.size());
  if (n < 2) throw std::invalid_argument("noise terms: need at least 2 curve points in the fit range");
  const bool use[kTerms] = {o.fit_quantization, true, true, true, o.fit_rate_ramp};

  Eigen::MatrixXd A(n, kTerms);
  for (int i = 0; i < n; ++i) {
    const auto b = basis(tau[static_cast<std::size_t>(i)]);
    for (int j = 0; j < kTerms; ++j) A(i, j) = b[j];
  }
  Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(var.data(), n);
  Eigen::VectorXd model = y;  // first pass: weights from the measured variances
  Eigen::VectorXd best_c = Eigen::VectorXd::Zero(kTerms);
  unsigned best_mask = 0;
  double best_cost = 0;
  for (int iter = 0; iter < std::max(1, o.iterations); ++iter) {
    // Row weights 1 / sd(sigma^2) = sqrt(edf / 2) / model.
    Eigen::VectorXd w(n);
    for (int i = 0; i < n; ++i) w(i) = std::sqrt(edf[static_cast<std::size_t>(i)] / 2.0) / model(i);
    const Eigen::MatrixXd Aw = w.asDiagonal() * A;
    const Eigen::VectorXd yw = w.cwiseProduct(y);
    best_cost = std::numeric_limits<double>::infinity();
    for (unsigned mask = 1; mask < (1u << kTerms); ++mask) {
      std::vector<int> cols;
      bool allowed = true;
      for (int j = 0; j < kTerms; ++j) {
        if (mask & (1u << j)) {
          if (!use[j]) allowed = false;
          cols.push_back(j);
        }
      }
      if (!allowed || static_cast<int>(cols.size()) > n) continue;
      Eigen::MatrixXd S(n, static_cast<int>(cols.size()));
      Eigen::VectorXd scale(static_cast<int>(cols.size()));
      for (int k = 0; k < static_cast<int>(cols.size()); ++k) {
        scale(k) = Aw.col(cols[static_cast<std::size_t>(k)]).norm();
        S.col(k) = Aw.col(cols[static_cast<std::size_t>(k)]) / scale(k);
      }
      const Eigen::VectorXd z = S.colPivHouseholderQr().solve(yw);
      if ((z.array() < 0).any() || !z.allFinite()) continue;
      const double cost = (S * z - yw).squaredNorm();
      if (cost < best_cost) {
        best_cost = cost;
        best_mask = mask;
        best_c.setZero();
        for (int k = 0; k < static_cast<int>(cols.size()); ++k) best_c(cols[static_cast<std::size_t>(k)]) = z(k) / scale(k);
      }
    }
    if (!std::isfinite(best_cost)) throw std::invalid_argument("noise terms: no non-negative fit found");
    model = A * best_c;
    for (int i = 0; i < n; ++i) model(i) = std::max(model(i), 1e-300);
  }
  // Covariance of the free terms from the final weighted normal matrix.
  Eigen::VectorXd w(n);
  for (int i = 0; i < n; ++i) w(i) = std::sqrt(edf[static_cast<std::size_t>(i)] / 2.0) / model(i);
  std::vector<int> cols;
  for (int j = 0; j < kTerms; ++j)
    if (best_mask & (1u << j)) cols.push_back(j);
  Eigen::MatrixXd S(n, static_cast<int>(cols.size()));
  for (int k = 0; k < static_cast<int>(cols.size()); ++k) S.col(k) = w.asDiagonal() * A.col(cols[static_cast<std::size_t>(k)]);
  const int dof = n - static_cast<int>(cols.size());
  NoiseTerms t;
  t.points = n;
  t.reduced_chi2 = dof > 0 ? best_cost / dof : 0.0;
  const double inflate = std::max(1.0, t.reduced_chi2);
  const Eigen::MatrixXd cov = (S.transpose() * S).inverse() * inflate;
  NoiseTerm* out[kTerms] = {&t.Q, &t.N, &t.B, &t.K, &t.R};
  for (int k = 0; k < static_cast<int>(cols.size()); ++k) {
    const int j = cols[static_cast<std::size_t>(k)];
    const double c = best_c(j);
    out[j]->value = std::sqrt(c);
    out[j]->sigma = c > 0 ? std::sqrt(cov(k, k)) / (2.0 * std::sqrt(c)) : 0.0;  // d sqrt(c) = dc / (2 sqrt(c))
    out[j]->at_bound = !(c > 0);
  }
  return t;
}

SlopeReadouts slope_readouts(const AllanCurve& curve) {
  SlopeReadouts r;
  const auto& p = curve.points;
  if (p.empty()) return r;
  std::size_t imin = 0;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (p[i].dev < p[imin].dev) imin = i;
  r.B = p[imin].dev / std::sqrt(kFlicker);
  r.tau_at_minimum_s = p[imin].tau_s;
  // Local slope by central differences in log-log.
  double best_n = 0.25, best_k = 0.25;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 < p.size() ? i + 1 : i;
    if (a == b || !(p[a].dev > 0) || !(p[b].dev > 0)) continue;
    const double slope = std::log(p[b].dev / p[a].dev) / std::log(p[b].tau_s / p[a].tau_s);
    if (std::fabs(slope + 0.5) < best_n) {
      best_n = std::fabs(slope + 0.5);
      r.N = p[i].dev * std::sqrt(p[i].tau_s);  // sigma = N / sqrt(tau), read at tau = 1 s
    }
    if (std::fabs(slope - 0.5) < best_k) {
      best_k = std::fabs(slope - 0.5);
      r.K = p[i].dev * std::sqrt(3.0 / p[i].tau_s);  // sigma = K sqrt(tau / 3), read at tau = 3 s
    }
  }
  return r;
}

}  // namespace imualign::noise
