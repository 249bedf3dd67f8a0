// Issue 12, items 2, 3 and 6 at the library level: file identity by device and inode,
// AtomicFile on links, devices and long names, the last guards against non-finite numbers
// in the JSON and CSV writers, and the C header's comment escaping and float range.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>

#include "imualign/core/errors.hpp"
#include "imualign/io/atomic_file.hpp"
#include "imualign/io/c_header.hpp"
#include "imualign/io/csv.hpp"
#include "imualign/io/json.hpp"
#include "imualign/io/segment_table.hpp"
#include "temp_dir.hpp"

using namespace imualign;
namespace fs = std::filesystem;

namespace {

std::string refusal(const std::vector<io::NamedFile>& in, const std::vector<io::NamedFile>& out) {
  try {
    io::check_distinct_files(in, out);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FilesGuard, SameFileByNameLinkHardLinkAndDotDot) {
  test::TempDir dir;
  const std::string a = dir.write("a.csv", "data\n");
  fs::create_symlink(a, dir.file("sym.csv"));
  fs::create_hard_link(a, dir.file("hard.csv"));
  fs::create_directory(dir.file("d"));
  for (const std::string& out : {a, dir.file("sym.csv"), dir.file("hard.csv"), dir.file("d") + "/../a.csv"}) {
    const std::string msg = refusal({{"--in", a}}, {{"--out", out}});
    EXPECT_NE(msg.find("the output --out is the same file as the input --in"), std::string::npos) << out << ": " << msg;
  }
  EXPECT_EQ(refusal({{"--in", a}}, {{"--out", dir.file("b.csv")}}), "");
  // Two outputs that do not exist yet, named differently.
  const std::string msg = refusal({}, {{"--out", dir.file("x.json")}, {"--truth", dir.file("d") + "/../x.json"}});
  EXPECT_NE(msg.find("the output --truth is the same file as the output --out"), std::string::npos) << msg;
  EXPECT_EQ(refusal({}, {{"--out", dir.file("x.json")}, {"--truth", dir.file("y.json")}}), "");
  EXPECT_EQ(refusal({{"--in", a}}, {{"--out", "-"}}), "");  // stdout is not a file name
  // Character devices lose nothing: never a clash.
  EXPECT_EQ(refusal({}, {{"--out", "/dev/null"}, {"--truth", "/dev/null"}}), "");
  EXPECT_EQ(fs::file_size(a), 5u);
}

TEST(FilesGuard, AtomicFileFollowsALinkAndKeepsIt) {
  test::TempDir dir;
  fs::create_directory(dir.file("real"));
  const std::string target = dir.write("real/t.txt", "old\n");
  fs::create_symlink("real/t.txt", dir.file("link.txt"));
  io::write_file_atomic(dir.file("link.txt"), "new\n");
  EXPECT_TRUE(fs::is_symlink(dir.file("link.txt")));
  EXPECT_EQ(test::read_text(target), "new\n");
  // A dangling link gets its target created.
  fs::create_symlink("real/fresh.txt", dir.file("dangling.txt"));
  io::write_file_atomic(dir.file("dangling.txt"), "x\n");
  EXPECT_TRUE(fs::is_symlink(dir.file("dangling.txt")));
  EXPECT_EQ(test::read_text(dir.file("real/fresh.txt")), "x\n");
}

TEST(FilesGuard, AtomicFileTakesANameOfNameMaxBytes) {
  test::TempDir dir;
  const long name_max = ::pathconf(dir.file("").c_str(), _PC_NAME_MAX);
  ASSERT_GT(name_max, 20);
  const std::string name(static_cast<std::size_t>(name_max), 'n');
  io::write_file_atomic(dir.file(name), "long\n");
  EXPECT_EQ(test::read_text(dir.file(name)), "long\n");
  EXPECT_EQ(dir.count(), 1u);  // no temporary left
}

TEST(FilesGuard, AtomicFileWritesADeviceInPlace) {
  test::TempDir dir;
  // A device node of our own (needs root), so that a regression can only replace this copy.
  const std::string null_dev = dir.file("null"), full_dev = dir.file("full");
  if (::mknod(null_dev.c_str(), S_IFCHR | 0666, makedev(1, 3)) != 0 ||
      ::mknod(full_dev.c_str(), S_IFCHR | 0666, makedev(1, 7)) != 0) {
    GTEST_SKIP() << "cannot make device nodes (not root)";
  }
  io::write_file_atomic(null_dev, "gone\n");
  EXPECT_TRUE(fs::is_character_file(null_dev));
  try {
    io::write_file_atomic(full_dev, std::string(100000, 'x'));
    ADD_FAILURE() << "writing /dev/full must fail";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_character_file(full_dev));
  EXPECT_EQ(dir.count(), 0u);  // no regular file appeared
}

TEST(FilesGuard, JsonAndCsvWritersRefuseNonFiniteNumbers) {
  io::Json j;
  j["a"] = {{"b", {1.0, std::numeric_limits<double>::quiet_NaN()}}};
  try {
    (void)io::dump(j);
    ADD_FAILURE() << "dump must refuse NaN";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'/a/b/1'"), std::string::npos) << e.what();
  }
  j["a"] = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)io::dump(j), std::invalid_argument);
  j["a"] = nullptr;  // an explicit null is fine
  EXPECT_NO_THROW((void)io::dump(j));
  char buf[64];
  EXPECT_THROW(io::format_fixed(buf, std::numeric_limits<double>::infinity(), 9), std::invalid_argument);
  EXPECT_THROW(io::format_fixed(buf, -std::numeric_limits<double>::quiet_NaN(), 3), std::invalid_argument);
  EXPECT_EQ(std::string(buf, io::format_fixed(buf, 1.797e308, 3)), "1.797e+308");  // finite: written
}

TEST(FilesGuard, CommentTextCannotLeaveTheComment) {
  EXPECT_EQ(io::c_comment_text("a */ b"), "a *\\x2f b");
  EXPECT_EQ(io::c_comment_text("x\ny"), "x\\x0ay");
  EXPECT_EQ(io::c_comment_text("caf\xc3\xa9"), "caf\\xc3\\xa9");
  EXPECT_EQ(io::c_comment_text("/*"), "/\\x2a");
  EXPECT_EQ(io::c_comment_text("?\?/"), "?\\x3f/");  // "?\?" is "??" without a trigraph warning
  EXPECT_EQ(io::c_comment_text("a\\"), "a\\x5c");
  // Random bytes (seeded): nothing that ends or opens a comment, no control or non-ASCII byte.
  std::mt19937 rng(12);
  std::uniform_int_distribution<int> byte(0, 255), len(0, 40);
  for (int k = 0; k < 20000; ++k) {
    std::string s(static_cast<std::size_t>(len(rng)), ' ');
    for (char& c : s) c = static_cast<char>(byte(rng) % 3 == 0 ? "*/?\\\n"[byte(rng) % 5] : byte(rng));
    const std::string e = io::c_comment_text(s);
    ASSERT_EQ(e.find("*/"), std::string::npos) << e;
    ASSERT_EQ(e.find("/*"), std::string::npos) << e;
    ASSERT_EQ(e.find("??"), std::string::npos) << e;
    for (char c : e) ASSERT_TRUE(static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x7f) << e;
    // The text before a "*" at the end cannot join the "*/" that closes the comment line:
    // the header always puts a newline after the text.
  }
}

TEST(FilesGuard, CHeaderRefusesNumbersBeyondFloat) {
  TriadModel m;
  m.M.setIdentity();
  m.b_rad_s = Eigen::Vector3d(1e300, 0, 0);
  io::CHeaderOptions as_float;
  as_float.scalar = io::HeaderScalar::kFloat;  // doubles (the default) hold 1e300
  try {
    (void)io::calibration_c_header(m, as_float);
    ADD_FAILURE() << "a bias beyond float must be refused in a float header";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("outside the float range"), std::string::npos) << e.what();
  }
  m.b_rad_s = Eigen::Vector3d(0.001, 0, 0);
  io::CHeaderOptions o;
  o.source = "evil */ #error x\n";
  const std::string h = io::calibration_c_header(m, o);
  EXPECT_EQ(h.find("evil */"), std::string::npos);
  EXPECT_NE(h.find("evil *\\x2f #error x\\x0a"), std::string::npos) << h;
}

TEST(FilesGuard, SegmentTableKeepsTheLogPathOnItsCommentLine) {
  const std::string t = io::format_segment_table({}, "a\nt_s,evil");
  EXPECT_EQ(t.find("\nt_s,evil"), std::string::npos) << t;
  EXPECT_NE(t.find("log=a\\x0at_s,evil"), std::string::npos) << t;
}
