#pragma once
// Test helper: a simulated multi-pose IMU session with known truth (sim/imu_poses.hpp),
// and the chi-squared check used by the simulate-then-recover batteries.
#include <Eigen/Core>
#include <Eigen/Dense>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "imualign/core/decomposition.hpp"
#include "imualign/io/imu_log.hpp"
#include "imualign/sim/imu_poses.hpp"

namespace imualign::test {

// A general gyro (scale, non-orthogonality, rotation, bias) used by the issue-5 batteries.
inline TriadModel general_gyro() {
  TriadModel m;
  m.M = compose(Eigen::Vector3d(1.01, 0.995, 1.004), Eigen::Vector3d(0.004, -0.003, 0.002),
                rotation_from_vector(Eigen::Vector3d(0.01, -0.008, 0.012)));
  m.b_rad_s = Eigen::Vector3d(0.004, -0.002, 0.003);
  return m;
}

// Accelerometer truth in the gravity-norm method's frame (upper-triangular M_a), general gyro.
inline sim::ImuPoseSimOptions field_truth(int poses, std::uint64_t seed) {
  sim::ImuPoseSimOptions o;
  o.R_nav_body = sim::spread_poses(poses);
  o.first_hold_s = 3.0;
  o.hold_s = 2.0;
  o.move_s = 1.0;
  o.sample_rate_hz = 100.0;
  o.gravity_m_s2 = 9.80665;
  Eigen::Matrix3d TK;
  TK << 1.012, -0.004 * 0.991, 0.006 * 1.004, 0, 0.991, -0.003 * 1.004, 0, 0, 1.004;  // imu_tk form T K
  o.M_accel = TK.inverse();
  o.b_accel_m_s2 = Eigen::Vector3d(0.12, -0.08, 0.05);
  o.gyro = general_gyro();
  o.accel_noise.arw_rad_rts = 0.002;   // 0.02 m/s^2 per sample at 100 Hz
  o.gyro_noise.arw_rad_rts = 0.0005;   // 0.005 rad/s per sample at 100 Hz
  o.seed = seed;
  return o;
}

// A log of rests and single-axis turns with exact attitude (no integration), for the
// segmentation and the angle / rigid methods. Each step rests (angle 0) or turns by
// angle_rad about a fixed body axis: with ramp_s = 0 the rate follows 1 - cos (starts and
// ends at zero, never constant; the profile of sim/imu_poses.hpp); with ramp_s > 0 it
// ramps linearly to a constant plateau and back (a constant-rate turn). A rate vector
// rotating in the body frame (tumble_rad_s > 0: omega = tumble (sin wt, cos wt, 0.5)
// with w = 1.3 rad/s) makes a step of general "motion". The first pose holds body
// (1,1,1)/sqrt(3) up so that a turn about any body axis moves gravity in the body frame
// (a turn about the vertical is invisible to the accelerometer's static detection).
//   accel = f_body + noise (sigma_accel per sample), gyro = M omega_body + b + noise.
struct TurnStep {
  double duration_s = 1.0;
  Eigen::Vector3d axis_body = Eigen::Vector3d::UnitX();
  double angle_rad = 0.0;  // 0: rest
  double ramp_s = 0.0;
  double tumble_rad_s = 0.0;
};

struct TurnLog {
  io::ImuLog log;
  std::vector<std::size_t> step_first;  // first sample of each step
  std::vector<Eigen::Vector3d> turn_rad;  // per turning step: angle * body axis (the reference), in order
};

// The first pose of turn_log: R_nav_body with body (1,1,1)/sqrt(3) up (nav z up). After a
// turn step the attitude is R * rotation_from_vector(axis_body * angle); the body-frame
// vertical (the axis of a turntable yaw turn) is R^T z.
inline Eigen::Matrix3d turn_log_start_attitude() {
  const Eigen::Vector3d up = Eigen::Vector3d::Ones().normalized();
  const Eigen::Vector3d tilt = up.cross(Eigen::Vector3d::UnitZ());
  return rotation_from_vector(tilt.normalized() * std::acos(up.z()));  // R up = z
}

// earth_rate_nav_rad_s: a rate seen by the gyro in every attitude (Earth rate in the nav
// frame, z up): gyro += M R^T Omega.
inline TurnLog turn_log(const std::vector<TurnStep>& steps, const TriadModel& gyro, double sigma_gyro_rad_s,
                        double sigma_accel_m_s2, std::uint64_t seed, double rate_hz = 100.0,
                        const Eigen::Vector3d& earth_rate_nav_rad_s = Eigen::Vector3d::Zero()) {
  const double g = 9.80665;
  Eigen::Matrix3d R = turn_log_start_attitude();
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const auto noise = [&](double s) {
    const double x = n01(rng), y = n01(rng), z = n01(rng);  // named: fixes the order, and GCC 12's -Wmaybe-uninitialized
    Eigen::Vector3d v;
    v << x * s, y * s, z * s;
    return v;
  };
  TurnLog out;
  out.log.path = "simulated";
  out.log.sample_interval_s = 1.0 / rate_hz;
  std::size_t i = 0;
  for (const TurnStep& st : steps) {
    const auto n = static_cast<std::size_t>(std::llround(st.duration_s * rate_hz));
    const double T = static_cast<double>(n) / rate_hz;
    out.step_first.push_back(i);
    if (st.angle_rad != 0) out.turn_rad.push_back(st.axis_body.normalized() * st.angle_rad);
    Eigen::Matrix3d R_end = R;
    for (std::size_t k = 0; k < n; ++k, ++i) {
      const double tau = static_cast<double>(k + 1) / rate_hz;  // the step ends exactly at its last sample
      double th = 0.0, w = 0.0;
      const double A = st.angle_rad;
      const double r = st.ramp_s;
      Eigen::Matrix3d Rk = R;
      Eigen::Vector3d omega = Eigen::Vector3d::Zero();
      if (st.tumble_rad_s > 0) {
        // Rate only (the attitude is not tracked during a tumble: gravity is set to an
        // varying direction that returns to the start pose, enough for the accelerometer).
        omega = st.tumble_rad_s * Eigen::Vector3d(std::sin(1.3 * tau), std::cos(1.3 * tau), 0.5);
        Rk = R * rotation_from_vector(0.4 * std::sin(std::numbers::pi * tau / T) *
                                        Eigen::Vector3d(std::cos(1.3 * tau), std::sin(1.3 * tau), 0.5));
      } else if (A != 0 && r <= 0) {
        const double s = tau / T;
        th = A * (s - std::sin(2.0 * std::numbers::pi * s) / (2.0 * std::numbers::pi));
        w = A * (1.0 - std::cos(2.0 * std::numbers::pi * s)) / T;
      } else if (A != 0) {
        const double W = A / (T - r);  // plateau rate
        if (tau < r) {
          th = W * tau * tau / (2.0 * r), w = W * tau / r;
        } else if (tau <= T - r) {
          th = W * r / 2.0 + W * (tau - r), w = W;
        } else {
          th = A - W * (T - tau) * (T - tau) / (2.0 * r), w = W * (T - tau) / r;
        }
      }
      if (A != 0) {
        Rk = R * rotation_from_vector(st.axis_body.normalized() * th);
        omega = st.axis_body.normalized() * w;
      }
      out.log.t_s.push_back(static_cast<double>(i) / rate_hz);
      out.log.accel_m_s2.push_back(Rk.transpose() * Eigen::Vector3d(0, 0, g) + noise(sigma_accel_m_s2));
      out.log.gyro_rad_s.push_back(gyro.M * (omega + Rk.transpose() * earth_rate_nav_rad_s) + gyro.b_rad_s +
                                   noise(sigma_gyro_rad_s));
      out.log.line.push_back(i + 2);
      R_end = Rk;
    }
    R = R_end;
  }
  return out;
}

// Steps of a turntable session for turn_log: a turn "about the vertical" (a yaw turn of
// the table) takes the current body-frame vertical R^T z as its axis, the attitude tracked
// as turn_log does (issue 13).
struct TurnSession {
  std::vector<TurnStep> steps;
  Eigen::Matrix3d R = turn_log_start_attitude();
  std::vector<bool> yaw;  // per turning step: about the vertical
  void rest(double s) { steps.push_back({s, Eigen::Vector3d::UnitX(), 0.0, 0.0, 0.0}); }
  void turn(const Eigen::Vector3d& axis_body, double angle_deg, double duration_s, double ramp_s = 0.0,
            bool about_vertical = false) {
    const double a = angle_deg * std::numbers::pi / 180.0;
    steps.push_back({duration_s, axis_body, a, ramp_s, 0.0});
    R = R * rotation_from_vector(axis_body.normalized() * a);
    yaw.push_back(about_vertical);
  }
  void yaw_turn(double angle_deg, double duration_s, double ramp_s = 0.0) {
    turn(R.transpose() * Eigen::Vector3d::UnitZ(), angle_deg, duration_s, ramp_s, true);
  }
};

// Yaw turns of +90, -90, 180, +90 (constant rate), -90 deg about the vertical mixed with
// 90-deg tilts about body x, y, z, rests of 3 s (4 s at the ends) between them.
inline TurnSession turntable_yaw_session() {
  TurnSession s;
  s.rest(4.0);
  s.turn(Eigen::Vector3d::UnitX(), 90, 1.5);  // tilt
  s.rest(3.0);
  s.yaw_turn(90, 1.5);
  s.rest(3.0);
  s.yaw_turn(-90, 1.5);
  s.rest(3.0);
  s.turn(Eigen::Vector3d::UnitY(), 90, 1.5);  // tilt
  s.rest(3.0);
  s.yaw_turn(180, 2.5);
  s.rest(3.0);
  s.turn(Eigen::Vector3d::UnitZ(), -90, 1.5);  // tilt
  s.rest(3.0);
  s.yaw_turn(90, 2.0, 0.3);  // constant rate
  s.rest(3.0);
  s.yaw_turn(-90, 1.5);
  s.rest(4.0);
  return s;
}

// Rests of rest_s and 90-deg single-axis turns of move_s about the given body axes, each
// turned back (+axis then -axis) so that the IMU returns to its start pose.
inline std::vector<TurnStep> there_and_back(const std::vector<Eigen::Vector3d>& axes, double rest_s = 3.0,
                                            double move_s = 1.5, double ramp_s = 0.0) {
  std::vector<TurnStep> steps;
  steps.push_back({rest_s, Eigen::Vector3d::UnitX(), 0.0, 0.0, 0.0});
  for (const auto& a : axes) {
    for (double sign : {1.0, -1.0}) {
      steps.push_back({move_s, a, sign * std::numbers::pi / 2.0, ramp_s, 0.0});
      steps.push_back({rest_s, Eigen::Vector3d::UnitX(), 0.0, 0.0, 0.0});
    }
  }
  return steps;
}

// Accumulates (estimate - truth)^2 / sigma^2 over entries with sigma > 0.
// Pooled mean z^2 that skips sigma <= 0: kept for other branches; new tests use the
// per-block, counted and strict test::ZBlock of tests/coverage.hpp (issue 18).
struct ZSquared {
  double sum = 0.0;
  int n = 0;
  void add(double est, double truth, double sigma) {
    if (!(sigma > 0)) return;
    sum += std::pow((est - truth) / sigma, 2);
    ++n;
  }
  void add(const Eigen::MatrixXd& est, const Eigen::MatrixXd& truth, const Eigen::MatrixXd& sigma) {
    for (Eigen::Index i = 0; i < est.size(); ++i) add(est(i), truth(i), sigma(i));
  }
  double mean() const { return n ? sum / n : 0.0; }
};

}  // namespace imualign::test
