// Issue 11's battery: every calibration method, one path. Simulate with known truth,
// calibrate, write the version-3 file, read it back, apply it (io::correct_imu_log, what
// `imualign apply` runs) to simulated noise-free samples of known true rates and specific
// forces, and check that the corrected values equal the truth within the sigma the file
// reports: per sample and axis |corrected - true| <= 5 sigma_e + 1e-9, where sigma_e is
// the first-order propagation of the file's covariance of (M, b) through
// e(M, b) = M^-1 (M_true x + b_true - b) - x (numerical Jacobian). Seeded noise.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>

#include "imu_sim.hpp"
#include "imualign/calib/accel_static.hpp"
#include "imualign/calib/angle_method.hpp"
#include "imualign/calib/field_calibration.hpp"
#include "imualign/calib/rate_table.hpp"
#include "imualign/calib/rigid_alignment.hpp"
#include "imualign/core/decomposition.hpp"
#include "imualign/io/calibration_file.hpp"
#include "imualign/io/correct_log.hpp"
#include "imualign/io/json.hpp"
#include "temp_dir.hpp"

using namespace imualign;

namespace {

struct Case {
  std::string name;
  ImuCalibration calibration;
  std::optional<TriadModel> gyro_truth;   // bias rad/s
  std::optional<TriadModel> accel_truth;  // bias m/s^2 (in b_rad_s)
  Eigen::Matrix3d K_ga_truth = Eigen::Matrix3d::Zero();  // rad/s per m/s^2
};

Eigen::Vector3d noise3(std::mt19937_64& rng, double s) {
  std::normal_distribution<double> n(0.0, s);
  const double x = n(rng), y = n(rng), z = n(rng);
  return Eigen::Vector3d(x, y, z);
}

TriadModel accel_truth_model() {
  Eigen::Matrix3d TK;
  TK << 1.012, -0.004 * 0.991, 0.006 * 1.004, 0, 0.991, -0.003 * 1.004, 0, 0, 1.004;  // upper triangular: the LS frame
  TriadModel m;
  m.M = TK.inverse();
  m.b_rad_s = Eigen::Vector3d(0.12, -0.08, 0.05);  // m/s^2
  return m;
}

Case rate_table_case(calib::RateTableMethod method) {
  const TriadModel truth = test::general_gyro();
  std::mt19937_64 rng(11);
  const double w = 100.0 * M_PI / 180.0, sigma = 2e-5;
  std::vector<calib::Segment> segs;
  const std::vector<Eigen::Vector3d> rates = {w * Eigen::Vector3d::UnitX(), -w * Eigen::Vector3d::UnitX(),
                                              w * Eigen::Vector3d::UnitY(), -w * Eigen::Vector3d::UnitY(),
                                              w * Eigen::Vector3d::UnitZ(), -w * Eigen::Vector3d::UnitZ(),
                                              Eigen::Vector3d::Zero()};
  for (std::size_t k = 0; k < rates.size(); ++k) {
    calib::Segment s;
    s.step = static_cast<int>(k);
    s.label = "step " + std::to_string(k);
    s.count = 1000;
    s.t_begin_s = 10.0 * static_cast<double>(k);
    s.t_end_s = s.t_begin_s + 5.0;
    s.omega_global_rad_s = rates[k];
    s.mean_measured_rad_s = truth.measure(rates[k]) + noise3(rng, sigma);
    s.noise_var_rad2_s2 = Eigen::Vector3d::Constant(sigma * sigma);
    segs.push_back(s);
  }
  calib::RateTableOptions o;
  o.method = method;
  Case c{std::string("rate_table_") + calib::method_name(method), {}, truth, std::nullopt};
  c.calibration.gyro = calib::calibrate_rate_table(segs, o).estimate;
  return c;
}

Case angle_case() {
  const TriadModel truth = test::general_gyro();
  std::mt19937_64 rng(12);
  std::vector<calib::AngleRotation> rot;
  const double arw = 1e-4;  // rad/sqrt(s)
  int k = 0;
  const std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d(1, 0, 0),  Eigen::Vector3d(0, 1, 0),  Eigen::Vector3d(0, 0, 1),
                                             Eigen::Vector3d(-1, 0, 0), Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0, 0, -1)};
  for (const Eigen::Vector3d& axis : axes) {
    calib::AngleRotation r;
    r.label = "turn " + std::to_string(k);
    r.t_begin_s = 10.0 * k;
    r.t_end_s = r.t_begin_s + 4.0 + k;  // lengths differ: the bias is told from M
    r.reference_rad = axis * M_PI;
    r.noise_var_rad2 = Eigen::Vector3d::Constant(arw * arw * r.duration_s());
    r.integrated_rad = truth.M * r.reference_rad + truth.b_rad_s * r.duration_s() + noise3(rng, arw * std::sqrt(r.duration_s()));
    rot.push_back(r);
    ++k;
  }
  calib::AngleMethodOptions o;
  o.estimate_bias = true;
  Case c{"angle", {}, truth, std::nullopt};
  c.calibration.gyro = calib::calibrate_angles(rot, o).estimate;
  return c;
}

Case rigid_case() {
  TriadModel truth;
  truth.M = rotation_from_vector(Eigen::Vector3d(0.02, -0.01, 0.03));
  std::mt19937_64 rng(13);
  const double sigma = 1e-4;
  std::vector<calib::VectorObservation> obs;
  const std::vector<Eigen::Vector3d> rates = {Eigen::Vector3d(1.5, 0, 0), Eigen::Vector3d(0, 1.5, 0), Eigen::Vector3d(0, 0, 1.5),
                                              Eigen::Vector3d(-1.5, 0, 0), Eigen::Vector3d(0, -1.5, 0)};
  for (const Eigen::Vector3d& w : rates) {
    obs.push_back({"", truth.M * w + noise3(rng, sigma), w, sigma});
  }
  Case c{"rigid", {}, truth, std::nullopt};
  c.calibration.gyro = calib::solve_rigid_alignment(obs).estimate;
  return c;
}

std::vector<calib::StaticInterval> accel_poses(const TriadModel& truth, int n, double sigma_sample, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<calib::StaticInterval> poses;
  const std::size_t count = 400;
  int k = 0;
  for (const Eigen::Matrix3d& R : sim::spread_poses(n)) {
    calib::StaticInterval p;
    p.first = count * static_cast<std::size_t>(k);
    p.count = count;
    p.t_begin_s = 5.0 * k;
    p.t_end_s = p.t_begin_s + 4.0;
    const Eigen::Vector3d f = R.transpose() * Eigen::Vector3d(0, 0, 9.80665);
    p.mean_accel_m_s2 = truth.M * f + truth.b_rad_s + noise3(rng, sigma_sample / std::sqrt(double(count)));
    p.accel_var_m2_s4 = Eigen::Vector3d::Constant(sigma_sample * sigma_sample);
    p.accel_cov_of_mean_m2_s4 = Eigen::Matrix3d::Identity() * sigma_sample * sigma_sample / double(count);
    poses.push_back(p);
    ++k;
  }
  return poses;
}

Case accel_least_squares_case() {
  const TriadModel truth = accel_truth_model();
  Case c{"accel_least_squares", {}, std::nullopt, truth};
  c.calibration.frame = "accelerometer_triad";
  c.calibration.accel = calib::calibrate_accel_static(accel_poses(truth, 18, 0.02, 14)).estimate;
  return c;
}

// Six-position (Ferraris accelerometer part through the common static path): the six
// faces x_p, x_a, ... (f = +-g along each axis), a general M_a (below-diagonal terms too).
Case accel_six_position_case() {
  TriadModel truth = accel_truth_model();
  truth.M(1, 0) = 0.004;
  truth.M(2, 1) = -0.003;
  std::mt19937_64 rng(17);
  const double sigma_sample = 0.02, g = 9.80665;
  const std::size_t count = 400;
  const char* const labels[] = {"x_p", "x_a", "y_p", "y_a", "z_p", "z_a"};
  std::vector<calib::StaticInterval> poses;
  for (int h = 0; h < 6; ++h) {
    calib::StaticInterval p;
    p.first = count * static_cast<std::size_t>(h);
    p.count = count;
    p.t_begin_s = 5.0 * h;
    p.t_end_s = p.t_begin_s + 4.0;
    p.label = labels[h];
    const Eigen::Vector3d f = (h % 2 == 0 ? g : -g) * Eigen::Matrix3d::Identity().col(h / 2);
    p.mean_accel_m_s2 = truth.measure(f) + noise3(rng, sigma_sample / std::sqrt(double(count)));
    p.accel_var_m2_s4 = Eigen::Vector3d::Constant(sigma_sample * sigma_sample);
    p.accel_cov_of_mean_m2_s4 = Eigen::Matrix3d::Identity() * sigma_sample * sigma_sample / double(count);
    poses.push_back(p);
  }
  calib::AccelStaticOptions o;
  o.method = calib::AccelMethod::kSixPosition;
  o.gravity_m_s2 = g;
  Case c{"accel_six_position", {}, std::nullopt, truth};
  c.calibration.frame = "fixture";
  c.calibration.accel = calib::calibrate_accel_static(poses, o).estimate;
  return c;
}

Case field_case() {
  const auto o = test::field_truth(24, 15);
  const auto sim = sim::simulate_imu_poses(o);
  const calib::FieldCalibrationResult r = calib::field_calibrate(sim.log);
  TriadModel accel;
  accel.M = o.M_accel;
  accel.b_rad_s = o.b_accel_m_s2;
  Case c{"field", {}, o.gyro, accel};
  c.calibration.frame = "accelerometer_triad";
  c.calibration.gyro = r.gyro.estimate;
  c.calibration.accel = r.accel.estimate;
  return c;
}

// A Ferraris session in SI (gravity 9.80665 m/s^2, rotations of -2 pi rad: the gyro unit is
// rad/s): six faces of 2 s and three -360 deg turns (4 s, 1 - cos rate, 0.2 s rest on either
// side) about x, y, z with another axis up (gravity turns in the sensor frame).
//   accel = M_a f + b_a + noise,   gyro = M_g omega + K_ga f + b_g + noise
Case ferraris_case() {
  const double fs = 100.0, g = 9.80665, sa = 0.01, sg = 0.002;
  std::mt19937_64 rng(16);
  TriadModel acc, gyr;
  acc.M = compose(Eigen::Vector3d(1.02, 0.98, 1.01), Eigen::Vector3d(0.004, -0.003, 0.002),
                  rotation_from_vector(Eigen::Vector3d(0.01, -0.02, 0.015)));
  acc.b_rad_s = Eigen::Vector3d(0.12, -0.08, 0.05);
  gyr = test::general_gyro();
  Eigen::Matrix3d K;
  K << 0.002, -0.001, 0.0005, 0.001, 0.003, -0.002, -0.0015, 0.0, 0.001;
  calib::FerrarisRegions r;
  for (int h = 0; h < 6; ++h) {
    const Eigen::Vector3d f = (h % 2 == 0 ? g : -g) * Eigen::Matrix3d::Identity().col(h / 2);  // x_p, x_a, ...
    for (int i = 0; i < 200; ++i) {
      r.accel_static[static_cast<std::size_t>(h)].push_back(acc.measure(f) + noise3(rng, sa));
      r.gyro_static[static_cast<std::size_t>(h)].push_back(K * f + gyr.b_rad_s + noise3(rng, sg));
    }
  }
  const double T = 4.0, rest = 0.2, angle = -2.0 * M_PI;
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d e = Eigen::Matrix3d::Identity().col(j);
    const Eigen::Vector3d up = Eigen::Matrix3d::Identity().col((j + 1) % 3) * g;  // f at the start
    const int n = static_cast<int>(std::llround((T + 2 * rest) * fs));
    for (int i = 0; i < n; ++i) {
      const double s = std::clamp((i / fs - rest) / T, 0.0, 1.0);
      const double th = angle * (s - std::sin(2 * M_PI * s) / (2 * M_PI));
      const double w = angle * (1 - std::cos(2 * M_PI * s)) / T;
      const Eigen::Vector3d f = rotation_from_vector(e * th).transpose() * up;
      r.accel_rotation[static_cast<std::size_t>(j)].push_back(acc.measure(f) + noise3(rng, sa));
      r.gyro_rotation[static_cast<std::size_t>(j)].push_back(gyr.M * (e * w) + K * f + gyr.b_rad_s + noise3(rng, sg));
    }
  }
  calib::FerrarisOptions o;
  o.gravity = g;
  o.rotation_angle = angle;
  o.sample_rate_hz = fs;
  Case c{"ferraris", calib::ferraris_imu_calibration(calib::ferraris_calibration(r, o), 1.0), gyr, acc, K};
  return c;
}

// Per-axis 1-sigma of e = A(theta) (M_true x + b_true - b(theta)) - x at the estimate.
Eigen::Vector3d error_sigma(const TriadEstimate& e, const TriadModel& truth, const Eigen::Vector3d& x) {
  const Eigen::Vector3d y = truth.M * x + truth.b_rad_s;
  const auto err = [&](const Eigen::Matrix<double, 12, 1>& th) {
    Eigen::Matrix3d M;
    for (int i = 0; i < 9; ++i) M(i / 3, i % 3) = th(i);
    return Eigen::Vector3d(M.inverse() * (y - th.tail<3>()) - x);
  };
  Eigen::Matrix<double, 12, 1> th;
  for (int i = 0; i < 9; ++i) th(i) = e.M(i / 3, i % 3);
  th.tail<3>() = e.bias_si;
  Eigen::Matrix<double, 3, 12> J;
  for (int p = 0; p < 12; ++p) {
    const double h = 1e-7 * std::max(1.0, std::fabs(th(p)));
    Eigen::Matrix<double, 12, 1> a = th, b = th;
    a(p) += h;
    b(p) -= h;
    J.col(p) = (err(a) - err(b)) / (2 * h);
  }
  return (J * e.covariance * J.transpose()).diagonal().cwiseMax(0.0).cwiseSqrt();
}

// The gyro with g-sensitivity: e = A (M_t w + K_t f + b_t - b - K f) - w over (M, b, K),
// the covariance taken block-diagonal (gyro, K_ga); f is the true specific force (the
// accelerometer's own error enters through K f, below 1e-3 of this for |K| ~ 1e-3).
Eigen::Vector3d gyro_error_sigma(const TriadEstimate& e, const GSensitivity& k, const TriadModel& truth,
                                 const Eigen::Matrix3d& K_truth, const Eigen::Vector3d& w, const Eigen::Vector3d& f) {
  const Eigen::Vector3d y = truth.M * w + K_truth * f + truth.b_rad_s;
  Eigen::Matrix<double, 21, 1> th;
  for (int i = 0; i < 9; ++i) {
    th(i) = e.M(i / 3, i % 3);
    th(12 + i) = k.K_ga_rad_s_per_m_s2(i / 3, i % 3);
  }
  th.segment<3>(9) = e.bias_si;
  const auto err = [&](const Eigen::Matrix<double, 21, 1>& t) {
    Eigen::Matrix3d M, K;
    for (int i = 0; i < 9; ++i) {
      M(i / 3, i % 3) = t(i);
      K(i / 3, i % 3) = t(12 + i);
    }
    return Eigen::Vector3d(M.inverse() * (y - t.segment<3>(9) - K * f) - w);
  };
  Eigen::Matrix<double, 3, 21> J;
  for (int p = 0; p < 21; ++p) {
    const double h = 1e-7 * std::max(1.0, std::fabs(th(p)));
    Eigen::Matrix<double, 21, 1> a = th, b = th;
    a(p) += h;
    b(p) -= h;
    J.col(p) = (err(a) - err(b)) / (2 * h);
  }
  Eigen::Matrix<double, 21, 21> C = Eigen::Matrix<double, 21, 21>::Zero();
  C.topLeftCorner<12, 12>() = e.covariance;
  C.bottomRightCorner<9, 9>() = k.covariance;
  return (J * C * J.transpose()).diagonal().cwiseMax(0.0).cwiseSqrt();
}

class EveryCalibrationMethod : public ::testing::TestWithParam<std::function<Case()>> {};

TEST_P(EveryCalibrationMethod, WriteReadApplyGivesTheTruthWithinTheReportedSigma) {
  const Case c = GetParam()();
  SCOPED_TRACE(c.name);
  test::TempDir dir;
  const std::string cal_path = dir.file("cal.json");
  {
    std::ofstream(cal_path) << io::dump(io::imu_calibration_to_json(c.calibration));
  }
  const ImuCalibration back = io::read_imu_calibration(cal_path);
  ASSERT_EQ(back.gyro.has_value(), c.gyro_truth.has_value());
  ASSERT_EQ(back.accel.has_value(), c.accel_truth.has_value());
  // Every covariance entry is used below: a method that reports none would pass trivially.
  if (back.gyro) {
    EXPECT_GT(back.gyro->sigma_M.maxCoeff(), 0.0);
  }
  if (back.accel) {
    EXPECT_GT(back.accel->sigma_bias_si.minCoeff(), 0.0);
  }

  // True inputs: rates up to 2 rad/s and specific forces of 1 g in many directions.
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> w_true, f_true;
  std::ostringstream log;
  log.precision(17);
  log << "t_s" << (back.accel ? ",accel_x_m_s2,accel_y_m_s2,accel_z_m_s2" : "") << ",gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s\n";
  const TriadModel gyro_truth = c.gyro_truth.value_or(TriadModel{});
  for (int k = 0; k < 40; ++k) {
    const Eigen::Vector3d w(2 * u(rng), 2 * u(rng), 2 * u(rng));
    const Eigen::Vector3d f = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized() * 9.80665;
    w_true.push_back(w);
    f_true.push_back(f);
    log << 0.01 * k;
    if (back.accel) {
      const Eigen::Vector3d a = c.accel_truth->measure(f);
      log << ',' << a(0) << ',' << a(1) << ',' << a(2);
    }
    const Eigen::Vector3d g = gyro_truth.measure(w) + c.K_ga_truth * f;
    log << ',' << g(0) << ',' << g(1) << ',' << g(2) << '\n';
  }
  const std::string in = dir.write("in.csv", log.str()), out = dir.file("out.csv");
  io::ImuCorrection corr;
  if (back.gyro) corr.gyro = back.gyro->correction();
  if (back.accel) corr.accel = back.accel->correction();
  if (back.gyro_g_sensitivity) corr.K_ga_rad_s_per_m_s2 = back.gyro_g_sensitivity->K_ga_rad_s_per_m_s2;
  corr.pass_gyro = !back.gyro;  // the log always has gyro columns (the parser needs them)
  io::CorrectLogOptions o;
  o.decimals = 12;
  ASSERT_EQ(io::correct_imu_log(in, out, corr, o).rows, 40u);

  std::ifstream res(out);
  std::string line;
  std::getline(res, line);  // header (no comment without provenance)
  for (int k = 0; k < 40; ++k) {
    ASSERT_TRUE(std::getline(res, line));
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) v.push_back(std::stod(cell));
    std::size_t at = 1;
    if (back.accel) {
      const Eigen::Vector3d fc(v[at], v[at + 1], v[at + 2]);
      at += 3;
      const Eigen::Vector3d s = error_sigma(*back.accel, *c.accel_truth, f_true[k]);
      for (int i = 0; i < 3; ++i) EXPECT_LE(std::fabs(fc(i) - f_true[k](i)), 5 * s(i) + 1e-9) << "accel row " << k << " axis " << i;
    }
    if (back.gyro) {
      const Eigen::Vector3d wc(v[at], v[at + 1], v[at + 2]);
      const Eigen::Vector3d s = back.gyro_g_sensitivity
                                    ? gyro_error_sigma(*back.gyro, *back.gyro_g_sensitivity, *c.gyro_truth, c.K_ga_truth, w_true[k], f_true[k])
                                    : error_sigma(*back.gyro, *c.gyro_truth, w_true[k]);
      for (int i = 0; i < 3; ++i) EXPECT_LE(std::fabs(wc(i) - w_true[k](i)), 5 * s(i) + 1e-9) << "gyro row " << k << " axis " << i;
    }
  }
}

const std::vector<std::function<Case()>> kCases = {
    [] { return rate_table_case(calib::RateTableMethod::kLeastSquares); },
    [] { return rate_table_case(calib::RateTableMethod::kOppositePairs); },
    [] { return rate_table_case(calib::RateTableMethod::kSingleAxis); },
    angle_case,
    rigid_case,
    accel_least_squares_case,
    accel_six_position_case,
    field_case,
    ferraris_case};
const char* const kNames[] = {"least_squares", "opposite_pairs", "single_axis", "angle", "rigid", "accel_least_squares", "accel_six_position", "field", "ferraris"};
std::string case_name(const ::testing::TestParamInfo<std::function<Case()>>& info) { return kNames[info.index]; }

INSTANTIATE_TEST_SUITE_P(Issue11, EveryCalibrationMethod, ::testing::ValuesIn(kCases), case_name);

}  // namespace
