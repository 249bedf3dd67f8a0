#!/usr/bin/env python3
"""A small turn session for the angle-method unit-slip rows (catalogue_units.cmake).

units_turns.py OUT_LOG OUT_TABLE GYRO_SUFFIX
  100 Hz IMU log: rests and three 90 deg turns (90 deg/s for 1 s about x, y, z), gyro
  numbers in deg/s with seeded white noise (0.05 deg/s) and a bias of 0.1 deg/s, the
  columns named gyro_*_GYRO_SUFFIX ('dps': right; 'rad_s': deg/s labelled rad/s);
  accelerometer at rest (0, 0, 9.80665 m/s^2 + noise). OUT_TABLE: its segment table
  (static rests, rotation rows with reference angle 90 deg).
"""
import random
import sys

log, table, suffix = sys.argv[1], sys.argv[2], sys.argv[3]
rng = random.Random(12)
turns = [(2.0, 0), (4.0, 1), (6.0, 2)]  # start (s), axis
rows = ["t_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2,gyro_x_%s,gyro_y_%s,gyro_z_%s" % (suffix, suffix, suffix)]
for k in range(901):
    t = k / 100.0
    w = [0.0, 0.0, 0.0]
    for start, axis in turns:
        if start <= t < start + 1.0:
            w[axis] = 90.0
    g = [w[i] + 0.1 + rng.gauss(0.0, 0.05) for i in range(3)]
    a = [rng.gauss(0.0, 0.01), rng.gauss(0.0, 0.01), 9.80665 + rng.gauss(0.0, 0.01)]
    rows.append("%.2f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f" % (t, a[0], a[1], a[2], g[0], g[1], g[2]))
with open(log, "w") as f:
    f.write("\n".join(rows) + "\n")
seg = ["kind,t_begin_s,t_end_s,reference_axis_x,reference_axis_y,reference_axis_z,reference_angle_deg",
       "static,0,1.9,,,,"]
for i, (start, axis) in enumerate(turns):
    ax = ["0", "0", "0"]
    ax[axis] = "1"
    seg.append("rotation,%g,%g,%s,90" % (start - 0.05, start + 1.05, ",".join(ax)))
    seg.append("static,%g,%g,,,," % (start + 1.1, start + 1.9 if i < 2 else 9.0))
with open(table, "w") as f:
    f.write("\n".join(seg) + "\n")
