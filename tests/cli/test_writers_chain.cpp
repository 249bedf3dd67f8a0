// The CLI's result files read back by the io readers (issue 11 item 4): each command's
// --json / --out file, read with its one reader, holds the values the command prints in
// its table (to the table's printed digits), and the consumer commands take the file:
// budget --out -> impact --budget (the same error as the figure given by hand), allan
// --out -> plan --allan-csv (the curve's own column names), allan --json -> report.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "imualign/core/units.hpp"
#include "imualign/io/allan_json.hpp"
#include "imualign/io/budget_json.hpp"
#include "imualign/io/maneuver_json.hpp"
#include "imualign/io/plan_json.hpp"
#include "temp_dir.hpp"

using namespace imualign;

namespace {

int run(const std::string& args, const std::string& out_path, const std::string& err_path = "") {
  const std::string cmd = std::string(IMUALIGN_CLI) + " " + args + " > " + out_path + " 2>" + (err_path.empty() ? "&1" : err_path);
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string text_of(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The line of `text` starting with `prefix` (empty if none).
std::string line_with(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(prefix, 0) == 0) return line;
  }
  return "";
}

const std::string kCase1 =
    "--package-width-mm 44 --package-length-mm 47 --shelf-width-mm 6 --shelf-height-tolerance-mm 0.2 "
    "--hole-diameter-mm 2.85 --screw-diameter-mm 2 --hole-spacing-x-mm 39.6 --hole-spacing-y-mm 42.6 "
    "--imu-axis-to-frame-deg 1";

}  // namespace

TEST(WritersChain, ImpactFileHoldsThePrintedTable) {
  const test::TempDir dir;
  const std::string args = "impact --rate-dps 10,-20,100 --misalignment-deg 1,0.5,2";
  ASSERT_EQ(run(args + " --json", dir.file("impact.json")), 0);
  ASSERT_EQ(run(args, dir.file("impact.txt")), 0);
  const io::ImpactFile f = io::read_impact_json(dir.file("impact.json"));
  EXPECT_TRUE(f.worst_over_direction);
  const std::string table = text_of(dir.file("impact.txt"));
  const char* names[3] = {"  x ", "  y ", "  z "};
  for (int i = 0; i < 3; ++i) {
    const std::string line = line_with(table, names[i]);
    char axis[8];
    double motion, reported, error, on, cross;
    ASSERT_EQ(std::sscanf(line.c_str(), "%7s %lf %lf %lf %lf %lf", axis, &motion, &reported, &error, &on, &cross), 6) << line;
    // %.6g in the table: 6 significant digits.
    const auto near = [](double printed, double si) { EXPECT_NEAR(printed, si * units::kDegPerRad, 6e-6 * std::abs(printed) + 1e-12); };
    near(motion, f.motion_global(i));
    near(reported, f.reported(i));
    near(error, f.error(i));
    near(on, f.on_axis_error(i));
    near(cross, f.cross_axis_total(i));
  }
}

TEST(WritersChain, BudgetFileHoldsThePrintedFiguresAndFeedsImpact) {
  const test::TempDir dir;
  ASSERT_EQ(run("budget " + kCase1 + " --samples 2000 --out " + dir.file("budget.json"), dir.file("budget.txt"), dir.file("budget.err")), 0);
  const io::BudgetFile b = io::read_budget_json(dir.file("budget.json"));
  const std::string table = text_of(dir.file("budget.txt"));
  double psi_sys, psi_imu, psi_t;
  ASSERT_EQ(std::sscanf(line_with(table, "  Psi_SYS").c_str(), "  Psi_SYS = %lf deg (largest), Psi_IMU = %lf deg, Psi_T = %lf", &psi_sys,
                        &psi_imu, &psi_t),
            3);
  EXPECT_NEAR(psi_t, units::rad_to_deg(b.psi_total_rad), 5e-5);  // %.4f
  EXPECT_NEAR(psi_sys, units::rad_to_deg(b.psi_sys_rad), 5e-5);
  EXPECT_NEAR(psi_t, 1.30, 0.005);  // docs/math.md worked case 1
  const char* names[3] = {"  x ", "  y ", "  z "};
  for (int i = 0; i < 3; ++i) {
    char axis[8];
    double mount, worst, rss;
    ASSERT_EQ(std::sscanf(line_with(table, names[i]).c_str(), "%7s %lf %lf %lf", axis, &mount, &worst, &rss), 4);
    EXPECT_NEAR(mount, units::rad_to_deg(b.gyros[i].mount_worst_rad), 5e-5);
    EXPECT_NEAR(worst, units::rad_to_deg(b.gyros[i].worst_case_rad), 5e-5);
    EXPECT_NEAR(rss, units::rad_to_deg(b.gyros[i].rss_rad), 5e-5);
  }
  // impact --budget with the rss figure gives exactly what the same angles give by hand.
  ASSERT_EQ(run("impact --budget " + dir.file("budget.json") + " --budget-figure rss --rate-dps 0,0,100 --json", dir.file("ib.json")), 0);
  char by_hand[256];
  std::snprintf(by_hand, sizeof by_hand, "%.17g,%.17g,%.17g", units::rad_to_deg(b.gyros[0].rss_rad),
                units::rad_to_deg(b.gyros[1].rss_rad), units::rad_to_deg(b.gyros[2].rss_rad));
  ASSERT_EQ(run(std::string("impact --misalignment-deg ") + by_hand + " --rate-dps 0,0,100 --json", dir.file("im.json")), 0);
  const io::ImpactFile from_file = io::read_impact_json(dir.file("ib.json"));
  const io::ImpactFile from_hand = io::read_impact_json(dir.file("im.json"));
  EXPECT_LE((from_file.error - from_hand.error).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_GT(from_file.error.cwiseAbs().maxCoeff(), 0.0);
}

TEST(WritersChain, AllowableFileHoldsThePrintedBound) {
  const test::TempDir dir;
  const std::string args = "allowable --angle-deg 0,0,30 --error-limit-deg 1";
  ASSERT_EQ(run(args + " --json", dir.file("a.json")), 0);
  ASSERT_EQ(run(args, dir.file("a.txt")), 0);
  const io::AllowableFile a = io::read_allowable_json(dir.file("a.json"));
  double all = 0.0;
  ASSERT_EQ(std::sscanf(line_with(text_of(dir.file("a.txt")), "All six").c_str(), "All six cross-axis terms at once, worst signs: %lf", &all), 1);
  EXPECT_NEAR(all, units::rad_to_deg(a.combined_all_rad), 5e-5);
  // docs/math.md worked case 2: phi_yz <= 1.91 deg.
  EXPECT_NEAR(units::rad_to_deg(a.cross_axis_rad(1, 2)), 1.91, 0.005);
}

TEST(WritersChain, AllanFileAndCurveFeedReportAndPlan) {
  const test::TempDir dir;
  ASSERT_EQ(run("simulate --schedule " + std::string(IMUALIGN_SOURCE_DIR) + "/tests/cli/data/static_600s.json --sample-rate-hz 100 --seed 5 --out " +
                    dir.file("static.csv") + " --quiet",
                dir.file("sim.txt")),
            0);
  ASSERT_EQ(run("allan --in " + dir.file("static.csv") + " --taus octave --json --quiet --out " + dir.file("curve.csv"), dir.file("allan.json"),
                dir.file("allan.err")),
            0);
  const io::AllanFile a = io::read_allan_json(dir.file("allan.json"));
  ASSERT_EQ(a.channels.size(), 3u);
  // stderr: "allan: gyro_x_dps: arw_deg_rthr 0.3012, ..." (%.4g) is the file's ARW.
  const std::string err = text_of(dir.file("allan.err"));
  for (const io::AllanFileChannel& c : a.channels) {
    ASSERT_TRUE(c.terms.has_value());
    const std::string line = line_with(err, "allan: " + c.column + ": arw_deg_rthr");
    double arw = 0.0;
    ASSERT_EQ(std::sscanf(line.c_str() + ("allan: " + c.column + ": arw_deg_rthr").size(), "%lf", &arw), 1) << line;
    EXPECT_NEAR(arw, units::rad_rts_to_deg_rthr(c.terms->N.value), 5e-4 * arw);
    EXPECT_NEAR(arw, 0.3, 0.03);  // the simulated ADIS16485-class ARW
  }
  ASSERT_EQ(run("report --allan " + dir.file("allan.json") + " --out " + dir.file("report.html"), dir.file("report.txt")), 0);
  // plan reads the curve CSV by its own column names, the largest of the three axes.
  ASSERT_EQ(run("plan --allan-csv " + dir.file("curve.csv") + " --allan-column gyro_x_oadev_deg_h,gyro_y_oadev_deg_h,gyro_z_oadev_deg_h --json",
                dir.file("plan.json")),
            0)
      << text_of(dir.file("plan.json"));
  const io::PlanFile p = io::read_plan_json(dir.file("plan.json"));
  EXPECT_EQ(p.noise_source, dir.file("curve.csv"));
  EXPECT_NEAR(units::rad_s_to_deg_h(p.required_noise_rad_s), 62.83, 0.01);  // worked case 3 defaults
  // The averaging time lies where the file's largest curve crosses the requirement.
  double below = 0.0;
  for (const io::AllanFilePoint& q : a.channels[0].points) {
    double worst = 0.0;
    for (const io::AllanFileChannel& c : a.channels) worst = std::max(worst, c.points[&q - &a.channels[0].points[0]].dev);
    if (worst <= p.required_noise_rad_s) {
      below = q.tau_s;
      break;
    }
  }
  ASSERT_GT(below, 0.0);
  EXPECT_LE(p.averaging_time_s, below);
  EXPECT_GT(p.averaging_time_s, below / 2.0);  // octave grid: the crossing is within the last octave
}
