// Streaming correction: row count, byte-identical time stamps and other columns, the
// corrected values against the model, and no output file when the input is bad.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <random>
#include <limits>
#include <sstream>

#include "imualign/core/decomposition.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/core/units.hpp"
#include "imualign/io/correct_log.hpp"
#include "imualign/io/csv.hpp"
#include "imualign/io/gyro_log.hpp"
#include "temp_dir.hpp"

using namespace imualign;
using ::testing::HasSubstr;

namespace {

TriadModel model() {
  TriadModel m;
  m.M = compose(Eigen::Vector3d(1.01, 0.99, 1.002), Eigen::Vector3d(0.001, -0.002, 0.0015),
                rotation_from_vector(Eigen::Vector3d(0.02, -0.01, 0.03)));
  m.b_rad_s = units::dps_to_rad_s(1.0) * Eigen::Vector3d(0.2, -0.1, 0.05);
  return m;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string l;
  while (std::getline(ss, l)) out.push_back(l);
  return out;
}

}  // namespace

TEST(CorrectLog, PreservesRowsTimeAndOtherColumnsAndInvertsTheModel) {
  test::TempDir dir;
  const TriadModel m = model();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-300, 300);
  std::ostringstream in;
  in << "# imualign-log v1\nt_s,gyro_x_dps,temp_c,gyro_y_dps,gyro_z_dps\n";
  std::vector<Eigen::Vector3d> truth;
  for (int k = 0; k < 5000; ++k) {
    const Eigen::Vector3d w_dps(u(rng), u(rng), u(rng));
    truth.push_back(w_dps);
    const Eigen::Vector3d g_dps = m.M * w_dps + m.b_rad_s * units::kDegPerRad;
    char t[32];
    std::snprintf(t, sizeof t, "%.7f", 1000.0 + k * 0.0005);
    in.precision(17);
    in << t << "," << g_dps(0) << ",21." << (k % 10) << "," << g_dps(1) << "," << g_dps(2) << "\n";
  }
  const std::string input = dir.write("in.csv", in.str());
  io::CorrectLogOptions o;
  o.provenance = "corrected by test";
  const auto stats = io::correct_log(input, dir.file("out.csv"), make_correction(m), o);
  EXPECT_EQ(stats.rows, 5000u);
  const auto a = lines_of(test::read_text(input));
  const auto b = lines_of(test::read_text(dir.file("out.csv")));
  ASSERT_EQ(b.size(), a.size() + 1);  // one provenance comment added
  EXPECT_EQ(b[0], a[0]);
  EXPECT_EQ(b[1], "# corrected by test");
  EXPECT_EQ(b[2], a[1]);
  for (std::size_t k = 2; k < a.size(); ++k) {
    // Time stamp and the temperature column byte for byte.
    EXPECT_EQ(a[k].substr(0, a[k].find(',')), b[k + 1].substr(0, b[k + 1].find(',')));
    std::vector<std::string_view> fa, fb;
    std::vector<std::size_t> oa, ob;
    io::split_fields(a[k], fa, oa);
    io::split_fields(b[k + 1], fb, ob);
    EXPECT_EQ(fa[2], fb[2]);
    const Eigen::Vector3d w(std::stod(std::string(fb[1])), std::stod(std::string(fb[3])), std::stod(std::string(fb[4])));
    EXPECT_LT((w - truth[k - 2]).cwiseAbs().maxCoeff(), 1e-8) << "row " << k;
  }
  // The corrected log reads back as a log.
  EXPECT_EQ(io::read_gyro_log(dir.file("out.csv")).t_s.size(), 5000u);
}

TEST(CorrectLog, RadPerSecondLogsUseTheirOwnUnit) {
  test::TempDir dir;
  const TriadModel m = model();
  const Eigen::Vector3d w(0.5, -1.0, 2.0);
  const Eigen::Vector3d g = m.measure(w);
  char text[256];
  std::snprintf(text, sizeof text, "t_s,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s\n0,%.17g,%.17g,%.17g\n", g(0), g(1), g(2));
  io::correct_log(dir.write("in.csv", text), dir.file("out.csv"), make_correction(m));
  const auto log = io::read_gyro_log(dir.write("copy.csv", test::read_text(dir.file("out.csv")) + "1,0,0,0\n"));
  EXPECT_LT((log.rate_sensor_rad_s[0] - w).norm(), 1e-8);
}

TEST(CorrectLog, BadInputLeavesNoOutput) {
  const char* header = "t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "in.csv:1: empty file"},
      {std::string(header), "header but no data rows"},
      {std::string("t_s,gyro_x_dps,gyro_y_dps\n0,1,2\n"), "in.csv:1: header: only 2 of the columns"},
      {std::string(header) + "0,1,2,3\n1,1,x,3\n", "in.csv:3:5: column 'gyro_y_dps': expected a number, found 'x'"},
      {std::string(header) + "0,1,2,3\n1,inf,2,3\n", "in.csv:3:3: column 'gyro_x_dps': expected a finite number"},
      {std::string(header) + "0,1,2,3\n1,1,2\n", "in.csv:3: expected 4 comma-separated fields"},
      {std::string(header) + "0,1,2,3\n-1,1,2,3\n", "in.csv:3:1: column 't_s': time must increase strictly"},
      {std::string(header) + "0,1,2,3\n\n", "in.csv:3:1: empty line"},
  };
  for (const auto& [text, expected] : cases) {
    test::TempDir dir;
    const std::string in = dir.write("in.csv", text);
    try {
      io::correct_log(in, dir.file("out.csv"), make_correction(model()));
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr(expected));
    }
    EXPECT_EQ(dir.count(), 1u) << "output or temporary file left behind for: " << expected;
  }
}

TEST(CorrectLog, ParseOnlyBaselineCountsRows) {
  test::TempDir dir;
  const auto in = dir.write("in.csv", "t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n0,1,2,3\n1,1,2,3\n2,1,2,3\n");
  EXPECT_EQ(io::parse_log_only(in).rows, 3u);
}

TEST(FormatFixed, RoundsAndFallsBack) {
  char buf[64];
  const auto f = [&](double v, int d) { return std::string(buf, io::format_fixed(buf, v, d)); };
  EXPECT_EQ(f(0.0, 3), "0.000");
  EXPECT_EQ(f(-0.0004, 3), "0.000");
  EXPECT_EQ(f(-0.0006, 3), "-0.001");
  EXPECT_EQ(f(123.456789, 4), "123.4568");
  EXPECT_EQ(f(-7.5, 0), "-8");
  EXPECT_EQ(f(1e20, 9), "1e+20");
  EXPECT_EQ(f(0.1234567891, 9), "0.123456789");
}

TEST(CorrectLog, ErrorsDeepInABigFileNameTheRightLine) {
  // Several 4 MiB blocks, each corrected in two halves on two threads: the line numbers
  // of errors and the time check across the seams must be those of a sequential read.
  test::TempDir dir;
  std::string text = "# comment\nt_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n";
  const int rows = 400000;  // about 13 MB
  std::vector<std::size_t> starts;
  for (int k = 0; k < rows; ++k) {
    starts.push_back(text.size());
    char row[96];
    std::snprintf(row, sizeof row, "%.6f,%.9f,%.9f,%.9f\n", k * 0.001, 0.5 + k * 1e-7, -0.25, 1.0 / (k + 1));
    text += row;
  }
  io::read_gyro_log(dir.write("ok.csv", text));  // the good file reads
  EXPECT_EQ(io::correct_log(dir.file("ok.csv"), dir.file("ok_out.csv"), make_correction(model())).rows,
            static_cast<std::uint64_t>(rows));
  for (int bad_row : {1, 123456, 200000, 333333, rows - 1}) {
    std::string broken = text;
    broken[starts[static_cast<std::size_t>(bad_row)]] = '-';  // time jumps backwards (negative)
    const std::string in = dir.write("bad.csv", broken);
    try {
      io::correct_log(in, dir.file("out.csv"), make_correction(model()));
      ADD_FAILURE() << "accepted a time step backwards at row " << bad_row;
    } catch (const InputError& e) {
      const std::string want = "bad.csv:" + std::to_string(bad_row + 3) + ":";
      EXPECT_THAT(e.what(), HasSubstr(want)) << bad_row;
      EXPECT_THAT(e.what(), HasSubstr("time must increase strictly")) << bad_row;
    }
  }
  // Every row is corrected, in order, across all seams.
  const auto log = io::read_gyro_log(dir.file("ok_out.csv"));
  ASSERT_EQ(log.t_s.size(), static_cast<std::size_t>(rows));
  for (int k = 0; k < rows; k += 997) EXPECT_NEAR(log.t_s[static_cast<std::size_t>(k)], k * 0.001, 1e-12);
}

TEST(FormatFixed, RandomValuesRoundTripWithinHalfAUnitOfTheLastPlace) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> mag(-12, 6);
  std::uniform_int_distribution<int> dec(0, 12);
  char buf[64];
  for (int i = 0; i < 200000; ++i) {
    const double v = (rng() & 1 ? -1 : 1) * std::pow(10.0, mag(rng));
    const int d = dec(rng);
    const std::string s(buf, io::format_fixed(buf, v, d));
    const double back = std::stod(s);
    const double unit = std::pow(10.0, -d);
    EXPECT_LE(std::fabs(back - v), 0.5 * unit * (1 + 1e-9) + 4 * std::numeric_limits<double>::epsilon() * std::fabs(v))
        << s << " for " << v << " with " << d << " decimals";
    if (std::fabs(v) * std::pow(10.0, d) >= 1e15) continue;  // documented fallback: shortest form
    const auto point = s.find('.');
    EXPECT_EQ(point == std::string::npos ? 0 : static_cast<int>(s.size() - point - 1), d) << s;
  }
}

TEST(CorrectLog, FileLargerThanMemoryWithoutLineEndsIsRefusedQuickly) {
  // A sparse 64 GiB file of NUL bytes (no line end): both readers stop after 1 MiB.
  test::TempDir dir;
  const std::string p = dir.file("huge.csv");
  {
    std::FILE* f = std::fopen(p.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    ASSERT_EQ(::ftruncate(::fileno(f), 64LL << 30), 0);
    std::fclose(f);
  }
  try {
    io::correct_log(p, dir.file("out.csv"), make_correction(model()));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("line longer than 1048576 bytes"));
  }
  EXPECT_THROW(io::read_gyro_log(p), InputError);
  EXPECT_EQ(dir.count(), 1u);
}

// apply's accelerometer columns come from the column-unit table, as the IMU log reader's:
// m_s2, g and mg (g and mg at the caller's standard gravity), all three of one unit.
TEST(CorrectLog, AccelColumnsFromTheColumnUnitTable) {
  const double g = 9.81;
  const auto find = [&](std::vector<std::string> cols) { return io::find_accel_columns(cols, g, "log.csv", 1); };
  const io::AccelColumns si = find({"t_s", "gyro_x_dps", "accel_z_m_s2", "accel_x_m_s2", "accel_y_m_s2"});
  ASSERT_TRUE(si.present);
  EXPECT_EQ(si.columns, (std::array<std::size_t, 3>{3, 4, 2}));
  EXPECT_EQ(si.to_m_s2, 1.0);
  EXPECT_EQ(find({"accel_x_g", "accel_y_g", "accel_z_g"}).to_m_s2, g);
  EXPECT_DOUBLE_EQ(find({"accel_x_mg", "accel_y_mg", "accel_z_mg"}).to_m_s2, g * 1e-3);
  EXPECT_FALSE(find({"t_s", "gyro_x_dps", "acc_x_m_s2", "acc_y_m_s2", "acc_z_m_s2", "mag_x_g"}).present);
  const auto error = [&](std::vector<std::string> cols) {
    try {
      (void)find(cols);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error({"accel_x_g", "accel_y_g"}), "log.csv:1: header: the accelerometer columns accel_{x,y,z}_g are incomplete: give all three or none");
  EXPECT_EQ(error({"accel_x_m_s2", "accel_y_m_s2", "accel_z_m_s2", "accel_x_g", "accel_y_g", "accel_z_g"}),
            "log.csv:1: header: accelerometer columns in two units (_m_s2 and _g)");
}
