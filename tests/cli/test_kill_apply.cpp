// Issue 7, point 4: killing `imualign apply` (SIGKILL) at random points 20 times never
// leaves a partial file under the output name: it holds either the previous file or the
// complete output.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <thread>

#include "apply_fixture.hpp"
#include "temp_dir.hpp"

namespace {

pid_t spawn_apply(const std::string& cal, const std::string& in, const std::string& out) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, STDERR_FILENO);
    ::dup2(devnull, STDOUT_FILENO);
    execl(IMUALIGN_CLI, IMUALIGN_CLI, "apply", "--calibration", cal.c_str(), "--in", in.c_str(), "--out", out.c_str(),
          "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return status;
}

}  // namespace

TEST(KillApply, NeverLeavesAPartialOutput) {
  imualign::test::TempDir dir;
  // A log of 400k rows (about 22 MB) and a calibration file.
  const imualign::test::ApplyFixture fx = imualign::test::write_apply_fixture(dir, 400000);
  const std::string& in = fx.in;
  const std::string& cal = fx.cal;
  // The complete output, for comparison.
  const std::string full_path = dir.file("full.csv");
  ASSERT_EQ(wait_exit(spawn_apply(cal, in, full_path)), 0);
  const std::string full = imualign::test::read_text(full_path);
  ASSERT_GT(full.size(), std::filesystem::file_size(in) / 2);  // the log's size
  // Time one complete run to spread the kills over it.
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(wait_exit(spawn_apply(cal, in, dir.file("timing.csv"))), 0);
  const double run_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> when(0.0, 1.1 * run_ms);
  int killed_midway = 0;
  for (int i = 0; i < 20; ++i) {
    const std::string out = dir.file("out" + std::to_string(i) + ".csv");
    const bool had_previous = i % 2 == 1;
    const std::string previous = "previous contents\n";
    if (had_previous) dir.write("out" + std::to_string(i) + ".csv", previous);
    const pid_t pid = spawn_apply(cal, in, out);
    std::this_thread::sleep_for(std::chrono::microseconds(static_cast<long>(1000 * when(rng))));
    kill(pid, SIGKILL);
    const int status = wait_exit(pid);
    const bool was_killed = WIFSIGNALED(status);
    killed_midway += was_killed ? 1 : 0;
    if (std::filesystem::exists(out)) {
      const std::string got = imualign::test::read_text(out);
      EXPECT_TRUE(got == full || (had_previous && got == previous))
          << "run " << i << ": a partial file of " << got.size() << " bytes under the output name";
    } else {
      EXPECT_FALSE(had_previous) << "run " << i << ": the previous file was removed";
      EXPECT_TRUE(was_killed);
    }
  }
  std::printf("%d of 20 runs were killed before they finished (one run takes %.0f ms)\n", killed_midway, run_ms);
  EXPECT_GE(killed_midway, 10);
}
