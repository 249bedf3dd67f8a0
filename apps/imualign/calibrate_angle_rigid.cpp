// The angle method (E31) and rigid alignment (Wahba; E35-E38) from the command line.
// Rotations are the table's rotation and constant-rate rows, each integrated over its
// window (calib::integrate_rotation); the bias and the white-noise level come from the
// static rows: b = mean gyro over all static samples, and per axis N_i^2 = s_i^2 dt (s_i
// the pooled sample standard deviation), so an integrated angle over T has variance
// N_i^2 T (angle random walk). Motion rows are ignored.
#include "calibrate_angle_rigid.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "calibrate_report.hpp"
#include "cli_util.hpp"
#include "imualign/calib/angle_method.hpp"
#include "imualign/calib/rigid_alignment.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/io/atomic_file.hpp"
#include "imualign/io/calibration_file.hpp"
#include "imualign/io/imu_log.hpp"
#include "imualign/io/segment_table.hpp"
#include "imualign/io/sha256.hpp"

namespace imualign::cli {
namespace {

using units::kDegPerRad;

struct StaticNoise {
  Eigen::Vector3d bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d sigma_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d arw_rad_rts = Eigen::Vector3d::Zero();
  std::size_t samples = 0;
};

// Pooled over the static rows: mean, within-row variance (each row about its own mean).
StaticNoise static_noise(const io::ImuLog& log, const io::SegmentTable& table) {
  StaticNoise s;
  Eigen::Vector3d ss = Eigen::Vector3d::Zero();
  std::size_t rows = 0;
  for (const auto& seg : table.segments) {
    if (seg.kind != calib::SegmentKind::kStatic) continue;
    ++rows;
    s.samples += seg.count;
    s.bias_rad_s += seg.mean_gyro_rad_s * static_cast<double>(seg.count);
    for (std::size_t i = seg.first; i < seg.first + seg.count; ++i) ss += (log.gyro_rad_s[i] - seg.mean_gyro_rad_s).cwiseAbs2();
  }
  if (s.samples <= rows) return s;
  const double n = static_cast<double>(s.samples);
  s.bias_rad_s /= n;
  const Eigen::Vector3d var = ss / (n - static_cast<double>(rows));
  s.sigma_bias_rad_s = (var / n).cwiseSqrt();                     // white noise: variance of the mean
  s.arw_rad_rts = (var * log.sample_interval_s).cwiseSqrt();        // N^2 = s^2 dt
  return s;
}

void print_rotations(const std::vector<calib::AngleRotation>& rot, const std::vector<Eigen::Vector3d>& residual_rad) {
  std::printf("\nRotations                  t_s        reference, deg (x y z)          integrated - b T, deg (x y z)"
              "     residual, deg (x y z)         noncomm.  bounds: quadr.  edge, deg\n");
  for (std::size_t k = 0; k < rot.size(); ++k) {
    const auto& r = rot[k];
    std::printf("  %-12s %8.3f-%-8.3f", r.label.c_str(), r.t_begin_s, r.t_end_s);
    for (int a = 0; a < 3; ++a) std::printf(" %9.3f", r.reference_rad(a) * kDegPerRad);
    std::printf("  ");
    for (int a = 0; a < 3; ++a) std::printf(" %10.4f", r.integrated_rad(a) * kDegPerRad);
    std::printf("  ");
    for (int a = 0; a < 3; ++a) std::printf(" %9.2e", residual_rad[k](a) * kDegPerRad);
    std::printf("  %9.2e %9.2e %9.2e\n", r.noncommutativity_rad * kDegPerRad, r.quadrature_bound_rad * kDegPerRad,
                r.edge_bound_rad * kDegPerRad);
  }
}

// After the solve (geometry errors come first): a row whose integrated angle differs from
// its reference angle by more than 20% is not the turn the reference describes (window
// off the turn, wrong angle, wrong gyro unit); MEMS scale errors are a few percent.
void check_angles_match(const std::vector<calib::AngleRotation>& rot, const std::vector<std::size_t>& line,
                        const StaticNoise& noise, const std::string& table) {
  constexpr double kMaxRelative = 0.2;
  for (std::size_t k = 0; k < rot.size(); ++k) {
    const double measured = (rot[k].integrated_rad - noise.bias_rad_s * rot[k].duration_s()).norm();
    const double reference = rot[k].reference_rad.norm();
    if (std::fabs(measured - reference) > kMaxRelative * reference) {
      std::ostringstream msg;
      msg.precision(4);
      msg << "the gyro integrates to " << measured * kDegPerRad << " deg over this row (t_s " << rot[k].t_begin_s << " to "
          << rot[k].t_end_s << ") but its reference angle is " << reference * kDegPerRad
          << " deg (more than 20% apart): check that the row's times cover the turn, the reference angle, and the gyro "
             "unit of the log";
      throw InputError(table, line[k], 0, msg.str());
    }
  }
}

int run(const AngleRigidFlags& f) {
  const bool rigid = f.method == "rigid";
  if (rigid && f.estimate_bias) throw std::invalid_argument("--estimate-bias is for --method angle (rigid takes the bias from the static rows)");
  io::ImuLogReadOptions ro;
  ro.max_gap_factor = f.max_gap_factor;
  const io::ImuLog log = io::read_imu_csv(f.log, ro);
  const io::SegmentTable table = io::read_segment_table(f.segments_table, log);
  const StaticNoise noise = static_noise(log, table);
  if (noise.samples == 0 && (rigid || !f.estimate_bias)) {
    throw InputError(f.segments_table, 0, 0,
                     std::string("no static row: the ") + (rigid ? "rigid" : "angle") +
                         " method takes the gyro bias and noise from the rests; record (or mark) at least one static "
                         "interval" + (rigid ? "" : ", or give --estimate-bias with at least 4 rotations"));
  }
  std::vector<calib::AngleRotation> rot;
  std::vector<std::size_t> rot_line;
  for (std::size_t k = 0; k < table.segments.size(); ++k) {
    const auto& s = table.segments[k];
    if (s.kind != calib::SegmentKind::kRotation && s.kind != calib::SegmentKind::kConstantRate) continue;
    calib::AngleRotation r = calib::integrate_rotation(log.t_s, log.gyro_rad_s, s.first, s.count,
                                                       s.reference_axis * s.reference_angle_rad, noise.bias_rad_s);
    r.noise_var_rad2 = noise.arw_rad_rts.cwiseAbs2() * r.duration_s();  // N_i^2 T (0 without static rows)
    r.label = s.label.empty() ? "row " + std::to_string(k + 1) : s.label;
    rot.push_back(r);
    rot_line.push_back(table.line[k]);
  }
  const std::vector<io::InputDigest> inputs = {{"log", f.log, io::sha256_file_hex(f.log)},
                                               {"segments_table", f.segments_table, io::sha256_file_hex(f.segments_table)}};
  io::Json j;
  std::vector<Eigen::Vector3d> residuals;
  std::vector<std::string> notes;
  TriadModel model;
  calib::AngleMethodResult a;
  calib::RigidAlignmentResult g;
  if (rigid) {
    std::vector<calib::VectorObservation> obs;
    for (const auto& r : rot) {
      obs.push_back({r.label, r.integrated_rad - noise.bias_rad_s * r.duration_s(), r.reference_rad,
                     std::sqrt(r.noise_var_rad2.mean())});
    }
    calib::RigidAlignmentOptions ro;
    ro.suspect_p_value = f.suspect_p_value;
    g = calib::solve_rigid_alignment(obs, ro);
    check_angles_match(rot, rot_line, noise, f.segments_table);
    model.M = g.R_sensor_ref;
    model.b_rad_s = noise.bias_rad_s;
    residuals = g.residuals;
    notes = g.notes;
    notes.push_back("bias from the static rows (not estimated); its error enters each rotation as b T");
    j = io::rigid_calibration_to_json(g, noise.bias_rad_s, noise.sigma_bias_rad_s, rot, inputs);
    j["notes"] = notes;
  } else {
    calib::AngleMethodOptions o;
    o.estimate_bias = f.estimate_bias;
    o.bias_rad_s = noise.bias_rad_s;
    o.suspect_p_value = f.suspect_p_value;
    a = calib::calibrate_angles(rot, o);
    check_angles_match(rot, rot_line, noise, f.segments_table);
    if (!f.estimate_bias) a.sigma_b_rad_s = noise.sigma_bias_rad_s;  // the static mean's own 1-sigma
    model = a.model;
    for (const auto& r : a.residuals) residuals.push_back(r.residual_rad);
    notes = a.notes;
    j = io::angle_calibration_to_json(a, rot, inputs);
  }
  if (!f.out.empty()) io::write_file_atomic(f.out, io::dump(j));
  const EstimateView view = rigid ? EstimateView{model, g.A, g.sigma_M, g.sigma_A, noise.sigma_bias_rad_s, g.decomposition,
                                                 g.sigma_decomposition}
                                  : EstimateView{model, a.A, a.sigma_M, a.sigma_A, a.sigma_b_rad_s, a.decomposition,
                                                 a.sigma_decomposition};
  if (f.json) {
    print_json(j);
  } else {
    std::printf("imualign calibrate: %s over %zu rotations of %s (segments %s, %zu static samples)\n",
                rigid ? "rigid alignment (Wahba, orthonormal unit-scale triad)" : "angle method (E31)", rot.size(),
                f.log.c_str(), f.segments_table.c_str(), noise.samples);
    print_rotations(rot, residuals);
    std::printf("\n");
    print_estimate(view);
    if (rigid) {
      std::printf("  condition number %.4g, chi2/dof %.3g (dof %d)\n", g.condition_number, g.dof > 0 ? g.chi2 / g.dof : 0.0,
                  g.dof);
    } else {
      std::printf("  condition number %.4g", a.condition_number);
      if (a.dof > 0 && a.chi2.sum() > 0) {
        std::printf(", chi2/dof per axis %.3g %.3g %.3g (dof %d)", a.chi2(0) / a.dof, a.chi2(1) / a.dof, a.chi2(2) / a.dof,
                    a.dof);
      }
      std::printf("\n");
    }
    std::printf("  noise from the static rows: ARW %.3g %.3g %.3g deg/sqrt(h)\n", noise.arw_rad_rts(0) * kDegPerRad * 60.0,
                noise.arw_rad_rts(1) * kDegPerRad * 60.0, noise.arw_rad_rts(2) * kDegPerRad * 60.0);
    std::printf("  residual check: %s\n", (rigid ? g.check : a.check).summary.c_str());
    for (const auto& n : notes) std::printf("  note: %s\n", n.c_str());
    if (!f.truth.empty()) print_truth_comparison(f.truth, view);
  }
  if (!f.out.empty()) std::fprintf(stderr, "calibrate: wrote %s\n", f.out.c_str());
  return suspect_exit_code("calibrate", rigid ? g.check.suspect : a.check.suspect);
}

}  // namespace

int run_angle_rigid(const AngleRigidFlags& f) {
  try {
    return run(f);
  } catch (const GeometryError& e) {
    throw GeometryError(f.segments_table + ": " + e.what());  // the table is what to record (or edit) again
  }
}

}  // namespace imualign::cli
