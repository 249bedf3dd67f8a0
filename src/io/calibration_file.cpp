#include "imualign/io/calibration_file.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/io/model_json.hpp"

namespace imualign::io {
namespace {

Json vec_dps(const Eigen::Vector3d& v_rad_s) { return to_json(Eigen::Vector3d(v_rad_s * units::kDegPerRad)); }

Json sigma_decomposition_to_json(const calib::DecompositionSigma& s) {
  Json j;
  j["scale"] = to_json(s.scale);
  j["scale_error_ppm"] = to_json(Eigen::Vector3d(s.scale * 1e6));
  j["axis_to_axis_deg"] = {{"xy", units::rad_to_deg(s.axis_to_axis_rad(0))},
                           {"xz", units::rad_to_deg(s.axis_to_axis_rad(1))},
                           {"yz", units::rad_to_deg(s.axis_to_axis_rad(2))}};
  j["axis_to_frame_deg"] = {{"x", units::rad_to_deg(s.axis_to_frame_rad(0))},
                            {"y", units::rad_to_deg(s.axis_to_frame_rad(1))},
                            {"z", units::rad_to_deg(s.axis_to_frame_rad(2))}};
  j["rotation_vector_deg"] = to_json(Eigen::Vector3d(s.rotation_vector_rad * units::kDegPerRad));
  j["phi_deg"] = to_json(Eigen::Matrix3d(s.phi_rad * units::kDegPerRad));
  return j;
}

// The fields every calibration file has (docs/formats.md): format, model, M, A, bias, sigmas.
Json calibration_header(const std::string& method, const TriadModel& model, const Eigen::Matrix3d& sigma_M,
                        const Eigen::Matrix3d& sigma_A, const Eigen::Vector3d& sigma_b_rad_s,
                        const calib::DecompositionSigma& sigma_decomposition) {
  Json j;
  j["format"] = "imualign-calibration";
  j["version"] = kCalibrationFormatVersion;
  j["created_by"] = "imualign 0.1.0";
  j["sensor"] = "gyro";
  j["method"] = method;
  j["model"] = "G = M * omega_global + b;  omega_global = A * (G - b),  A = M^-1";
  j["units"] = {{"M", "dimensionless (sensor output per unit global rate)"},
                {"A", "dimensionless"},
                {"bias", "deg/s"},
                {"angles", "deg"},
                {"rates", "deg/s"}};
  write_model(j, model);
  j["sigma"] = {{"M", to_json(sigma_M)}, {"A", to_json(sigma_A)}, {"bias_dps", vec_dps(sigma_b_rad_s)}};
  j["sigma_decomposition"] = sigma_decomposition_to_json(sigma_decomposition);
  return j;
}

Json vec_deg(const Eigen::Vector3d& v_rad) { return vec_dps(v_rad); }  // rad -> deg, as rad/s -> deg/s

Json inputs_to_json(const std::vector<InputDigest>& inputs) {
  Json in = Json::object();
  for (const auto& d : inputs) in[d.role] = {{"path", d.path}, {"sha256", d.sha256}};
  return in;
}

// One entry per rotation of the angle / rigid methods (all angles in deg).
Json rotations_to_json(const std::vector<calib::AngleRotation>& rotations, const std::vector<Eigen::Vector3d>& residual_rad,
                       const std::vector<Eigen::Vector3d>& sigma_rad) {
  Json out = Json::array();
  for (std::size_t k = 0; k < rotations.size(); ++k) {
    const calib::AngleRotation& r = rotations[k];
    out.push_back({{"label", r.label},
                   {"t_begin_s", r.t_begin_s},
                   {"t_end_s", r.t_end_s},
                   {"reference_deg", vec_deg(r.reference_rad)},
                   {"integrated_deg", vec_deg(r.integrated_rad)},
                   {"residual_deg", vec_deg(residual_rad[k])},
                   {"sigma_deg", vec_deg(sigma_rad[k])},
                   {"noncommutativity_deg", units::rad_to_deg(r.noncommutativity_rad)},
                   {"quadrature_bound_deg", units::rad_to_deg(r.quadrature_bound_rad)},
                   {"edge_bound_deg", units::rad_to_deg(r.edge_bound_rad)}});
  }
  return out;
}

}  // namespace

Json calibration_to_json(const calib::RateTableSession& session, const std::vector<InputDigest>& inputs) {
  const calib::RateTableResult& r = session.result;
  Json j = calibration_header(calib::method_name(r.method), r.model, r.sigma_M, r.sigma_A, r.sigma_b_rad_s,
                              r.sigma_decomposition);
  j["condition_number"] = r.condition_number;
  j["chi2"] = to_json(r.chi2);
  j["dof"] = r.dof;
  j["chi2_p_value"] = to_json(r.chi2_p_value);
  j["suspect"] = r.suspect;
  j["residual_check"] = residual_check_to_json(r.check);
  const calib::SegmentNoiseFit& nf = session.noise;
  j["noise"] = {{"model", "sigma^2(tau) = q/tau^2 + w/tau + f + r*tau per axis, fitted to the segments' Allan variance"},
                {"arw_deg_rthr", to_json(Eigen::Vector3d(nf.w.cwiseSqrt() * units::kDegPerRad * 60.0))},
                {"floor_deg_h", to_json(Eigen::Vector3d(nf.f.cwiseSqrt() * units::kDegPerRad * 3600.0))},
                {"q_rad2", to_json(nf.q)},
                {"r_rad2_s3", to_json(nf.r)}};
  j["time_offset_s"] = session.segmentation.time_offset_s;
  {  // Time axis and outliers (issue 12): offset found from the ramps, its sigma, the one used.
    const calib::ScheduleAlignment& al = session.alignment;
    const bool found = al.checked && al.determined;
    j["schedule_offset_mode"] = al.checked ? al.mode : std::string("none");
    j["schedule_offset_s"] = found ? Json(al.found_offset_s) : Json(nullptr);
    j["sigma_schedule_offset_s"] = found ? Json(al.sigma_offset_s) : Json(nullptr);
    j["schedule_offset_applied_s"] = al.applied_offset_s;
    j["outliers"] = {{"total", session.outliers.total}, {"threshold_sigma", session.outliers.threshold_sigma}};
  }
  Json segs = Json::array();
  for (std::size_t k = 0; k < session.segmentation.segments.size(); ++k) {
    const calib::Segment& s = session.segmentation.segments[k];
    const calib::SegmentResidual& res = r.residuals[k];
    segs.push_back({{"step", s.step + 1},
                    {"label", s.label},
                    {"t_begin_s", s.t_begin_s},
                    {"t_end_s", s.t_end_s},
                    {"samples", s.count},
                    {"outliers", s.outliers},
                    {"used", res.used},
                    {"omega_global_dps", vec_dps(s.omega_global_rad_s)},
                    {"mean_measured_dps", vec_dps(s.mean_measured_rad_s)},
                    {"residual_dps", vec_dps(res.residual_rad_s)},
                    {"sigma_dps", vec_dps(res.sigma_rad_s)}});
  }
  j["segments"] = segs;
  j["inputs"] = inputs_to_json(inputs);
  j["notes"] = r.notes;
  return j;
}

Json angle_calibration_to_json(const calib::AngleMethodResult& r, const std::vector<calib::AngleRotation>& rotations,
                               const std::vector<InputDigest>& inputs) {
  Json j = calibration_header("angle", r.model, r.sigma_M, r.sigma_A, r.sigma_b_rad_s, r.sigma_decomposition);
  j["condition_number"] = r.condition_number;
  j["chi2"] = to_json(r.chi2);
  j["dof"] = r.dof;
  j["suspect"] = r.check.suspect;
  j["residual_check"] = residual_check_to_json(r.check);
  std::vector<Eigen::Vector3d> res, sig;
  for (const auto& x : r.residuals) {
    res.push_back(x.residual_rad);
    sig.push_back(x.sigma_rad);
  }
  j["rotations"] = rotations_to_json(rotations, res, sig);
  j["max_noncommutativity_deg"] = units::rad_to_deg(r.max_noncommutativity_rad);
  j["inputs"] = inputs_to_json(inputs);
  j["notes"] = r.notes;
  return j;
}

Json rigid_calibration_to_json(const calib::RigidAlignmentResult& r, const Eigen::Vector3d& bias_rad_s,
                               const Eigen::Vector3d& sigma_bias_rad_s, const std::vector<calib::AngleRotation>& rotations,
                               const std::vector<InputDigest>& inputs) {
  TriadModel model;
  model.M = r.R_sensor_ref;
  model.b_rad_s = bias_rad_s;
  Json j = calibration_header("rigid", model, r.sigma_M, r.sigma_A, sigma_bias_rad_s, r.sigma_decomposition);
  j["rotation_vector_deg"] = vec_deg(r.rotation_vector_rad);
  j["sigma"]["rotation_deg"] = vec_deg(r.sigma_delta_rad);
  j["rotation_covariance_deg2"] = to_json(Eigen::Matrix3d(r.covariance_rad2 * units::kDegPerRad * units::kDegPerRad));
  j["condition_number"] = r.condition_number;
  j["chi2"] = r.chi2;
  j["dof"] = r.dof;
  j["suspect"] = r.check.suspect;
  j["residual_check"] = residual_check_to_json(r.check);
  std::vector<Eigen::Vector3d> sig;
  for (const auto& x : rotations) sig.push_back(x.noise_var_rad2.cwiseMax(0.0).cwiseSqrt());
  j["rotations"] = rotations_to_json(rotations, r.residuals, sig);
  j["inputs"] = inputs_to_json(inputs);
  j["notes"] = r.notes;
  return j;
}

namespace {

void check_inverse(const JsonFields& f, const Eigen::Matrix3d& M) {
  if (!f.has("A")) return;
  const Eigen::Matrix3d A = f.matrix3("A");
  if (!(A * M).isApprox(Eigen::Matrix3d::Identity(), 1e-9)) {
    f.fail("A", "is not the inverse of M (the file was edited or corrupted); fix M or remove A");
  }
}

}  // namespace

CalibrationFile calibration_from_json(const Json& j, const std::string& path) {
  CalibrationFile c;
  c.version = check_format(j, path, "imualign-calibration", kCalibrationFormatVersion);
  const JsonFields f(j, path, "");
  c.method = f.string_or("method", "");
  c.model = read_model(j, path);
  try {
    (void)make_correction(c.model);
  } catch (const GeometryError& e) {
    f.fail("M", e.what());
  }
  check_inverse(f, c.model.M);
  if (c.version >= 2 && f.has("accel")) {
    const JsonFields a(f.child("accel"), path, "accel");
    AccelModel m;
    m.M = a.matrix3("M");
    m.b_m_s2 = a.vector3("bias_m_s2");
    check_inverse(a, m.M);
    c.accel = m;
  }
  return c;
}

CalibrationFile read_calibration_file(const std::string& path) { return calibration_from_json(read_json_file(path), path); }

Json calibration_file_to_json(const CalibrationFile& c) {
  Json j;
  j["format"] = "imualign-calibration";
  j["version"] = kCalibrationFormatVersion;
  j["created_by"] = "imualign 0.1.0";
  j["sensor"] = c.accel ? "imu" : "gyro";
  j["method"] = c.method;
  j["model"] = "G = M * omega_global + b;  omega_global = A * (G - b),  A = M^-1";
  write_model(j, c.model);
  if (c.accel) {
    const Eigen::Matrix3d A = c.accel->M.inverse();
    j["accel"] = {{"model", "a_measured = M * a_global + b;  a_global = A * (a_measured - b)"},
                  {"M", to_json(c.accel->M)},
                  {"A", to_json(A)},
                  {"bias_m_s2", to_json(c.accel->b_m_s2)},
                  {"decomposition", decomposition_to_json(decompose(c.accel->M))}};
  }
  return j;
}

}  // namespace imualign::io
