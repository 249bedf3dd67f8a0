// Issue 13, item 4 on the command line: `imualign segment` on a simulated turntable log of
// yaw turns about the vertical mixed with tilts (tests/imu_sim.hpp turntable_yaw_session)
// lists every turn as a rotation row, and the angle method on that table (reference angles
// filled in) is not SUSPECT: the bias comes from true rests. A slow creep about the vertical
// (0.1 deg/s, under the gyro test's 0.2 deg/s floor) inside a rest is called static, and
// `segment` warns on stderr that the interval rotates (E67).
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "imu_sim.hpp"
#include "imualign/io/imu_log.hpp"
#include "imualign/io/segment_table.hpp"
#include "temp_dir.hpp"

using namespace imualign;

namespace {

int run(const std::string& args, const std::string& out_path) {
  const std::string cmd = std::string(IMUALIGN_CLI) + " " + args + " > " + out_path + " 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(CliTurnsAboutGravity, SegmentFindsEveryYawTurnAndTheAngleMethodAcceptsThem) {
  test::TempDir dir;
  const test::TurnSession ses = test::turntable_yaw_session();
  const TriadModel truth = test::general_gyro();
  const test::TurnLog sim = test::turn_log(ses.steps, truth, 0.003, 0.02, 31);
  const std::string log = dir.file("turntable.csv"), table = dir.file("turntable_segments.csv");
  io::write_imu_csv(log, sim.log);
  ASSERT_EQ(run("segment --log " + log + " --out " + table, dir.file("segment.txt")), 0) << test::read_text(dir.file("segment.txt"));
  const std::string printed = test::read_text(dir.file("segment.txt"));
  EXPECT_NE(printed.find("segment: note: gyro test (E67)"), std::string::npos) << printed;
  EXPECT_EQ(printed.find("warning"), std::string::npos) << printed;
  const io::ImuLog read_back = io::read_imu_csv(log);
  io::SegmentTableReadOptions lax;
  lax.require_reference = false;
  io::SegmentTable seg = io::read_segment_table(table, read_back, lax);
  // Each turn inside exactly one rotation (or constant-rate) row; the reference filled in.
  for (std::size_t k = 1, turn = 0; k < ses.steps.size(); k += 2, ++turn) {
    const std::size_t first = sim.step_first[k], end = sim.step_first[k + 1];
    int rows = 0;
    for (auto& s : seg.segments) {
      if (s.kind == calib::SegmentKind::kStatic || s.first >= end || s.first + s.count <= first) continue;
      ++rows;
      EXPECT_TRUE(s.kind == calib::SegmentKind::kRotation || s.kind == calib::SegmentKind::kConstantRate) << "turn " << turn + 1;
      EXPECT_LE(s.first, first) << "turn " << turn + 1;
      EXPECT_GE(s.first + s.count, end) << "turn " << turn + 1;
      s.reference_axis = sim.turn_rad[turn].normalized();
      s.reference_angle_rad = sim.turn_rad[turn].norm();
      s.label = "turn" + std::to_string(turn + 1);
    }
    EXPECT_EQ(rows, 1) << "turn " << turn + 1 << (ses.yaw[turn] ? " (about the vertical)" : " (tilt)");
  }
  io::write_segment_table(table, seg.segments, log);
  const std::string cal = dir.file("cal.json"), out = dir.file("calibrate.txt");
  EXPECT_EQ(run("calibrate --method angle --log " + log + " --segments-table " + table + " --out " + cal, out), 0)
      << test::read_text(out);
  EXPECT_NE(test::read_text(out).find("residual check: chi2"), std::string::npos) << test::read_text(out);
}

TEST(CliTurnsAboutGravity, SegmentWarnsWhenAStaticIntervalRotates) {
  test::TempDir dir;
  test::TurnSession ses;
  ses.rest(5.0);
  ses.turn(Eigen::Vector3d::UnitX(), 90, 1.5);
  ses.rest(5.0);
  ses.yaw_turn(3.0, 31.0, 0.5);  // 0.1 deg/s for 30 s: below the gyro test's floor
  ses.rest(5.0);
  ses.turn(Eigen::Vector3d::UnitY(), 90, 1.5);
  ses.rest(5.0);
  const test::TurnLog sim = test::turn_log(ses.steps, test::general_gyro(), 0.003, 0.02, 8);
  const std::string log = dir.file("creep.csv");
  io::write_imu_csv(log, sim.log);
  ASSERT_EQ(run("segment --log " + log, dir.file("segment.txt")), 0) << test::read_text(dir.file("segment.txt"));
  const std::string printed = test::read_text(dir.file("segment.txt"));
  // The rest, creep and rest form interval 2 (t_s about 6.5 to 47.5).
  EXPECT_NE(printed.find("segment: warning: static interval 2 (t_s 6."), std::string::npos) << printed;
  EXPECT_NE(printed.find("rotates: the gyro integrates 3."), std::string::npos) << printed;
  EXPECT_EQ(printed.find("static interval 1 ("), std::string::npos) << printed;
  EXPECT_EQ(printed.find("static interval 3 ("), std::string::npos) << printed;
}
