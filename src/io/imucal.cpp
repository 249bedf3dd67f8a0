#include "imualign/io/imucal.hpp"

#include <cmath>
#include <stdexcept>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"

namespace imualign::io {
namespace {

void check_finite(const Eigen::MatrixXd& m, const char* what) {
  if (!m.allFinite()) throw std::invalid_argument(std::string("imucal: ") + what + " is not finite; nothing written");
}

ImucalTriad split(const Eigen::Matrix3d& M, const Eigen::Vector3d& b, const char* what) {
  check_finite(M, what);
  check_finite(b, what);
  ImucalTriad t;
  for (int i = 0; i < 3; ++i) {
    const double n = M.row(i).norm();
    if (!(n > 0)) throw std::invalid_argument(std::string("imucal: ") + what + " M has a zero row");
    t.K(i, i) = n;
    t.R.row(i) = M.row(i) / n;
  }
  t.b = b;
  return t;
}

Json matrix_json(const Eigen::Matrix3d& m) { return to_json(m); }

}  // namespace

std::string imucal_json(const ImuCalibration& cal, const ImucalOptions& o) {
  if (!cal.gyro && !cal.accel) throw std::invalid_argument("imucal: the calibration holds neither a gyro nor an accelerometer");
  const double rate = o.gyro_dps ? units::kDegPerRad : 1.0;
  const std::string gyr_unit = o.gyro_dps ? "deg/s" : "rad/s";
  Json j;
  j["acc_unit"] = "m/s^2";
  j["gyr_unit"] = gyr_unit;
  j["from_acc_unit"] = "m/s^2";
  j["from_gyr_unit"] = gyr_unit;
  j["comment"] = o.comment;
  if (cal.accel) {
    const ImucalTriad a = split(cal.accel->M, cal.accel->bias_si, "accelerometer");
    j["K_a"] = matrix_json(a.K);
    j["R_a"] = matrix_json(a.R);
    j["b_a"] = to_json(a.b);
  } else {
    j["K_a"] = nullptr;
    j["R_a"] = nullptr;
    j["b_a"] = nullptr;
  }
  if (cal.gyro) {
    const ImucalTriad g = split(cal.gyro->M, Eigen::Vector3d(cal.gyro->bias_si * rate), "gyro");
    const Eigen::Matrix3d K = cal.gyro_g_sensitivity ? Eigen::Matrix3d(cal.gyro_g_sensitivity->K_ga_rad_s_per_m_s2 * rate)
                                                     : Eigen::Matrix3d::Zero();
    check_finite(K, "K_ga");
    j["K_g"] = matrix_json(g.K);
    j["R_g"] = matrix_json(g.R);
    j["K_ga"] = matrix_json(K);
    j["b_g"] = to_json(g.b);
  } else {
    j["K_g"] = nullptr;
    j["R_g"] = nullptr;
    j["K_ga"] = nullptr;
    j["b_g"] = nullptr;
  }
  j["cal_type"] = "Ferraris";
  j["_format_version"] = "2.0.0";
  // nlohmann writes doubles with 17 significant digits: they read back exactly.
  return j.dump(4) + "\n";
}

ImucalFile imucal_from_json(const Json& j, const std::string& file) {
  const JsonFields f(j, file, "");
  const std::string type = f.string("cal_type");
  if (type != "Ferraris" && type != "Turntable") f.fail("cal_type", "expected 'Ferraris' or 'Turntable', found '" + type + "'");
  const std::string version = f.string("_format_version");
  if (version.rfind("2.", 0) != 0 && version != "2") f.fail("_format_version", "expected 2.x, found '" + version + "'");
  ImucalFile out;
  out.acc_unit = f.string("acc_unit");
  out.gyr_unit = f.string("gyr_unit");
  out.from_acc_unit = f.string_or("from_acc_unit", "");
  out.from_gyr_unit = f.string_or("from_gyr_unit", "");
  auto present = [&](const char* key) { return f.has(key) && !f.child(key).is_null(); };
  auto triad = [&](const char* K, const char* R, const char* b) -> std::optional<ImucalTriad> {
    const int n = present(K) + present(R) + present(b);
    if (n == 0) return std::nullopt;
    if (n != 3) f.fail(present(K) ? (present(R) ? b : R) : K, "missing or null while the other keys of the sensor are set");
    ImucalTriad t;
    t.K = f.matrix3(K);
    t.R = f.matrix3(R);
    t.b = f.vector3(b);
    return t;
  };
  out.acc = triad("K_a", "R_a", "b_a");
  out.gyr = triad("K_g", "R_g", "b_g");
  if (present("K_ga")) out.K_ga = f.matrix3("K_ga");
  if (!out.acc && !out.gyr) throw InputError(file, 0, 0, "neither accelerometer (K_a, R_a, b_a) nor gyro (K_g, R_g, b_g) matrices");
  return out;
}

ImucalFile read_imucal_json(const std::string& path) { return imucal_from_json(read_json_file(path), path); }

}  // namespace imualign::io
