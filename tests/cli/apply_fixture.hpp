#pragma once
// The input both apply interruption tests (test_kill_apply, test_signal_apply) use: a gyro
// log of `rows` rows at 2 kHz (dps) and a version-1 calibration, in a TempDir.
#include <cstdio>
#include <string>

#include "temp_dir.hpp"

namespace imualign::test {

struct ApplyFixture {
  std::string in;   // the log
  std::string cal;  // the calibration file
};

inline ApplyFixture write_apply_fixture(TempDir& dir, int rows) {
  std::string log = "t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n";
  for (int k = 0; k < rows; ++k) {
    char row[96];
    std::snprintf(row, sizeof row, "%.6f,%.9f,%.9f,%.9f\n", k * 0.0005, 100.0 + k * 1e-6, -0.5, 0.25);
    log += row;
  }
  ApplyFixture f;
  f.in = dir.write("in.csv", log);
  f.cal = dir.write("cal.json",
                    "{\"format\": \"imualign-calibration\", \"version\": 1, "
                    "\"M\": [[1.01, 0.01, 0], [0, 0.99, 0.02], [0, 0, 1]], \"bias_dps\": [0.1, 0.2, 0.3]}");
  return f;
}

}  // namespace imualign::test
