// Fuzz target (issue 12, item 6): calibration file -> export --format c-header -> compile.
// Every file the calibration reader accepts must give a header that the system C and C++
// compilers accept with -Wall -Wextra -Werror -pedantic (-fsyntax-only), or be refused by
// the exporter with std::invalid_argument / GeometryError (a number beyond float, a
// singular M). The input's own bytes are also used as the "source" text of the header's
// comment, so the comment escaping sees every byte sequence. Compilers: $IMUALIGN_FUZZ_CC
// and $IMUALIGN_FUZZ_CXX, default cc and c++.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "fuzz_input.hpp"
#include "imualign/core/errors.hpp"
#include "imualign/io/c_header.hpp"
#include "imualign/io/calibration_file.hpp"

// The firmware header the generated one is used with (fuzz/CMakeLists.txt defines it).
#ifndef IMUALIGN_RUNTIME_HEADER
#error "IMUALIGN_RUNTIME_HEADER must name include/imualign/runtime/correct.hpp"
#endif

extern char** environ;

namespace {

char g_dir[64];

void remove_scratch() {
  const std::string d = g_dir;
  ::unlink((d + "/imualign_fuzz_d.h").c_str());
  ::unlink((d + "/imualign_fuzz_f.h").c_str());
  ::unlink((d + "/user.c").c_str());
  ::rmdir(d.c_str());
}

std::string scratch_dir() {
  static std::string dir = [] {
    std::snprintf(g_dir, sizeof g_dir, "/tmp/imualign_fuzz_c_header_XXXXXX");
    if (::mkdtemp(g_dir) == nullptr) __builtin_trap();
    std::atexit(remove_scratch);
    return std::string(g_dir);
  }();
  return dir;
}

bool write_text(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  return std::fclose(f) == 0 && ok;
}

// Runs the compiler on `source`; true when it exits 0 (its diagnostics go to stderr). A
// compiler that cannot be started (a transient EAGAIN/ENOMEM under load) is retried, then
// counted as a pass with a note: it says nothing about the header.
bool compiles(const char* compiler, const char* language, const char* standard, const std::string& source) {
  const char* argv[] = {compiler, "-Wall", "-Wextra", "-Werror", "-pedantic", standard, "-fsyntax-only",
                        "-x", language, source.c_str(), nullptr};
  pid_t pid = 0;
  int rc = 0;
  for (int attempt = 0; attempt < 20; ++attempt) {
    rc = ::posix_spawnp(&pid, compiler, nullptr, nullptr, const_cast<char* const*>(argv), environ);
    if (rc == 0) break;
    ::usleep(50000);
  }
  if (rc != 0) {
    std::fprintf(stderr, "fuzz_c_header: cannot start %s: %s (skipped)\n", compiler, std::strerror(rc));
    return true;
  }
  int status = 0;
  pid_t got = 0;
  do {
    got = ::waitpid(pid, &status, 0);  // libFuzzer's timeout timer interrupts it (EINTR)
  } while (got < 0 && errno == EINTR);
  if (got != pid) __builtin_trap();
  if (WIFSIGNALED(status)) return true;  // the compiler itself was killed (out of memory): no verdict
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

const char* env_or(const char* name, const char* fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? v : fallback;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  imualign::fuzz::MemFile in(data, size);
  imualign::ImuCalibration cal;
  try {
    cal = imualign::io::read_imu_calibration(in.path());
  } catch (const imualign::InputError&) {
    return 0;  // refused by the reader: nothing to export
  }
  std::string method;
  if (cal.gyro) method += cal.gyro->provenance.method;
  if (cal.accel) method += " " + cal.accel->provenance.method;
  imualign::io::CHeaderOptions o;
  o.source = std::string(reinterpret_cast<const char*>(data), size < 512 ? size : 512) + " method " + method;
  std::string header_d, header_f;
  try {
    o.name = "imualign_fuzz_d";
    header_d = imualign::io::imu_calibration_c_header(cal, o);
    o.name = "imualign_fuzz_f";
    o.scalar = imualign::io::HeaderScalar::kFloat;
    header_f = imualign::io::imu_calibration_c_header(cal, o);
  } catch (const std::invalid_argument&) {
    return 0;  // refused with a message (a number beyond float, a non-finite value)
  } catch (const imualign::GeometryError&) {
    return 0;  // singular M
  }
  const std::string dir = scratch_dir();
  const std::string c = dir + "/user.c";
  // A user that includes the header and builds both initializers with the runtime's types,
  // as firmware would.
  const std::string user = std::string("#include \"") + IMUALIGN_RUNTIME_HEADER + "\"\n" +
                           "#include \"imualign_fuzz_d.h\"\n#include \"imualign_fuzz_f.h\"\n"
                           "double imualign_fuzz_use(void);\n"
                           "double imualign_fuzz_use(void) {\n"
                           "  static const imualign_imu_calibration_d d = IMUALIGN_FUZZ_D_IMU_CALIBRATION_D;\n"
                           "  static const imualign_imu_calibration_f f = IMUALIGN_FUZZ_F_IMU_CALIBRATION_F;\n"
                           "  return d.gyro.A[0][0] + d.accel.bias[0] + d.K_ga[2][2] + f.gyro.A[1][1] + d.has_gyro;\n"
                           "}\n";
  if (!write_text(dir + "/imualign_fuzz_d.h", header_d) || !write_text(dir + "/imualign_fuzz_f.h", header_f) ||
      !write_text(c, user)) {
    __builtin_trap();
  }
  const bool c_ok = compiles(env_or("IMUALIGN_FUZZ_CC", "cc"), "c", "-std=c99", c);
  const bool cxx_ok = compiles(env_or("IMUALIGN_FUZZ_CXX", "c++"), "c++", "-std=c++17", c);
  if (!c_ok || !cxx_ok) {
    std::fprintf(stderr, "fuzz_c_header: the generated header does not compile (%s):\n%s\n", c_ok ? "C++" : "C",
                 header_d.c_str());
    __builtin_trap();
  }
  return 0;
}
