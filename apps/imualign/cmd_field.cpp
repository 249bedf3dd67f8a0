// imualign field-calibrate: accelerometer and gyro from a hand-held multi-pose log, no
// equipment (Tedaldi et al. 2014). Optional comparison with an imu_tk result.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include "cli_util.hpp"
#include "command.hpp"
#include "imualign/calib/field_calibration.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/io/atomic_file.hpp"
#include "imualign/io/model_json.hpp"
#include "imualign/io/imu_log.hpp"

namespace imualign::cli {
namespace {

struct FieldFlags {
  std::string log, imu_tk_acc, imu_tk_gyro, out, compare_acc, compare_gyro;
  double gravity_m_s2 = 9.80665;
  double init_static_s = NAN;
  bool rebuild_time = false;
  bool json = false;
  double suspect_p_value = kDefaultSuspectPValue;
  double accel_model_error_m_s2 = 0.0, gyro_model_error_deg = 0.0;
};

io::Json matrix_json(const Eigen::MatrixXd& m) {
  io::Json j = io::Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    io::Json row = io::Json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    j.push_back(m.cols() == 1 ? io::Json(m(r, 0)) : row);
  }
  return j;
}

// imu_tk's .calib text: T (3x3), K (3x3 diagonal), B (3).
void read_imu_tk_calib(const std::string& path, Eigen::Matrix3d& T, Eigen::Vector3d& K, Eigen::Vector3d& B) {
  std::ifstream in(path);
  double v[21];
  for (int i = 0; i < 21; ++i) {
    if (!(in >> v[i])) throw InputError(path, 0, 0, "expected imu_tk's .calib layout: 9 numbers of T, 9 of K, 3 of B");
  }
  T << v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8];
  K << v[9], v[13], v[17];
  B << v[18], v[19], v[20];
}

void print_metrics(const char* name, const calib::FieldMetrics& m) {
  std::printf("  %-10s rms(|a| - g) %.6f m/s^2   gravity-direction error between poses: rms %.4f deg, max %.4f deg\n", name,
              m.rms_norm_error_m_s2, units::rad_to_deg(m.rms_direction_error_rad), units::rad_to_deg(m.max_direction_error_rad));
}

int run_field(const FieldFlags& f) {
  io::ImuLogReadOptions ro;
  ro.rebuild_time = f.rebuild_time;
  ro.gravity_check_m_s2 = f.gravity_m_s2;  // the units check against the local gravity
  if (f.log.empty() == f.imu_tk_acc.empty()) throw std::invalid_argument("give --log, or --imu-tk-acc with --imu-tk-gyro");
  const io::ImuLog log = f.log.empty() ? io::read_imu_tk_pair(f.imu_tk_acc, f.imu_tk_gyro, ro) : io::read_imu_csv(f.log, ro);
  calib::FieldCalibrationOptions o;
  o.accel.gravity_m_s2 = f.gravity_m_s2;
  o.statics.init_static_s = f.init_static_s;
  o.accel.suspect_p_value = f.suspect_p_value;
  o.suspect_p_value = f.suspect_p_value;
  o.accel.model_error_m_s2 = f.accel_model_error_m_s2;
  o.model_error_rad = units::deg_to_rad(f.gyro_model_error_deg);
  const calib::FieldCalibrationResult r = calib::field_calibrate(log, o);
  io::Json j;
  j["format"] = "imualign-field-calibration";
  j["gravity_m_s2"] = f.gravity_m_s2;
  j["static_intervals"] = io::Json::array();
  for (const auto& s : r.statics.intervals) j["static_intervals"].push_back({{"t_begin_s", s.t_begin_s}, {"t_end_s", s.t_end_s}, {"samples", s.count}});
  j["accel"] = {{"M", matrix_json(r.accel.M_a)}, {"b_m_s2", matrix_json(r.accel.b_a_m_s2)}, {"sigma_M", matrix_json(r.accel.sigma_M)},
                {"sigma_b_m_s2", matrix_json(r.accel.sigma_b_m_s2)}, {"imu_tk_T", matrix_json(r.accel.T)}, {"imu_tk_K", matrix_json(r.accel.K)},
                {"condition_number", r.accel.condition_number}, {"residual_check", io::residual_check_to_json(r.accel.check)}};
  j["gyro"] = {{"M", matrix_json(r.gyro.model.M)}, {"b_rad_s", matrix_json(r.gyro.model.b_rad_s)}, {"sigma_M", matrix_json(r.gyro.sigma_M)},
               {"sigma_b_rad_s", matrix_json(r.gyro.sigma_b_rad_s)}, {"imu_tk_T", matrix_json(r.gyro.T)}, {"imu_tk_K", matrix_json(r.gyro.K)},
               {"condition_number", r.gyro.condition_number}, {"residual_check", io::residual_check_to_json(r.gyro.check)}};
  const bool suspect = r.accel.check.suspect || r.gyro.check.suspect;
  j["suspect"] = suspect;
  j["metrics"] = {{"rms_norm_error_m_s2", r.metrics.rms_norm_error_m_s2},
                  {"rms_direction_error_deg", units::rad_to_deg(r.metrics.rms_direction_error_rad)},
                  {"max_direction_error_deg", units::rad_to_deg(r.metrics.max_direction_error_rad)}};
  j["notes"] = io::Json::array();
  for (const auto& n : r.notes) j["notes"].push_back(n);
  for (const auto& n : r.accel.notes) j["notes"].push_back(n);
  for (const auto& n : r.gyro.notes) j["notes"].push_back(n);
  if (!f.out.empty()) io::write_file_atomic(f.out, io::dump(j));
  if (f.json) {
    print_json(j);
    return suspect_exit_code("field-calibrate", suspect);
  }
  std::printf("imualign field-calibrate: %zu samples, %zu static intervals (threshold multiplier %g)\n", log.t_s.size(),
              r.statics.intervals.size(), r.statics.threshold_multiplier);
  std::printf("Accelerometer  f = T K (a - b)   (imu_tk form; +/- 1 sigma of M in the JSON)\n");
  for (int i = 0; i < 3; ++i)
    std::printf("  T %10.6f %10.6f %10.6f   K %9.6f   b %10.6f m/s^2 +/- %.2g\n", r.accel.T(i, 0), r.accel.T(i, 1), r.accel.T(i, 2),
                r.accel.K(i), r.accel.b_a_m_s2(i), r.accel.sigma_b_m_s2(i));
  std::printf("Gyro  omega = T K (G - b)\n");
  for (int i = 0; i < 3; ++i)
    std::printf("  T %10.6f %10.6f %10.6f   K %9.6f   b %11.7f rad/s +/- %.2g\n", r.gyro.T(i, 0), r.gyro.T(i, 1), r.gyro.T(i, 2),
                r.gyro.K(i), r.gyro.model.b_rad_s(i), r.gyro.sigma_b_rad_s(i));
  std::printf("Quality over the static intervals\n");
  print_metrics("imualign", r.metrics);
  if (!f.compare_acc.empty() && !f.compare_gyro.empty()) {
    Eigen::Matrix3d Ta, Tg;
    Eigen::Vector3d Ka, Ba, Kg, Bg;
    read_imu_tk_calib(f.compare_acc, Ta, Ka, Ba);
    read_imu_tk_calib(f.compare_gyro, Tg, Kg, Bg);
    print_metrics("imu_tk", calib::evaluate_field_calibration(log, r.statics.intervals, Ta * Ka.asDiagonal(), Ba,
                                                              Tg * Kg.asDiagonal(), Bg, f.gravity_m_s2));
  }
  std::printf("Residual checks (condition numbers: accelerometer %.3g, gyro %.3g)\n", r.accel.condition_number,
              r.gyro.condition_number);
  std::printf("  accelerometer: %s\n  gyro: %s\n", r.accel.check.summary.c_str(), r.gyro.check.summary.c_str());
  for (const auto& n : j["notes"]) std::printf("  note: %s\n", n.get<std::string>().c_str());
  if (!f.out.empty()) std::fprintf(stderr, "field-calibrate: wrote %s\n", f.out.c_str());
  return suspect_exit_code("field-calibrate", suspect);
}

}  // namespace

Subcommand add_field_calibrate(CLI::App& root) {
  auto f = std::make_shared<FieldFlags>();
  CLI::App* app = root.add_subcommand("field-calibrate", "Accelerometer and gyro calibration from a hand-held multi-pose log (no equipment)");
  app->footer(
      "Record: rest ~50 s, then 20-40 poses held still 1-4 s each, turning by hand between them.\n"
      "The IMU CSV needs t_s, accel_{x,y,z}_m_s2 (or _g), gyro_{x,y,z}_dps (or _rad_s).\n"
      "Exit codes: 0 ok, 1 bad input, 2 usage, 3 result written but SUSPECT (the accelerometer's or the\n"
      "gyro's residuals are inconsistent with the noise measured in the static intervals; docs/trust.md).\n"
      "Example:\n  imualign field-calibrate --imu-tk-acc t265_acc.mat --imu-tk-gyro t265_gyr.mat --rebuild-time \\\n"
      "      --gravity-m-s2 9.8016 --compare-imu-tk-acc t265_test_imu_acc.calib --compare-imu-tk-gyro t265_test_imu_gyro.calib");
  app->add_option("--log", f->log, "IMU CSV log")->check(CLI::ExistingFile);
  app->add_option("--imu-tk-acc", f->imu_tk_acc, "imu_tk accelerometer matrix file (time x y z, m/s^2)")->check(CLI::ExistingFile);
  app->add_option("--imu-tk-gyro", f->imu_tk_gyro, "imu_tk gyro matrix file (time x y z, rad/s)")->check(CLI::ExistingFile);
  app->add_option("--gravity-m-s2", f->gravity_m_s2, "Local gravity, m/s^2")->capture_default_str()->check(CLI::PositiveNumber);
  app->add_option("--init-static-s", f->init_static_s, "Length of the initial rest for the noise reference (default: median)");
  app->add_flag("--rebuild-time", f->rebuild_time, "Rebuild uniform time from the median rate (coarse time stamps), checked");
  app->add_option("--compare-imu-tk-acc", f->compare_acc, "imu_tk accelerometer .calib: print its quality on the same intervals")
      ->check(CLI::ExistingFile);
  app->add_option("--compare-imu-tk-gyro", f->compare_gyro, "imu_tk gyro .calib (with --compare-imu-tk-acc)")->check(CLI::ExistingFile);
  app->add_option("--out", f->out, "Write the calibration JSON here");
  app->add_flag("--json", f->json, "Print the calibration JSON instead of the summary");
  add_suspect_p_value_option(app, f->suspect_p_value);
  app->add_option("--accel-model-error-m-s2", f->accel_model_error_m_s2,
                  "Residual check: unmodelled accelerometer error accepted per pose (1 sigma of |f|, m/s^2)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  app->add_option("--gyro-model-error-deg", f->gyro_model_error_deg,
                  "Residual check: unmodelled error accepted per move (1 sigma per component of the gravity-direction "
                  "residual, deg)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  return {app, [f] { return run_field(*f); }};
}

}  // namespace imualign::cli
