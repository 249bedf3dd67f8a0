// The truth file of `simulate --truth` (io/model_json.hpp, "imualign-truth" v1): a truth
// with every part filled, written, dumped to text, parsed and read back gives the same
// values (SI, to the rounding of the unit conversion); a minimal hand-written truth (format,
// version, M, bias) reads; a misspelt key at the top, in noise and in decomposition, a wrong
// format and version 99 are refused with the key's path.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/io/model_json.hpp"

using namespace imualign;
using ::testing::HasSubstr;

namespace {

io::SimulationTruth full() {
  io::SimulationTruth t;
  t.imu = "adis16485";
  t.seed = 18446744073709551615ull;  // the largest seed simulate takes
  t.sample_rate_hz = 2000.0;
  t.truth.M = compose(Eigen::Vector3d(1.001, 0.999, 1.0002), Eigen::Vector3d(1e-3, -2e-3, 5e-4),
                      rotation_from_vector(Eigen::Vector3d(0.01, -0.02, 0.003)));
  t.truth.b_rad_s = Eigen::Vector3d(1e-4, -2e-4, 3e-5);
  t.arw_rad_rts = units::deg_rthr_to_rad_rts(0.3);
  t.bias_instability_rad_s = units::deg_h_to_rad_s(6.25);
  t.rrw_rad_s_rts = units::deg_h_rthr_to_rad_s_rts(0.5);
  t.quantization_rad_s = units::dps_to_rad_s(0.01);
  t.range_rad_s = units::dps_to_rad_s(450.0);
  t.R_actual_commanded = rotation_from_vector(Eigen::Vector3d(1e-3, 0, -2e-3));
  sim::RateTableSchedule s;
  s.steps.push_back({Eigen::Vector3d::UnitX(), units::dps_to_rad_s(100.0), 10.0, "+x"});
  s.steps.push_back({-Eigen::Vector3d::UnitX(), units::dps_to_rad_s(100.0), 10.0, "-x"});
  t.schedule = s;
  return t;
}

io::Json round(const io::Json& j) { return io::parse_json(io::dump(j), "truth.json"); }

void expect_refused(io::Json j, const std::string& what) {
  try {
    (void)io::truth_file_from_json(round(j), "truth.json");
    ADD_FAILURE() << "accepted: " << io::dump(j);
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(what));
  }
}

}  // namespace

TEST(TruthFile, RoundTripKeepsEveryValue) {
  const io::SimulationTruth t = full();
  const io::SimulationTruth r = io::truth_file_from_json(round(io::truth_file_to_json(t)), "truth.json");
  EXPECT_EQ(r.imu, t.imu);
  EXPECT_EQ(r.seed, t.seed);
  EXPECT_EQ(r.sample_rate_hz, t.sample_rate_hz);
  EXPECT_TRUE(r.truth.M.isApprox(t.truth.M, 1e-15));
  EXPECT_TRUE(r.truth.b_rad_s.isApprox(t.truth.b_rad_s, 1e-14));
  EXPECT_NEAR(r.arw_rad_rts, t.arw_rad_rts, 1e-15 * t.arw_rad_rts);
  EXPECT_NEAR(r.bias_instability_rad_s, t.bias_instability_rad_s, 1e-15 * t.bias_instability_rad_s);
  EXPECT_NEAR(r.rrw_rad_s_rts, t.rrw_rad_s_rts, 1e-15 * t.rrw_rad_s_rts);
  EXPECT_NEAR(r.quantization_rad_s, t.quantization_rad_s, 1e-15 * t.quantization_rad_s);
  EXPECT_NEAR(r.range_rad_s, t.range_rad_s, 1e-15 * t.range_rad_s);
  EXPECT_TRUE(r.R_actual_commanded.isApprox(t.R_actual_commanded, 1e-15));
  ASSERT_TRUE(r.schedule.has_value());
  ASSERT_EQ(r.schedule->steps.size(), 2u);
  EXPECT_EQ(r.schedule->steps[1].label, "-x");
  EXPECT_NEAR(r.schedule->steps[1].rate_rad_s, t.schedule->steps[1].rate_rad_s, 1e-15);
  // No saturation is null in the file and infinity again when read.
  io::SimulationTruth u = t;
  u.range_rad_s = std::numeric_limits<double>::infinity();
  const io::Json ju = io::truth_file_to_json(u);
  EXPECT_TRUE(ju["noise"]["range_dps"].is_null());
  EXPECT_TRUE(std::isinf(io::truth_file_from_json(round(ju), "truth.json").range_rad_s));
}

TEST(TruthFile, AMinimalModelReads) {
  io::Json j = {{"format", "imualign-truth"}, {"version", 1}};
  io::write_model(j, full().truth);
  const io::SimulationTruth r = io::truth_file_from_json(round(j), "truth.json");
  EXPECT_TRUE(r.truth.M.isApprox(full().truth.M, 1e-15));
  EXPECT_FALSE(r.schedule.has_value());
  EXPECT_EQ(r.arw_rad_rts, 0.0);
}

TEST(TruthFile, RefusesMisspeltKeysWrongFormatAndVersion) {
  const io::Json j = io::truth_file_to_json(full());
  io::Json top = j;
  top["sample_rate"] = top["sample_rate_hz"];
  top.erase("sample_rate_hz");
  expect_refused(top, "sample_rate: unknown key");
  io::Json noise = j;
  noise["noise"]["arw_deg_rthr_"] = 0.3;
  expect_refused(noise, "noise.arw_deg_rthr_: unknown key");
  io::Json dec = j;
  dec["decomposition"]["scale_ppm"] = 1.0;
  expect_refused(dec, "decomposition.scale_ppm: unknown key");
  io::Json fmt = j;
  fmt["format"] = "imualign-calibration";
  expect_refused(fmt, "imualign-truth");
  io::Json ver = j;
  ver["version"] = 99;
  expect_refused(ver, "version");
  io::Json seed = j;
  seed["seed"] = -1;
  expect_refused(seed, "seed: expected a non-negative integer");
}
