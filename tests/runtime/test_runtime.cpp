// Firmware-side correction (include/imualign/runtime/correct.hpp) against the library:
// the template (float and double) and the C functions, built with -fno-exceptions
// -fno-rtti, against Correction::correct and against `apply` (io::correct_log) on a log;
// and the C header generated from a calibration file at build time.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>

#include "imualign/core/decomposition.hpp"
#include "imualign/core/units.hpp"
#include "imualign/io/c_header.hpp"
#include "imualign/io/calibration_file.hpp"
#include "imualign/io/correct_log.hpp"
#include "imualign/runtime/correct.hpp"
#include "temp_dir.hpp"

extern "C" void firmware_correct_template_f(const float A[9], const float bias[3], const float raw[3], float out[3]);
extern "C" void firmware_correct_buffer_d(const double A[9], const double bias[3], double* xyz, unsigned long count);
extern "C" void firmware_correct_generated(const float raw_dps[3], float out_dps[3]);
extern "C" const float* firmware_generated_A(void);
extern "C" const float* firmware_generated_bias_dps(void);

using namespace imualign;

namespace {

TriadModel model() {
  TriadModel m;
  m.M = compose(Eigen::Vector3d(1.0015, 0.999, 1.0005), Eigen::Vector3d::Constant(units::deg_to_rad(0.05)),
                rotation_from_vector(Eigen::Vector3d(0.0123, -0.0123, 0.0123)));
  m.b_rad_s = units::dps_to_rad_s(1.0) * Eigen::Vector3d(0.2, -0.2, 0.2);
  return m;
}

// |a - b| <= tol * max(1, |b|) on every axis.
void expect_close(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol) {
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(a(i) - b(i)), tol * std::max(1.0, std::abs(b(i)))) << "axis " << i;
}

}  // namespace

// CONSISTENCY TEST (compares the code with itself, not a correctness test): firmware header vs library.
TEST(Runtime, FloatAndDoubleMatchTheLibraryOnRandomRates) {
  const TriadModel m = model();
  const Correction c = make_correction(m);
  const Eigen::Vector3d b_dps = c.b_rad_s * units::kDegPerRad;
  float Af[9], bf[3];
  double Ad[9], bd[3];
  for (int i = 0; i < 9; ++i) Af[i] = static_cast<float>(Ad[i] = c.A(i / 3, i % 3));
  for (int i = 0; i < 3; ++i) bf[i] = static_cast<float>(bd[i] = b_dps(i));
  imualign_calibration_f cf{};
  for (int i = 0; i < 9; ++i) cf.A[i / 3][i % 3] = Af[i];
  for (int i = 0; i < 3; ++i) cf.bias[i] = bf[i];

  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-450.0, 450.0);
  std::vector<double> buffer;
  std::vector<Eigen::Vector3d> expected;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d raw(u(rng), u(rng), u(rng));  // deg/s
    const Eigen::Vector3d want = c.correct(raw * units::kRadPerDeg) * units::kDegPerRad;
    const float rf[3] = {static_cast<float>(raw(0)), static_cast<float>(raw(1)), static_cast<float>(raw(2))};
    float of[3], oc[3];
    firmware_correct_template_f(Af, bf, rf, of);
    imualign_correct_f(&cf, rf, oc);
    expect_close(Eigen::Vector3d(of[0], of[1], of[2]), want, 1e-6);
    expect_close(Eigen::Vector3d(oc[0], oc[1], oc[2]), want, 1e-6);
    buffer.insert(buffer.end(), {raw(0), raw(1), raw(2)});
    expected.push_back(want);
  }
  firmware_correct_buffer_d(Ad, bd, buffer.data(), expected.size());
  for (std::size_t k = 0; k < expected.size(); ++k) {
    expect_close(Eigen::Vector3d(buffer[3 * k], buffer[3 * k + 1], buffer[3 * k + 2]), expected[k], 1e-12);
  }
}

// CONSISTENCY TEST (compares the code with itself, not a correctness test): firmware vs imualign apply.
TEST(Runtime, MatchesApplyOnALog) {
  const TriadModel m = model();
  const Correction c = make_correction(m);
  test::TempDir dir;
  std::ostringstream log;
  log << "t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n";
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-200.0, 200.0);
  std::vector<Eigen::Vector3d> raw;
  for (int k = 0; k < 500; ++k) {
    raw.emplace_back(u(rng), u(rng), u(rng));
    char row[160];
    std::snprintf(row, sizeof row, "%.3f,%.9f,%.9f,%.9f\n", 0.001 * k, raw.back()(0), raw.back()(1), raw.back()(2));
    log << row;
  }
  const std::string in = dir.write("in.csv", log.str());
  io::correct_log(in, dir.file("out.csv"), c);
  std::istringstream out(test::read_text(dir.file("out.csv")));
  runtime::Calibration<double> cal{};
  for (int i = 0; i < 9; ++i) cal.A[i / 3][i % 3] = c.A(i / 3, i % 3);
  for (int i = 0; i < 3; ++i) cal.bias[i] = c.b_rad_s(i) * units::kDegPerRad;
  std::string line;
  std::size_t k = 0;
  while (std::getline(out, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    double t, x, y, z;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf", &t, &x, &y, &z), 4) << line;
    // The log holds the rates to 9 decimals: read them back as firmware would receive them.
    double r[3];
    for (int i = 0; i < 3; ++i) r[i] = std::round(raw[k](i) * 1e9) / 1e9;
    double o[3];
    runtime::correct(cal, r, o);
    expect_close(Eigen::Vector3d(x, y, z), Eigen::Vector3d(o[0], o[1], o[2]), 1e-8);
    ++k;
  }
  EXPECT_EQ(k, raw.size());
}

// CONSISTENCY TEST (compares the code with itself, not a correctness test): generated C header vs library.
TEST(Runtime, GeneratedHeaderHoldsTheCalibrationAndCorrectsLikeTheLibrary) {
  const io::CalibrationFile cal = io::read_calibration_file(IMUALIGN_SOURCE_DIR "/tests/runtime/data/cal_v1.json");
  ASSERT_EQ(cal.version, 1);
  const Correction c = make_correction(cal.model);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(firmware_generated_A()[i], static_cast<float>(c.A(i / 3, i % 3))) << i;
  for (int i = 0; i < 3; ++i) EXPECT_EQ(firmware_generated_bias_dps()[i], static_cast<float>(c.b_rad_s(i) * units::kDegPerRad));
  const float raw[3] = {100.25f, -3.5f, 0.125f};
  float out[3];
  firmware_correct_generated(raw, out);
  const Eigen::Vector3d want = c.correct(Eigen::Vector3d(raw[0], raw[1], raw[2]) * units::kRadPerDeg) * units::kDegPerRad;
  expect_close(Eigen::Vector3d(out[0], out[1], out[2]), want, 1e-6);
}

TEST(Runtime, CHeaderRejectsBadNamesAndWritesRadPerSecond) {
  EXPECT_THROW(io::calibration_c_header(model(), {"9abc", io::HeaderRateUnit::kDegPerSecond, ""}), std::invalid_argument);
  const std::string h = io::calibration_c_header(model(), {"g", io::HeaderRateUnit::kRadPerSecond, ""});
  EXPECT_NE(h.find("static const float g_bias_rad_s[3]"), std::string::npos);
  EXPECT_NE(h.find("#define G_CALIBRATION_F"), std::string::npos);
}
