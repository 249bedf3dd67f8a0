#!/usr/bin/python3
"""The calibration chain end to end through the CLI (issue 11): `simulate` + `calibrate`
(gyro, rate table) and an accelerometer-only version-3 file -> `combine` -> `apply` on a
6-channel log -> `export --format c-header` -> a tiny C program built with the generated
header and include/imualign/runtime/correct.hpp corrects the same samples. Its output
(printed with 17 significant digits) must equal apply's (--decimals 12) to apply's printed
decimals: |c - apply| <= 0.5e-12 (plus 1 ulp of the value); the number of cells whose
12-decimal rounding is identical is printed as well.

usage: chain_c_header.py CLI SOURCE_DIR WORK_DIR C_COMPILER CXX_COMPILER
"""
import os
import subprocess
import sys

import numpy as np

CLI, SRC, WORK, CC, CXX = sys.argv[1:6]
os.makedirs(WORK, exist_ok=True)
cat = os.path.join(SRC, "tests", "cli", "catalogue")


def run(*args):
    r = subprocess.run(list(args), cwd=WORK, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"FAIL {' '.join(args)} exited {r.returncode}: {r.stdout}{r.stderr}")
    return r


imu = [CLI]
run(*imu, "simulate", "--schedule", os.path.join(SRC, "examples", "schedules", "six_position_100dps.json"), "--seed", "11",
    "--out", "chain_sim.csv", "--quiet")
run(*imu, "calibrate", "--log", "chain_sim.csv", "--schedule", os.path.join(SRC, "examples", "schedules", "six_position_100dps.json"),
    "--out", "chain_gyro.json")
run(*imu, "combine", "--gyro", "chain_gyro.json", "--accel", os.path.join(cat, "spine_cal_accel.json"), "--out", "chain_imu.json")

# A 6-channel log of seeded raw samples: rates up to 300 deg/s, specific forces about 1 g.
rng = np.random.default_rng(11)
n = 200
raw = np.column_stack([np.arange(n) * 0.01, rng.uniform(-300, 300, (n, 3)), rng.uniform(-12, 12, (n, 3))])
with open(os.path.join(WORK, "chain_raw.csv"), "w") as f:
    f.write("t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2\n")
    for row in raw:
        f.write(",".join(repr(float(x)) for x in row) + "\n")
run(*imu, "apply", "-q", "--calibration", "chain_imu.json", "--in", "chain_raw.csv", "--out", "chain_applied.csv", "--decimals", "12")
run(*imu, "export", "--calibration", "chain_imu.json", "--format", "c-header", "--name", "chain", "--out", "chain_calibration.h")

with open(os.path.join(WORK, "chain_impl.cpp"), "w") as f:
    f.write("#define IMUALIGN_RUNTIME_IMPLEMENTATION\n#include \"imualign/runtime/correct.hpp\"\n")
with open(os.path.join(WORK, "chain_main.c"), "w") as f:
    f.write(r'''#include <stdio.h>
#include "imualign/runtime/correct.hpp"
#include "chain_calibration.h"
#if !CHAIN_HAS_GYRO || !CHAIN_HAS_ACCEL
#error "expected a two-sensor header"
#endif
int main(int argc, char** argv) {
  static const imualign_imu_calibration_d cal = CHAIN_IMU_CALIBRATION_D;
  double t, g[3], a[3], go[3], ao[3];
  char header[512];
  FILE* in = argc > 1 ? fopen(argv[1], "r") : NULL;
  if (!in || !fgets(header, sizeof header, in)) return 2;
  while (fscanf(in, "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &t, &g[0], &g[1], &g[2], &a[0], &a[1], &a[2]) == 7) {
    imualign_correct_imu_d(&cal, g, a, go, ao);
    printf("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", go[0], go[1], go[2], ao[0], ao[1], ao[2]);
  }
  fclose(in);
  return 0;
}
''')
inc = ["-I", os.path.join(SRC, "include"), "-I", WORK, "-ffp-contract=off", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic"]
run(CXX, "-std=c++17", "-fno-exceptions", "-fno-rtti", *inc, "-c", "chain_impl.cpp", "-o", "chain_impl.o")
run(CC, "-std=c11", *inc, "-c", "chain_main.c", "-o", "chain_main.o")
run(CXX, "chain_main.o", "chain_impl.o", "-o", "chain_correct")
c_out = run(os.path.join(WORK, "chain_correct"), "chain_raw.csv").stdout.split()
c = np.array([[float(x) for x in line.split(",")] for line in c_out])

rows = [l.strip() for l in open(os.path.join(WORK, "chain_applied.csv")) if l.strip() and not l.startswith("#")]
head = rows[0].split(",")
cells = [r.split(",") for r in rows[1:]]
order = [head.index(k) for k in ("gyro_x_dps", "gyro_y_dps", "gyro_z_dps", "accel_x_m_s2", "accel_y_m_s2", "accel_z_m_s2")]
applied = np.array([[float(r[i]) for i in order] for r in cells])
printed = [[r[i] for i in order] for r in cells]
failures = 0
if c.shape != (n, 6) or applied.shape != (n, 6):
    print(f"FAIL shapes: C {c.shape}, apply {applied.shape}, expected ({n}, 6)")
    sys.exit(1)
# apply printed 12 decimals: the C value must round to within half a unit of the last one.
tol = 0.5e-12 + np.spacing(np.abs(c))
err = np.abs(c - applied)
same_text = sum(("%.12f" % c[i, j]) == printed[i][j] for i in range(n) for j in range(6))
worst = float(np.max(err - tol))
print(f"max |C - apply| = {err.max():.3g} (gyro deg/s, accel m/s^2); {same_text} of {6 * n} cells print identically at 12 decimals")
if worst > 0:
    print(f"FAIL the C program differs from imualign apply beyond apply's printed decimals (by {worst:.3g})")
    sys.exit(1)
# The chain is not the identity: the correction moved the samples.
moved = float(np.max(np.abs(applied - raw[:, 1:])))
print(f"largest correction applied: {moved:.6g}")
if not moved > 1e-3:
    print("FAIL the calibration did not change the samples")
    sys.exit(1)
print("ok   the generated C header and runtime/correct.hpp correct the samples as imualign apply does")
