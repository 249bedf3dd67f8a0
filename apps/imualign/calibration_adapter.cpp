// TEMPORARY adapter until read_imu_calibration lands (see calibration_adapter.hpp).
#include "calibration_adapter.hpp"

#include "imualign/core/decomposition.hpp"
#include "imualign/core/sensor_model.hpp"
#include "imualign/core/units.hpp"
#include "imualign/io/calibration_file.hpp"
#include "imualign/io/json.hpp"
#include "imualign/io/sha256.hpp"

namespace imualign::cli {

// TEMPORARY adapter until read_imu_calibration lands.
ImuCalibration read_imu_calibration_adapter(const std::string& path) {
  const io::Json j = io::read_json_file(path);
  const io::CalibrationFile file = io::calibration_from_json(j, path);
  const io::JsonFields f(j, path, "");
  Provenance prov;
  prov.method = file.method;
  prov.inputs.push_back({"calibration", path, io::sha256_file_hex(path)});
  prov.tool_version = f.string_or("created_by", "");

  ImuCalibration cal;
  TriadEstimate g;
  g.kind = SensorKind::kGyro;
  g.M = file.model.M;
  g.bias_si = file.model.b_rad_s;
  g.A = make_correction(file.model).A;
  g.decomposition = decompose(g.M);
  g.condition_number = f.number_or("condition_number", 0.0);
  g.provenance = prov;
  if (f.has("sigma_decomposition")) {
    const io::JsonFields s(f.child("sigma_decomposition"), path, "sigma_decomposition");
    g.sigma_decomposition.scale = s.vector3("scale");
    const io::JsonFields aa(s.child("axis_to_axis_deg"), path, "sigma_decomposition.axis_to_axis_deg");
    g.sigma_decomposition.axis_to_axis_rad = Eigen::Vector3d(aa.number("xy"), aa.number("xz"), aa.number("yz")) * units::kRadPerDeg;
    const io::JsonFields af(s.child("axis_to_frame_deg"), path, "sigma_decomposition.axis_to_frame_deg");
    g.sigma_decomposition.axis_to_frame_rad = Eigen::Vector3d(af.number("x"), af.number("y"), af.number("z")) * units::kRadPerDeg;
  }
  if (j.contains("residual_check") && j["residual_check"].is_object()) {
    const io::JsonFields rc(j["residual_check"], path, "residual_check");
    g.check.summary = rc.string_or("summary", "");
    g.check.dof = static_cast<int>(rc.number_or("dof", 0));
    g.check.p_value = rc.number_or("p_value", 1.0);
    g.check.chi2 = rc.number_or("chi2", 0.0);
    g.check.tested = j["residual_check"].contains("tested") && j["residual_check"]["tested"].is_boolean() &&
                     j["residual_check"]["tested"].get<bool>();
  }
  g.check.suspect = j.contains("suspect") && j["suspect"].is_boolean() && j["suspect"].get<bool>();
  if (j.contains("notes") && j["notes"].is_array()) {
    for (const auto& n : j["notes"]) g.notes.push_back(n.is_string() ? n.get<std::string>() : n.dump());
  }
  cal.gyro = g;
  if (file.accel) {
    TriadEstimate a;
    a.kind = SensorKind::kAccelerometer;
    a.M = file.accel->M;
    a.bias_si = file.accel->b_m_s2;
    TriadModel m;
    m.M = a.M;
    a.A = make_correction(m).A;
    a.decomposition = decompose(a.M);
    a.provenance = prov;
    cal.accel = a;
  }
  return cal;
}

}  // namespace imualign::cli
