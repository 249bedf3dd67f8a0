#include "imualign/io/imu_intrinsics.hpp"

#include <Eigen/Dense>
#include <cstdio>
#include <map>
#include <sstream>
#include <string_view>
#include <vector>

#include "imualign/core/decomposition.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/io/atomic_file.hpp"
#include "imualign/io/csv.hpp"
#include "imualign/io/kalibr_imu.hpp"
#include "export_number.hpp"

namespace imualign::io {
namespace {

std::string num(double v) { return detail::exact_number(v, "imu_chain_yaml"); }

void write_matrix(std::ostringstream& o, const char* key, const Eigen::Matrix3d& m, const char* comment) {
  o << "  " << key << ":  # " << comment << "\n";
  for (int i = 0; i < 3; ++i) o << "    - [" << num(m(i, 0)) << ", " << num(m(i, 1)) << ", " << num(m(i, 2)) << "]\n";
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Text before a '#' that is not inside quotes.
std::string_view strip_comment(std::string_view s) {
  bool quoted = false;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '"') quoted = !quoted;
    if (s[i] == '#' && !quoted) return s.substr(0, i);
  }
  return s;
}

struct Entry {
  std::size_t line = 0;
  std::string scalar;                  // "key: value"
  std::vector<std::vector<double>> rows;  // "key:" then "- [..]" rows
};

}  // namespace

ImuIntrinsics intrinsics_from_models(const Eigen::Matrix3d& M_gyro, const std::optional<Eigen::Matrix3d>& M_accel) {
  ImuIntrinsics in;
  if (M_accel) {
    in.R_IMU_global = decompose(*M_accel).R_ortho_global;
    in.Ta = (*M_accel * in.R_IMU_global.transpose()).triangularView<Eigen::Lower>();
  }
  const Eigen::Matrix3d M_imu = M_gyro * in.R_IMU_global.transpose();  // gyro per unit rate in the IMU frame
  in.R_IMUtoGYRO = decompose(M_imu).R_ortho_global;
  // Lower triangular by construction; the product leaves ~1e-18 above the diagonal.
  in.Tw = (M_imu * in.R_IMUtoGYRO.transpose()).triangularView<Eigen::Lower>();
  return in;
}

Eigen::Matrix3d gyro_M_from_intrinsics(const ImuIntrinsics& in) { return in.Tw * in.R_IMUtoGYRO * in.R_IMU_global; }
Eigen::Matrix3d accel_M_from_intrinsics(const ImuIntrinsics& in) { return in.Ta * in.R_IMUtoACC * in.R_IMU_global; }

std::string imu_chain_yaml(const ImuIntrinsics& in, const ImuChainFields& f, const std::string& comment) {
  std::ostringstream o;
  // "%YAML 1.0" then "---": OpenCV's FileStorage (as OpenVINS reads it) and PyYAML (as Kalibr
  // reads it) both accept it; OpenCV's own "%YAML:1.0" is refused by PyYAML.
  o << "%YAML 1.0\n---\n";
  o << detail::comment_lines(comment, "# ");
  o << "# OpenVINS \"kalibr\" IMU model: w_m = Tw R_IMUtoGYRO w_I + Tg a_I + b_g;  a_m = Ta R_IMUtoACC a_I + b_a\n"
    << "imu0:\n"
    << "  T_i_b:\n";
  for (int i = 0; i < 4; ++i) {
    o << "    - [";
    for (int j = 0; j < 4; ++j) o << (j ? ", " : "") << (i == j ? "1.0" : "0.0");
    o << "]\n";
  }
  KalibrImu noise;
  noise.gyroscope_noise_density = f.gyroscope_noise_density_rad_s_rthz;
  noise.gyroscope_random_walk = f.gyroscope_random_walk_rad_s2_rthz;
  noise.accelerometer_noise_density = f.accelerometer_noise_density_m_s2_rthz;
  noise.accelerometer_random_walk = f.accelerometer_random_walk_m_s3_rthz;
  std::string keys;
  append_kalibr_noise_keys(keys, noise, "  ");
  o << keys;
  if (f.rostopic.empty() || f.rostopic.find_first_of("\n\r#:\"'") != std::string::npos) {
    throw std::invalid_argument("rostopic '" + f.rostopic + "': expected a ROS topic name (no newline, '#', ':' or quotes)");
  }
  o << "  rostopic: " << f.rostopic << "\n"
    << "  time_offset: 0.0  # s\n";
  if (f.update_rate_hz > 0) o << "  update_rate: " << num(f.update_rate_hz) << "  # Hz\n";
  o << "  model: \"kalibr\"\n";
  write_matrix(o, "Tw", in.Tw, "gyro scale and non-orthogonality, lower triangular, dimensionless (Dw = Tw^-1)");
  write_matrix(o, "R_IMUtoGYRO", in.R_IMUtoGYRO, "rotation from the IMU frame to the gyro frame");
  write_matrix(o, "Ta", in.Ta, "accelerometer scale and non-orthogonality, lower triangular, dimensionless (Da = Ta^-1)");
  write_matrix(o, "R_IMUtoACC", in.R_IMUtoACC, "rotation from the IMU frame to the accelerometer frame (identity in this model)");
  write_matrix(o, "Tg", in.Tg, "gyro g-sensitivity, rad/s per m/s^2 (zero when the calibration has no g-sensitivity)");
  write_matrix(o, "imualign_R_IMU_global", in.R_IMU_global, "imualign: rotation from the platform (global) frame to the IMU frame");
  return o.str();
}

ImuChainFile parse_imu_chain_yaml(const std::string& text, const std::string& file) {
  std::map<std::string, Entry> entries;
  std::istringstream lines(text);
  std::string raw;
  std::size_t line_no = 0;
  bool in_imu0 = false, seen_imu0 = false;
  Entry* open = nullptr;  // a "key:" waiting for rows
  while (std::getline(lines, raw)) {
    ++line_no;
    const std::string_view content = strip_comment(raw);
    const std::string_view t = trim(content);
    if (t.empty() || t.front() == '%') continue;
    const std::size_t indent = content.find_first_not_of(" \t");
    if (indent == 0) {
      open = nullptr;
      in_imu0 = t == "imu0:";
      seen_imu0 = seen_imu0 || in_imu0;
      continue;
    }
    if (!in_imu0) continue;
    const std::size_t column = indent + 1;
    if (t.front() == '-') {
      if (open == nullptr) throw InputError(file, line_no, column, "a matrix row outside a matrix key");
      std::string_view row = trim(t.substr(1));
      if (row.size() < 2 || row.front() != '[' || row.back() != ']') {
        throw InputError(file, line_no, column, "expected a matrix row '- [a, b, c]'");
      }
      row = row.substr(1, row.size() - 2);
      std::vector<double> values;
      std::size_t start = 0;
      while (start <= row.size()) {
        std::size_t comma = row.find(',', start);
        if (comma == std::string_view::npos) comma = row.size();
        const std::string_view field = trim(row.substr(start, comma - start));
        values.push_back(parse_finite(field, file, line_no, column, "matrix entry"));
        start = comma + 1;
      }
      open->rows.push_back(values);
      continue;
    }
    const std::size_t colon = t.find(':');
    if (colon == std::string_view::npos) throw InputError(file, line_no, column, "expected 'key: value'");
    const std::string key(trim(t.substr(0, colon)));
    const std::string_view value = trim(t.substr(colon + 1));
    Entry& e = entries[key];
    e.line = line_no;
    if (value.empty()) {
      open = &e;
    } else {
      open = nullptr;
      e.scalar = std::string(value);
    }
  }
  if (!seen_imu0) throw InputError(file, 0, 0, "no 'imu0:' block: expected a kalibr_imu_chain.yaml");

  auto matrix = [&](const std::string& key, const Eigen::Matrix3d& fallback, bool required) {
    const auto it = entries.find(key);
    if (it == entries.end()) {
      if (required) throw InputError(file, 0, 0, "imu0." + key + ": missing");
      return fallback;
    }
    const Entry& e = it->second;
    if (e.rows.size() != 3) throw InputError(file, e.line, 0, "imu0." + key + ": expected 3 rows of 3 numbers");
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i) {
      if (e.rows[i].size() != 3) throw InputError(file, e.line + 1 + i, 0, "imu0." + key + ": expected 3 numbers in the row");
      for (int j = 0; j < 3; ++j) m(i, j) = e.rows[i][j];
    }
    return m;
  };
  auto scalar = [&](const std::string& key) -> std::optional<double> {
    const auto it = entries.find(key);
    if (it == entries.end()) return std::nullopt;
    return parse_finite(it->second.scalar, file, it->second.line, 0, key);
  };

  ImuChainFile out;
  ImuIntrinsics& in = out.intrinsics;
  in.Tw = matrix("Tw", Eigen::Matrix3d::Identity(), true);
  in.R_IMUtoGYRO = matrix("R_IMUtoGYRO", Eigen::Matrix3d::Identity(), true);
  in.Ta = matrix("Ta", Eigen::Matrix3d::Identity(), true);
  in.R_IMUtoACC = matrix("R_IMUtoACC", Eigen::Matrix3d::Identity(), true);
  in.Tg = matrix("Tg", Eigen::Matrix3d::Zero(), true);
  in.R_IMU_global = matrix("imualign_R_IMU_global", Eigen::Matrix3d::Identity(), false);
  for (const char* key : {"R_IMUtoGYRO", "R_IMUtoACC", "imualign_R_IMU_global"}) {
    const Eigen::Matrix3d R = matrix(key, Eigen::Matrix3d::Identity(), false);
    if (!(R * R.transpose()).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() < 0) {
      throw InputError(file, entries.count(key) ? entries[key].line : 0, 0,
                       std::string("imu0.") + key + ": not a rotation matrix (R R^T != I or det < 0)");
    }
  }
  ImuChainFields& f = out.fields;
  f.gyroscope_noise_density_rad_s_rthz = scalar("gyroscope_noise_density");
  f.gyroscope_random_walk_rad_s2_rthz = scalar("gyroscope_random_walk");
  f.accelerometer_noise_density_m_s2_rthz = scalar("accelerometer_noise_density");
  f.accelerometer_random_walk_m_s3_rthz = scalar("accelerometer_random_walk");
  f.update_rate_hz = scalar("update_rate").value_or(0.0);
  if (entries.count("rostopic")) f.rostopic = entries["rostopic"].scalar;
  return out;
}

ImuChainFile read_imu_chain_yaml(const std::string& path) { return parse_imu_chain_yaml(read_file(path), path); }

}  // namespace imualign::io

namespace imualign::io {

ImuIntrinsics intrinsics_from_calibration(const ImuCalibration& cal) {
  const Eigen::Matrix3d M_gyro = cal.gyro ? cal.gyro->M : Eigen::Matrix3d::Identity();
  ImuIntrinsics in = intrinsics_from_models(M_gyro, cal.accel ? std::optional<Eigen::Matrix3d>(cal.accel->M) : std::nullopt);
  // w_m = ... + K_ga f_global with f_global = R_IMU_global^T a_I, so Tg = K_ga R_IMU_global^T.
  if (cal.gyro_g_sensitivity) in.Tg = cal.gyro_g_sensitivity->K_ga_rad_s_per_m_s2 * in.R_IMU_global.transpose();
  return in;
}

std::string openvins_imu_chain_yaml(const ImuCalibration& cal, const KalibrImu& noise, const std::string& comment) {
  if (!cal.gyro && !cal.accel) throw std::invalid_argument("openvins: the calibration holds neither a gyro nor an accelerometer");
  const std::pair<const char*, const std::optional<double>*> keys[] = {
      {"gyroscope_noise_density", &noise.gyroscope_noise_density},
      {"gyroscope_random_walk", &noise.gyroscope_random_walk},
      {"accelerometer_noise_density", &noise.accelerometer_noise_density},
      {"accelerometer_random_walk", &noise.accelerometer_random_walk}};
  for (const auto& [key, value] : keys) {
    if (!*value) {
      throw std::invalid_argument(std::string("openvins: no ") + key +
                                  " (OpenVINS refuses a file without all four noise keys): give --noise with the "
                                  "'imualign allan --json' output of a log with gyro and accelerometer channels");
    }
    if (!(**value > 0)) {
      throw std::invalid_argument(std::string("openvins: ") + key + " is " + detail::exact_number(**value, key) +
                                  " (not resolved by the Allan fit); OpenVINS needs a positive value: record longer");
    }
  }
  ImuChainFields f;
  f.update_rate_hz = noise.update_rate_hz;
  f.rostopic = noise.rostopic;
  f.gyroscope_noise_density_rad_s_rthz = noise.gyroscope_noise_density;
  f.gyroscope_random_walk_rad_s2_rthz = noise.gyroscope_random_walk;
  f.accelerometer_noise_density_m_s2_rthz = noise.accelerometer_noise_density;
  f.accelerometer_random_walk_m_s3_rthz = noise.accelerometer_random_walk;
  std::string text = comment;
  if (!cal.gyro) text += "\ngyro: not calibrated in this file, Tw = R_IMUtoGYRO = I";
  if (!cal.accel) text += "\naccelerometer: not calibrated in this file, Ta = R_IMUtoACC = I";
  text += "\nbiases are not part of this format (OpenVINS estimates them online)";
  return imu_chain_yaml(intrinsics_from_calibration(cal), f, text);
}

}  // namespace imualign::io
