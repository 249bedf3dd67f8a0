#!/usr/bin/env python3
"""Rate-table calibration from Python, as a notebook would run it (cells marked '# %%').

Simulates a six-position session of an ADIS16485-class gyro, calibrates it by least squares,
prints estimate vs truth with 1-sigma, corrects the log with numpy arrays, plots the
residual of every segment, writes the calibration file, a C header for the firmware and the
HTML report. Run from the repository root after the build:

    PYTHONPATH=build/python /usr/bin/python3 examples/python/rate_table_calibration.py [out_dir]
"""
# %%
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

import imualign as ia

out = sys.argv[1] if len(sys.argv) > 1 else "out/python_rate_table"
os.makedirs(out, exist_ok=True)

# %% The schedule: +/-100 deg/s about x, y, z, 10 s dwell each.
schedule = ia.read_schedule_file("examples/schedules/six_position_100dps.json")

# %% The gyro: 1 deg axis-to-frame per axis, 0.05 deg axis-to-axis, 0.2 deg/s bias, ADIS16485 noise.
sim = ia.GyroSimOptions()
r = math.radians(1 / math.sqrt(2))
sim.truth = ia.TriadModel(ia.compose(np.array([1.0015, 0.9990, 1.0005]), np.full(3, math.radians(0.05)),
                                     ia.rotation_from_vector(np.array([r, -r, r]))),
                          np.radians([0.2, -0.2, 0.2]))
sim.noise.arw_rad_rts = ia.units.deg_rthr_to_rad_rts(0.3)
sim.noise.bias_instability_rad_s = ia.units.deg_h_to_rad_s(6.25)
sim.sample_rate_hz = 500
samples = ia.simulate(schedule, sim)
print(f"simulated {len(samples['t_s'])} samples over {schedule.duration_s():.1f} s")

# %% Calibrate (least squares over the six segments).
session = ia.calibrate(ia.GyroLog(samples["t_s"], samples["measured_rad_s"]), schedule)
res = session.result
est, truth = ia.decompose(res.estimate.M), ia.decompose(sim.truth.M)
print("axis-to-frame, deg:   estimate          truth        1-sigma")
for i, a in enumerate("xyz"):
    print(f"  {a}              {math.degrees(est.axis_to_frame_rad[i]):10.5f}  {math.degrees(truth.axis_to_frame_rad[i]):10.5f}"
          f"  {math.degrees(res.estimate.sigma_decomposition.axis_to_frame_rad[i]):10.5f}")
print("bias, deg/s:", np.degrees(res.estimate.bias_si), "+/-", np.degrees(res.estimate.sigma_bias_si))

# %% Correct the samples (numpy in, numpy out) and check: the corrected rates match the table.
corrected = ia.apply(ia.make_correction(res.estimate.model()), samples["measured_rad_s"])
still = np.linalg.norm(samples["actual_omega_global_rad_s"], axis=1) > math.radians(99)
err_dps = np.degrees(corrected[still] - samples["actual_omega_global_rad_s"][still])
print(f"corrected - true rate on the plateaus: mean {err_dps.mean(axis=0)} deg/s, rms {err_dps.std():.4f} deg/s")

# %% Residual per segment, deg/h, with 1-sigma.
fig, ax = plt.subplots(figsize=(8, 4))
labels = [s.label for s in res.residuals]
for i, (a, colour) in enumerate(zip("xyz", ["tab:red", "tab:green", "tab:blue"])):
    y = [ia.units.rad_s_to_deg_h(s.residual_rad_s[i]) for s in res.residuals]
    e = [ia.units.rad_s_to_deg_h(s.sigma_rad_s[i]) for s in res.residuals]
    ax.errorbar(np.arange(len(y)) + (i - 1) * 0.15, y, yerr=e, fmt="o", color=colour, label=f"gyro {a}")
ax.axhline(0, color="grey", lw=0.8)
ax.set_xticks(range(len(labels)), labels)
ax.set_ylabel("residual, deg/h")
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(out, "residuals.png"), dpi=100)

# %% Files: calibration file (version 3), C header for the firmware, HTML report.
cal = ia.CalibrationFile()
cal.method, cal.model = "least-squares", res.estimate.model()
ia.write_calibration_file(os.path.join(out, "cal.json"), cal)
ia.write_text_atomic(os.path.join(out, "gyro_cal.h"), ia.c_header(res.estimate.model(), name="gyro", unit="dps"))
ia.write_text_atomic(os.path.join(out, "report.html"),
                     ia.report_html("Rate-table calibration", calibration=res, axis_to_frame_limit_rad=math.radians(1.5)))
print("wrote", ", ".join(sorted(os.listdir(out))), "in", out)
