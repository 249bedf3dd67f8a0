// Issue 12, item 2: SIGINT, SIGTERM and SIGHUP sent to `imualign apply` while it writes
// remove the temporary file (only SIGKILL may leave one): the process dies of the signal,
// no *.tmp-* file is left, and the output name holds the previous file or nothing.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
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
    // The test runner may have set these to be ignored; the CLI keeps an ignored signal ignored.
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::signal(sig, SIG_DFL);
    execl(IMUALIGN_CLI, IMUALIGN_CLI, "apply", "--calibration", cal.c_str(), "--in", in.c_str(), "--out", out.c_str(),
          "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

std::size_t temporaries(const std::string& dir) {
  std::size_t n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    n += e.path().filename().string().find(".tmp-") != std::string::npos ? 1 : 0;
  }
  return n;
}

}  // namespace

TEST(SignalApply, RemovesTheTemporaryFile) {
  imualign::test::TempDir dir;
  const imualign::test::ApplyFixture fx = imualign::test::write_apply_fixture(dir, 1500000);
  const std::string& in = fx.in;
  const std::string& cal = fx.cal;
  const std::string folder = std::filesystem::path(in).parent_path().string();
  int caught_midway = 0;
  for (int sig : {SIGTERM, SIGINT, SIGHUP, SIGTERM, SIGINT, SIGHUP}) {
    const std::string out = dir.file("out.csv");
    dir.write("out.csv", "previous contents\n");
    const pid_t pid = spawn_apply(cal, in, out);
    // Wait until the temporary exists (the output is being written), then signal.
    const auto t0 = std::chrono::steady_clock::now();
    while (temporaries(folder) == 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    const bool writing = temporaries(folder) > 0;
    kill(pid, sig);
    int status = 0;
    waitpid(pid, &status, 0);
    if (writing && WIFSIGNALED(status)) {
      ++caught_midway;
      EXPECT_EQ(WTERMSIG(status), sig) << "the process must die of the signal it was sent";
    }
    EXPECT_EQ(temporaries(folder), 0u) << "signal " << sig << " left a temporary file";
    const std::string got = imualign::test::read_text(out);
    EXPECT_TRUE(got == "previous contents\n" || (WIFEXITED(status) && WEXITSTATUS(status) == 0))
        << "signal " << sig << ": the output name holds neither the previous file nor a complete output";
  }
  std::printf("%d of 6 runs were signalled while writing\n", caught_midway);
  EXPECT_GE(caught_midway, 4);
}
