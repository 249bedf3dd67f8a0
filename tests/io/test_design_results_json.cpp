// The impact, allowable and plan result files (io/maneuver_json.hpp, io/plan_json.hpp):
// results computed by the design library, written, dumped to text, parsed and read back
// give the same values (SI; deg on file, so to a few ulps); the readers refuse a wrong
// format, version 99 and unknown keys.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/design/allowable.hpp"
#include "imualign/design/impact.hpp"
#include "imualign/design/planner.hpp"
#include "imualign/io/maneuver_json.hpp"
#include "imualign/io/plan_json.hpp"

using namespace imualign;
using ::testing::HasSubstr;

namespace {

template <typename A, typename B>
void expect_close(const A& a, const B& b) {
  const double scale = std::max(1e-300, std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff()));
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 4e-16 * scale) << a << "\nvs\n" << b;
}
void expect_close(double a, double b) { EXPECT_NEAR(a, b, 4e-16 * std::max(std::abs(a), std::abs(b))); }

template <typename F>
std::string error_of(F read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

design::Maneuver rate(double x, double y, double z) {
  design::Maneuver m;
  m.kind = design::ManeuverKind::kRate;
  m.omega_global_rad_s = Eigen::Vector3d(x, y, z);
  return m;
}

io::ImpactFile impact_sample(bool angle) {
  design::Maneuver m = rate(0.1, -0.3, 1.7);
  if (angle) {
    m.kind = design::ManeuverKind::kAngle;
    m.theta_global_rad = Eigen::Vector3d(0.0, 0.2, 0.5);
  }
  Eigen::Matrix3d M;
  M << 1.001, 0.012, -0.003, 0.004, 0.998, 0.0021, -0.007, 0.005, 1.0004;
  return design::impact_file(design::evaluate_impact(M, m), m, "--sensitivity-matrix");
}

}  // namespace

TEST(ImpactJson, RoundTripForRatesAndAngles) {
  for (bool angle : {false, true}) {
    const io::ImpactFile a = impact_sample(angle);
    const io::ImpactFile b = io::impact_file_from_json(io::parse_json(io::dump(io::impact_file_to_json(a)), "i.json"), "i.json");
    EXPECT_EQ(a.misalignment_source, b.misalignment_source);
    EXPECT_EQ(a.angle, b.angle);
    EXPECT_EQ(a.worst_over_direction, b.worst_over_direction);
    expect_close(a.motion_global, b.motion_global);
    expect_close(a.reported, b.reported);
    expect_close(a.error, b.error);
    expect_close(a.on_axis_error, b.on_axis_error);
    expect_close(a.cross_axis_error, b.cross_axis_error);
    expect_close(a.cross_axis_total, b.cross_axis_total);
    EXPECT_EQ(a.note, b.note);
    EXPECT_EQ(a.note.empty(), !angle);
  }
  const io::Json j = io::impact_file_to_json(impact_sample(false));
  EXPECT_TRUE(j.contains("error_dps"));
  // error = reported - motion, in the file's deg/s as in SI.
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(j["error_dps"][i].get<double>(),
                j["reported_dps"][i].get<double>() - j["maneuver"]["motion_global_dps"][i].get<double>(), 1e-12);
  }
}

TEST(ImpactJson, RefusesWrongFormatVersionAndUnknownKeys) {
  const io::Json good = io::impact_file_to_json(impact_sample(false));
  const auto err = [](const io::Json& j) { return error_of([&] { (void)io::impact_file_from_json(j, "i.json"); }); };
  EXPECT_EQ(err(good), "no error");
  io::Json j = good;
  j["format"] = "imualign-allowable";
  EXPECT_THAT(err(j), HasSubstr("format: expected \"imualign-impact\""));
  j = good;
  j["version"] = 99;
  EXPECT_THAT(err(j), HasSubstr("this build reads versions 1 to 1 of imualign-impact"));
  j = good;
  j["error_deg"] = j["error_dps"];  // an angle key in a rate file
  EXPECT_THAT(err(j), HasSubstr("i.json: error_deg: unknown key"));
  j = good;
  j["maneuver"]["motion_global_deg"] = j["maneuver"]["motion_global_dps"];
  EXPECT_THAT(err(j), HasSubstr("maneuver.motion_global_deg: unknown key"));
}

TEST(AllowableJson, RoundTripKeepsBoundsAndNoLimit) {
  const double inf = std::numeric_limits<double>::infinity();
  const design::Maneuver m = rate(0.0, 0.0, units::dps_to_rad_s(30.0));
  const Eigen::Vector3d limit(units::dps_to_rad_s(1.0), units::dps_to_rad_s(0.5), inf);
  const io::AllowableFile a = design::allowable_file(design::allowable_misalignment(m, limit), m, limit);
  const io::Json j = io::allowable_file_to_json(a);
  EXPECT_TRUE(j["error_limit_dps"][2].is_null());
  const io::AllowableFile b = io::allowable_file_from_json(io::parse_json(io::dump(j), "a.json"), "a.json");
  EXPECT_EQ(a.angle, b.angle);
  expect_close(a.motion_global, b.motion_global);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(std::isinf(a.error_limit(i)), std::isinf(b.error_limit(i)));
    if (!std::isinf(a.error_limit(i))) expect_close(a.error_limit(i), b.error_limit(i));
    for (int k = 0; k < 3; ++k) {
      if (k == i) continue;
      EXPECT_EQ(std::isinf(a.cross_axis_rad(i, k)), std::isinf(b.cross_axis_rad(i, k)));
      if (!std::isinf(a.cross_axis_rad(i, k))) expect_close(a.cross_axis_rad(i, k), b.cross_axis_rad(i, k));
    }
    for (auto [x, y] : {std::pair{a.on_axis_rad(i), b.on_axis_rad(i)}, {a.any_direction_rad(i), b.any_direction_rad(i)},
                        {a.combined_rad(i), b.combined_rad(i)}}) {
      EXPECT_EQ(std::isinf(x), std::isinf(y));
      if (!std::isinf(x)) expect_close(x, y);
    }
  }
  expect_close(a.combined_all_rad, b.combined_all_rad);
  EXPECT_EQ(a.notes, b.notes);
  // The z gyro turns at 30 deg/s with a 1 deg/s limit on x: phi_xz = asin(1/30) exactly (E8).
  EXPECT_NEAR(b.cross_axis_rad(0, 2), std::asin(1.0 / 30.0), 1e-15);
  // x and y do not move: their on-axis terms never reach a limit (null on file).
  EXPECT_TRUE(std::isinf(b.on_axis_rad(0)));

  const auto err = [](const io::Json& x) { return error_of([&] { (void)io::allowable_file_from_json(x, "a.json"); }); };
  io::Json bad = j;
  bad["version"] = 99;
  EXPECT_THAT(err(bad), HasSubstr("this build reads versions 1 to 1 of imualign-allowable"));
  bad = j;
  bad["format"] = "imualign-impact";
  EXPECT_THAT(err(bad), HasSubstr("format: expected \"imualign-allowable\""));
  bad = j;
  bad["cross_axis_deg"]["phi_xx"] = 1.0;
  EXPECT_THAT(err(bad), HasSubstr("cross_axis_deg.phi_xx: unknown key"));
  bad = j;
  bad["error_limit_dps"][0] = -1.0;
  EXPECT_THAT(err(bad), HasSubstr("error_limit_dps: expected positive limits or null"));
}

TEST(PlanJson, RoundTripWithAndWithoutVerify) {
  design::GyroNoise noise;
  noise.arw_rad_rts = units::deg_rthr_to_rad_rts(0.3);
  noise.bias_instability_rad_s = units::deg_h_to_rad_s(6.25);
  const design::Plan plan = design::make_plan(noise);
  design::Verification v;
  v.runs = 7;
  v.observed_sigma_M = plan.prediction.estimate.sigma_M * 1.1;
  v.observed_sigma_angle_rad = design::angle_values(plan.prediction.estimate.sigma_decomposition);
  for (double& x : v.observed_sigma_angle_rad) x *= 0.9;
  v.worst_angle = design::angle_names()[1];
  v.worst_ratio = 0.9;
  const design::Verification* none = nullptr;
  const design::Verification* with = &v;
  for (const design::Verification* pv : {none, with}) {
    const io::PlanFile a = design::plan_file(plan, noise, pv);
    const io::PlanFile b = io::plan_file_from_json(io::parse_json(io::dump(io::plan_file_to_json(a)), "p.json"), "p.json");
    expect_close(a.table_rate_rad_s, b.table_rate_rad_s);
    expect_close(a.alignment_target_rad, b.alignment_target_rad);
    EXPECT_EQ(a.noise_margin, b.noise_margin);
    EXPECT_EQ(a.noise_source, b.noise_source);
    EXPECT_EQ(a.method, b.method);
    expect_close(a.required_noise_rad_s, b.required_noise_rad_s);
    EXPECT_EQ(a.averaging_time_s, b.averaging_time_s);
    EXPECT_EQ(a.dwell_s, b.dwell_s);
    expect_close(a.allan_deviation_at_dwell_rad_s, b.allan_deviation_at_dwell_rad_s);
    EXPECT_EQ(a.total_test_time_s, b.total_test_time_s);
    ASSERT_EQ(a.schedule.steps.size(), b.schedule.steps.size());
    EXPECT_EQ(a.schedule.steps.size(), 6u);  // +-x, +-y, +-z
    expect_close(a.predicted_sigma_M, b.predicted_sigma_M);
    expect_close(a.predicted_sigma_bias_rad_s, b.predicted_sigma_bias_rad_s);
    ASSERT_EQ(a.predicted_sigma_rad.size(), b.predicted_sigma_rad.size());
    for (std::size_t k = 0; k < a.predicted_sigma_rad.size(); ++k) {
      EXPECT_EQ(a.predicted_sigma_rad[k].first, b.predicted_sigma_rad[k].first);
      expect_close(a.predicted_sigma_rad[k].second, b.predicted_sigma_rad[k].second);
    }
    ASSERT_EQ(a.verify.has_value(), b.verify.has_value());
    if (a.verify) {
      EXPECT_EQ(b.verify->runs, 7);
      expect_close(a.verify->observed_sigma_M, b.verify->observed_sigma_M);
      EXPECT_EQ(a.verify->worst_angle, b.verify->worst_angle);
      EXPECT_EQ(a.verify->worst_ratio_observed_predicted, b.verify->worst_ratio_observed_predicted);
      ASSERT_EQ(a.verify->observed_sigma_rad.size(), b.verify->observed_sigma_rad.size());
    }
    EXPECT_EQ(a.notes, b.notes);
  }
  // docs/math.md worked case 3: 100 deg/s, 0.1 deg, 10x -> 62.8 deg/h.
  const io::Json j = io::plan_file_to_json(design::plan_file(plan, noise));
  EXPECT_NEAR(j["required_noise_deg_h"].get<double>(), 62.83, 0.01);
  const auto err = [](const io::Json& x) { return error_of([&] { (void)io::plan_file_from_json(x, "p.json"); }); };
  io::Json bad = j;
  bad["version"] = 99;
  EXPECT_THAT(err(bad), HasSubstr("this build reads versions 1 to 1 of imualign-plan"));
  bad = j;
  bad["format"] = "imualign-budget";
  EXPECT_THAT(err(bad), HasSubstr("format: expected \"imualign-plan\""));
  bad = j;
  bad["inputs"]["table_rate_rad_s"] = 1.0;
  EXPECT_THAT(err(bad), HasSubstr("inputs.table_rate_rad_s: unknown key"));
  bad = j;
  bad["steps"] = 5;
  EXPECT_THAT(err(bad), HasSubstr("steps: expected the schedule's number of steps, 6"));
  bad = j;
  bad["required_noise_deg_h"] = 60.0;
  EXPECT_THAT(err(bad), HasSubstr("required_noise_deg_h: disagrees with required_noise_dps"));
}
