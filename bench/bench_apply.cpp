// Benchmark of `apply` (issue 2, point 3): streaming correction of a large log, next to a
// parse-only baseline over the same file. Prints rows, MB, seconds, MB/s and the peak
// resident memory of this process.
//
//   bench_apply generate FILE [ROWS]   write a simulate-style log (default 10,000,000 rows)
//   bench_apply parse FILE             parse and validate every row, write nothing
//   bench_apply apply FILE OUT         correct FILE into OUT
// bench/run_apply_bench.sh runs all three (and the CLI) and is what docs/performance.md quotes.
#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "imualign/core/decomposition.hpp"
#include "imualign/core/units.hpp"
#include "imualign/io/atomic_file.hpp"
#include "imualign/io/correct_log.hpp"
#include "imualign/io/csv.hpp"
#include "imualign/io/gyro_log.hpp"

using namespace imualign;

namespace {

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / 1024.0;
}

void report(const char* what, const io::CorrectLogStats& s, double secs) {
  std::printf("%-8s rows %llu  in %.1f MB  out %.1f MB  %.3f s  %.1f MB/s (input)  %.2f Mrows/s  peak RSS %.1f MB\n", what,
              static_cast<unsigned long long>(s.rows), static_cast<double>(s.bytes_in) / 1e6,
              static_cast<double>(s.bytes_out) / 1e6, secs, static_cast<double>(s.bytes_in) / 1e6 / secs,
              static_cast<double>(s.rows) / 1e6 / secs, peak_rss_mb());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr,
                 "usage: bench_apply generate FILE [ROWS] | parse FILE | apply FILE OUT | generate-imu FILE [ROWS] | "
                 "apply-imu FILE OUT\n");
    return 2;
  }
  const std::string mode = argv[1], file = argv[2];
  const auto t0 = std::chrono::steady_clock::now();
  const auto seconds = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  if (mode == "generate") {
    const long long rows = argc > 3 ? std::atoll(argv[3]) : 10000000LL;
    io::AtomicFile out(file);
    io::GyroLogWriter w(out, io::RateUnit::kDegPerSecond, {"imualign-log v1 source=bench_apply sample_rate_hz=2000"});
    std::mt19937_64 rng(1);
    std::normal_distribution<double> n(0.0, 0.1);
    for (long long k = 0; k < rows; ++k) {
      const double t = static_cast<double>(k) / 2000.0;
      w.write(t, units::kRadPerDeg * Eigen::Vector3d(100.0 * std::sin(0.01 * t) + n(rng), n(rng), -50.0 + n(rng)));
    }
    w.flush();
    out.commit();
    std::printf("generate rows %lld  %.3f s\n", rows, seconds());
  } else if (mode == "generate-imu") {  // 6 channels: accelerometer (m/s^2) and gyro (deg/s)
    const long long rows = argc > 3 ? std::atoll(argv[3]) : 10000000LL;
    io::AtomicFile out(file);
    out.write(std::string("# imualign-log v1 source=bench_apply sample_rate_hz=2000\n"
                          "t_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2,gyro_x_dps,gyro_y_dps,gyro_z_dps\n"));
    std::mt19937_64 rng(1);
    std::normal_distribution<double> n(0.0, 0.1);
    std::string buf;
    buf.reserve(1 << 22);
    char line[256];
    for (long long k = 0; k < rows; ++k) {
      const double t = static_cast<double>(k) / 2000.0;
      const double v[6] = {0.3 + 0.01 * n(rng), -0.2 + 0.01 * n(rng), 9.8 + 0.01 * n(rng),
                           100.0 * std::sin(0.01 * t) + n(rng), n(rng), -50.0 + n(rng)};
      char* p = io::format_fixed(line, t, 6);
      for (double x : v) {
        *p++ = ',';
        p = io::format_fixed(p, x, 9);
      }
      *p++ = '\n';
      buf.append(line, static_cast<std::size_t>(p - line));
      if (buf.size() > (1u << 22) - 256) {
        out.write(buf);
        buf.clear();
      }
    }
    out.write(buf);
    out.commit();
    std::printf("generate-imu rows %lld  %.3f s\n", rows, seconds());
  } else if (mode == "apply-imu" && argc > 3) {  // accelerometer, gyro and g-sensitivity
    TriadModel g, a;
    g.M = compose(Eigen::Vector3d(1.0015, 0.999, 1.0005), Eigen::Vector3d::Constant(units::deg_to_rad(0.05)),
                  rotation_from_vector(Eigen::Vector3d(0.0123, -0.0123, 0.0123)));
    g.b_rad_s = units::dps_to_rad_s(1.0) * Eigen::Vector3d(0.2, -0.2, 0.2);
    a.M = compose(Eigen::Vector3d(1.01, 0.99, 1.0), Eigen::Vector3d::Constant(0.001), Eigen::Matrix3d::Identity());
    a.b_rad_s = Eigen::Vector3d(0.05, -0.02, 0.1);
    io::ImuCorrection c;
    c.gyro = make_correction(g);
    c.accel = make_correction(a);
    c.K_ga_rad_s_per_m_s2 = Eigen::Matrix3d::Identity() * 1e-4;
    const auto stats = io::correct_imu_log(file, argv[3], c);
    report("apply-imu", stats, seconds());
  } else if (mode == "parse") {
    const auto stats = io::parse_log_only(file);
    report("parse", stats, seconds());
  } else if (mode == "apply" && argc > 3) {
    TriadModel m;
    m.M = compose(Eigen::Vector3d(1.0015, 0.999, 1.0005), Eigen::Vector3d::Constant(units::deg_to_rad(0.05)),
                  rotation_from_vector(Eigen::Vector3d(0.0123, -0.0123, 0.0123)));
    m.b_rad_s = units::dps_to_rad_s(1.0) * Eigen::Vector3d(0.2, -0.2, 0.2);
    const auto stats = io::correct_log(file, argv[3], make_correction(m));
    report("apply", stats, seconds());
  } else {
    std::fprintf(stderr, "unknown mode '%s'\n", mode.c_str());
    return 2;
  }
  return 0;
}
