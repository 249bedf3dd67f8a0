// Issue 12 ("a file means one thing"): the files that `calibrate-accel --log --out` and
// `field-calibrate --log --out` write (with their method extras: imu_tk_T/K, poses,
// static_intervals, metrics, session_notes, moves ...) are read back by the strict reader
// and by `apply`, `export` and `report`; and the same file with one extra misspelt is
// refused by each of them. The session is simulated with known truth (tests/imu_sim.hpp).
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "imu_sim.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/io/atomic_file.hpp"
#include "imualign/io/calibration_file.hpp"
#include "imualign/io/imu_log.hpp"
#include "imualign/io/json.hpp"
#include "temp_dir.hpp"

using namespace imualign;

namespace {

int run(const std::string& args, const std::string& out_path) {
  const std::string cmd = std::string(IMUALIGN_CLI) + " " + args + " > " + out_path + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Reads `cal` back through every command that takes a calibration file, then misspells
// `extra` (a key of `block`, "" for the top level) and expects every command to refuse it.
void expect_read_back_strictly(const test::TempDir& dir, const std::string& cal, const std::string& block,
                               const std::string& extra, const std::string& log) {
  const std::string out = dir.file("out.txt");
  const ImuCalibration c = io::read_imu_calibration(cal);  // throws on any key it does not take
  EXPECT_TRUE(c.accel.has_value());
  const std::string allow = c.suspect() ? " --allow-suspect" : "";
  EXPECT_EQ(run("apply -q --calibration " + cal + " --in " + log + " --out " + dir.file("corrected.csv") + allow, out), 0)
      << test::read_text(out);
  EXPECT_EQ(run("export --calibration " + cal + " --format c-header --out " + dir.file("cal.h"), out), 0) << test::read_text(out);
  EXPECT_EQ(run("report --calibration " + cal + " --out " + dir.file("cal.html"), out), 0) << test::read_text(out);

  io::Json j = io::read_json_file(cal);
  io::Json& object = block.empty() ? j : j[block];
  ASSERT_TRUE(object.contains(extra)) << extra;
  object[extra + "s"] = object[extra];
  object.erase(extra);
  const std::string bad = dir.write("bad.json", io::dump(j));
  const std::string path = (block.empty() ? "" : block + ".") + extra + "s: unknown key; ";
  EXPECT_THROW((void)io::read_imu_calibration(bad), InputError);
  for (const std::string& cmd : {"apply -q --calibration " + bad + " --in " + log + " --out " + dir.file("bad.csv") + allow,
                                 "export --calibration " + bad + " --format c-header --out " + dir.file("bad.h"),
                                 "report --calibration " + bad + " --out " + dir.file("bad.html")}) {
    SCOPED_TRACE(cmd);
    EXPECT_EQ(run(cmd, out), 1);
    const std::string printed = test::read_text(out);
    EXPECT_NE(printed.find("bad.json:"), std::string::npos) << printed;
    EXPECT_NE(printed.find(path), std::string::npos) << printed;
  }
}

}  // namespace

TEST(CliCalibrationFile, CalibrateAccelLeastSquaresFileReadsBackStrictly) {
  test::TempDir dir;
  const auto o = test::field_truth(16, 7);
  const auto sim = sim::simulate_imu_poses(o);
  const std::string log = dir.file("poses.csv"), cal = dir.file("accel.json"), out = dir.file("run.txt");
  io::write_imu_csv(log, sim.log);
  const int code = run("calibrate-accel --log " + log + " --gravity-m-s2 9.80665 --out " + cal, out);
  ASSERT_TRUE(code == 0 || code == 3) << test::read_text(out);
  const io::Json j = io::read_json_file(cal);
  ASSERT_TRUE(j["accelerometer"].contains("poses") && j["accelerometer"].contains("imu_tk_T"));
  // apply needs --accel-only: the log has gyro columns and the file no gyro block.
  const std::string corrected = dir.file("corrected.csv");
  EXPECT_EQ(run("apply -q --accel-only --calibration " + cal + " --in " + log + " --out " + corrected + " --allow-suspect", out), 0)
      << test::read_text(out);
  EXPECT_EQ(run("export --calibration " + cal + " --format c-header --out " + dir.file("accel.h"), out), 0) << test::read_text(out);
  EXPECT_EQ(run("report --calibration " + cal + " --out " + dir.file("accel.html"), out), 0) << test::read_text(out);
  io::Json bad = j;
  bad["accelerometer"]["poses"][0]["residual_ms2"] = bad["accelerometer"]["poses"][0]["residual_m_s2"];
  bad["accelerometer"]["poses"][0].erase("residual_m_s2");
  const std::string bad_path = dir.write("bad.json", io::dump(bad));
  EXPECT_EQ(run("export --calibration " + bad_path + " --format c-header --out " + dir.file("bad.h"), out), 1);
  EXPECT_NE(test::read_text(out).find("bad.json:"), std::string::npos);
  EXPECT_NE(test::read_text(out).find(": accelerometer.poses[0].residual_ms2: unknown key; accelerometer.poses[0] takes label, "
                                      "t_begin_s, t_end_s, residual_m_s2, sigma_m_s2"),
            std::string::npos)
      << test::read_text(out);
}

TEST(CliCalibrationFile, FieldCalibrateFileReadsBackStrictly) {
  test::TempDir dir;
  const auto o = test::field_truth(20, 3);
  const auto sim = sim::simulate_imu_poses(o);
  const std::string log = dir.file("field.csv"), cal = dir.file("field.json"), out = dir.file("run.txt");
  io::write_imu_csv(log, sim.log);
  const int code = run("field-calibrate --log " + log + " --gravity-m-s2 9.80665 --out " + cal, out);
  ASSERT_TRUE(code == 0 || code == 3) << test::read_text(out);
  const io::Json j = io::read_json_file(cal);
  for (const char* k : {"gravity_m_s2", "static_intervals", "metrics", "session_notes"}) EXPECT_TRUE(j.contains(k)) << k;
  ASSERT_TRUE(j["gyro"].contains("moves") && j["accelerometer"].contains("poses"));
  {
    SCOPED_TRACE("top-level extra");
    expect_read_back_strictly(dir, cal, "", "static_intervals", log);
  }
  {
    SCOPED_TRACE("gyro extra");
    expect_read_back_strictly(dir, cal, "gyro", "moves", log);
  }
  {
    SCOPED_TRACE("accelerometer extra");
    expect_read_back_strictly(dir, cal, "accelerometer", "rms_norm_error_m_s2", log);
  }
}
