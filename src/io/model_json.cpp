#include "imualign/io/model_json.hpp"

#include <Eigen/Dense>

#include "imualign/core/units.hpp"
#include "imualign/io/atomic_file.hpp"
#include "imualign/io/calibration_file.hpp"

namespace imualign::io {

Json residual_check_to_json(const ResidualCheck& c) {
  return {{"tested", c.tested}, {"chi2", c.chi2},           {"dof", c.dof},
          {"p_value", c.p_value}, {"suspect", c.suspect}, {"summary", c.summary}};
}

Json decomposition_to_json(const MisalignmentDecomposition& d) {
  Json j;
  j["scale"] = to_json(d.scale);
  j["scale_error_ppm"] = to_json(Eigen::Vector3d((d.scale.array() - 1.0) * 1e6));
  j["axis_to_axis_deg"] = {{"xy", units::rad_to_deg(d.axis_to_axis_rad(0))},
                           {"xz", units::rad_to_deg(d.axis_to_axis_rad(1))},
                           {"yz", units::rad_to_deg(d.axis_to_axis_rad(2))}};
  j["axis_to_frame_deg"] = {{"x", units::rad_to_deg(d.axis_to_frame_rad(0))},
                            {"y", units::rad_to_deg(d.axis_to_frame_rad(1))},
                            {"z", units::rad_to_deg(d.axis_to_frame_rad(2))}};
  j["rotation_vector_deg"] = to_json(Eigen::Vector3d(d.rotation_vector_rad * units::kDegPerRad));
  j["R_ortho_global"] = to_json(d.R_ortho_global);
  j["phi_deg"] = to_json(Eigen::Matrix3d(d.phi_rad * units::kDegPerRad));
  return j;
}

void write_model(Json& out, const TriadModel& model) {
  out["M"] = to_json(model.M);
  out["A"] = to_json(Eigen::Matrix3d(model.M.inverse()));
  out["bias_dps"] = to_json(Eigen::Vector3d(model.b_rad_s * units::kDegPerRad));
  out["decomposition"] = decomposition_to_json(decompose(model.M));
}

TriadModel read_model(const Json& j, const std::string& file) {
  const JsonFields f(j, file, "");
  TriadModel m;
  m.M = f.matrix3("M");
  m.b_rad_s = f.vector3("bias_dps") * units::kRadPerDeg;
  return m;
}

TriadModel read_model_file(const std::string& path) {
  const std::string text = read_file(path);
  const Json j = parse_json(text, path);
  const JsonFields f(j, path, "");
  const std::string format = f.string_or("format", "");
  if (format == "imualign-calibration") {
    check_format(j, path, format, kModelCalibrationMaxVersion);
    // Any version (1-3): the gyro estimate of the file, as apply reads it.
    const ImuCalibration cal = imu_calibration_from_json(j, path, text);
    if (!cal.gyro) f.fail("gyro", "missing: this calibration has no gyro estimate to use as a gyro model");
    TriadModel m;
    m.M = cal.gyro->M;
    m.b_rad_s = cal.gyro->bias_si;
    return m;
  } else if (format == "imualign-truth") {
    check_format(j, path, format, 1);
  } else {
    f.fail("format", "expected \"imualign-truth\" (simulate --truth) or \"imualign-calibration\" (calibrate --out), found " +
                         (format.empty() ? std::string("nothing") : "\"" + format + "\""));
  }
  return read_model(j, path);
}

}  // namespace imualign::io
