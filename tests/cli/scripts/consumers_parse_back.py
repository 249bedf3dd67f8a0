#!/usr/bin/python3
"""Every export format read back by its consumer's own parser (issue 11 item 3, issue 14
item 2): PyYAML as Kalibr reads its YAML, OpenCV's FileStorage as OpenVINS reads
kalibr_imu_chain.yaml (through the small C++ reader tests/consumers/opencv_read_imu_chain.cpp),
json as imucal reads its files, and whitespace-separated numbers as imu_tk's
CalibratedTriad_::load reads .calib files. For a gyro-only and a two-sensor calibration
file, each format must give back the file's matrices, and a raw sample corrected by the
consumer's formula must equal A (raw - b) computed from the calibration file.

usage: consumers_parse_back.py CLI SOURCE_DIR WORK_DIR [OPENCV_READER]
"""
import json
import os
import re
import subprocess
import sys

import numpy as np
import yaml

CLI, SRC, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
OPENCV = sys.argv[4] if len(sys.argv) > 4 and sys.argv[4] else None
os.makedirs(WORK, exist_ok=True)
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(*args, stdout=None):
    r = subprocess.run([CLI, *args], cwd=WORK, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit(f"imualign {' '.join(args)} failed ({r.returncode}): {r.stderr}")
    if stdout:
        with open(os.path.join(WORK, stdout), "w") as f:
            f.write(r.stdout)
    return r


def close(a, b, tol):
    return float(np.max(np.abs(np.asarray(a, float) - np.asarray(b, float)))) <= tol


# An IMU log with gyro and accelerometer channels whose noise the Allan fit resolves
# (white noise plus a random walk, seeded), then `imualign allan --json --si` on it.
rng = np.random.default_rng(7)
fs, n = 50.0, 200_000
N_g, K_g, N_a, K_a = 2e-3, 2e-4, 4e-3, 4e-4
dt = 1 / fs
cols = []
for N, K in ((N_g, K_g),) * 3 + ((N_a, K_a),) * 3:
    cols.append(N / np.sqrt(dt) * rng.standard_normal(n) + np.cumsum(K * np.sqrt(dt) * rng.standard_normal(n)))
t = np.arange(n) * dt
log = os.path.join(WORK, "consumers_imu.csv")
np.savetxt(log, np.column_stack([t] + cols), delimiter=",", fmt="%.9g",
           header="t_s,gyro_x_rad_s,gyro_y_rad_s,gyro_z_rad_s,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2", comments="")
run("allan", "--in", log, "--si", "--json", "--quiet", "--out", "consumers_allan.csv", stdout="consumers_allan.json")
allan = json.load(open(os.path.join(WORK, "consumers_allan.json")))


def largest(sensor, key):
    return max(c["noise_terms"][key]["value"] for c in allan["channels"] if c["sensor"] == sensor and c["noise_terms"])


noise = {"gyroscope_noise_density": largest("gyro", "arw_rad_rts"), "gyroscope_random_walk": largest("gyro", "rrw_rad_s_rts"),
         "accelerometer_noise_density": largest("accel", "vrw_m_s_rts"), "accelerometer_random_walk": largest("accel", "rrw_m_s2_rts")}
check(all(v > 0 for v in noise.values()), f"allan resolves the four noise terms {noise}")

raw_w = np.array([0.5, -0.25, 0.125])  # rad/s
raw_a = np.array([0.3, -0.2, 9.7])     # m/s^2

# `imualign apply` on a gyro log holding raw_w: what every consumer's correction must give
# (gyro-only file; the two-sensor apply is the integrator's merge of issue 11 item 3).
with open(os.path.join(WORK, "consumers_apply_in.csv"), "w") as f:
    f.write("t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps\n")
    f.write("0.0,%.15f,%.15f,%.15f\n" % tuple(np.degrees(raw_w)))
run("apply", "--calibration", os.path.join(SRC, "tests", "runtime", "data", "cal_v1.json"), "--in", "consumers_apply_in.csv",
    "--out", "consumers_apply_out.csv")
rows = [l for l in open(os.path.join(WORK, "consumers_apply_out.csv")) if l.strip() and not l.startswith("#") and not l.startswith("t")]
applied_w = np.radians([float(x) for x in rows[0].split(",")[1:4]])
# apply writes 9 decimals of deg/s: the consumers agree to that.
APPLY_TOL = np.radians(1e-9)

for name in ("cal_v1.json", "cal_v2_imu.json"):
    path = os.path.join(SRC, "tests", "runtime", "data", name)
    cal = json.load(open(path))
    M_g, A_g, b_g = np.array(cal["M"]), np.array(cal["A"]), np.radians(cal["bias_dps"])
    acc = cal.get("accel")
    M_a, A_a, b_a = (np.array(acc["M"]), np.array(acc["A"]), np.array(acc["bias_m_s2"])) if acc else (None, None, None)
    print(f"== {name} ({'gyro + accelerometer' if acc else 'gyro only'})")
    ours_a = A_a @ (raw_a - b_a) if acc else raw_a
    ours_w = A_g @ (raw_w - b_g)

    # OpenVINS kalibr_imu_chain.yaml: PyYAML (Kalibr's reader) and OpenCV (OpenVINS's).
    out = "consumers_openvins.yaml"
    run("export", "--calibration", path, "--format", "openvins", "--noise", "consumers_allan.json", "--rostopic", "/imu/data",
        "--out", out)
    y = yaml.safe_load(open(os.path.join(WORK, out)))["imu0"]
    R = np.array(y["imualign_R_IMU_global"])
    check(close(np.array(y["Tw"]) @ np.array(y["R_IMUtoGYRO"]) @ R, M_g, 1e-15), "openvins/PyYAML: Tw R_IMUtoGYRO R_IMU_global = M_gyro")
    if acc:
        check(close(np.array(y["Ta"]) @ np.array(y["R_IMUtoACC"]) @ R, M_a, 1e-15), "openvins/PyYAML: Ta R_IMUtoACC R_IMU_global = M_accel")
    # OpenVINS "kalibr" model: w_I = R_GYROtoIMU Dw (w_m - b); our A (w - b) is in the global frame = R^T w_I.
    w_I = np.array(y["R_IMUtoGYRO"]).T @ np.linalg.inv(np.array(y["Tw"])) @ (raw_w - b_g)
    check(close(R.T @ w_I, ours_w, 1e-15), "openvins: OpenVINS's gyro correction equals A (w - b)")
    if not acc:
        check(close(R.T @ w_I, applied_w, APPLY_TOL), "openvins: OpenVINS's gyro correction equals imualign apply")
    check(all(y[k] == v for k, v in noise.items()), "openvins/PyYAML: the four noise keys equal the allan JSON's values")
    check(y["update_rate"] == fs and y["rostopic"] == "/imu/data" and y["model"] == "kalibr", "openvins/PyYAML: rate, topic, model")
    if OPENCV:
        r = subprocess.run([OPENCV, os.path.join(WORK, out)], capture_output=True, text=True)
        check(r.returncode == 0, "openvins/OpenCV FileStorage opens and parses every key OpenVINS reads: " + r.stderr.strip())
        if r.returncode == 0:
            cv = {}
            for line in r.stdout.splitlines():
                k, *v = line.split()
                cv[k] = v
            cvm = {k: np.array([float(x) for x in v]).reshape(3, 3) for k, v in cv.items() if len(v) == 9}
            check(close(cvm["Tw"] @ cvm["R_IMUtoGYRO"] @ cvm["imualign_R_IMU_global"], M_g, 1e-15), "openvins/OpenCV: M_gyro")
            if acc:
                check(close(cvm["Ta"] @ cvm["R_IMUtoACC"] @ cvm["imualign_R_IMU_global"], M_a, 1e-15), "openvins/OpenCV: M_accel")
            check(all(float(cv[k][0]) == v for k, v in noise.items()), "openvins/OpenCV: noise keys")
            check(cv["model"] == ["kalibr"], "openvins/OpenCV: model kalibr")
    else:
        print("skip openvins/OpenCV: the OpenCV reader was not built (install libopencv-core-dev)")

    # Kalibr imu.yaml: PyYAML.
    run("export", "--calibration", path, "--format", "kalibr", "--noise", "consumers_allan.json", "--out", "consumers_kalibr.yaml")
    k = yaml.safe_load(open(os.path.join(WORK, "consumers_kalibr.yaml")))
    check(all(k[key] == v for key, v in noise.items()) and k["update_rate"] == fs and k["rostopic"] == "/imu0",
          "kalibr/PyYAML: imu.yaml keys equal the allan JSON's values")

    # imu_tk: 21 whitespace-separated numbers per triad, as CalibratedTriad_::load reads them.
    for stale in ("gyro", "acc"):
        if os.path.exists(os.path.join(WORK, f"consumers_imutk_{stale}.calib")):
            os.remove(os.path.join(WORK, f"consumers_imutk_{stale}.calib"))
    run("export", "--calibration", path, "--format", "imu-tk", "--out", "consumers_imutk")
    for triad, A, b, raw, ours in (("gyro", A_g, b_g, raw_w, ours_w), ("acc", A_a, b_a, raw_a, ours_a)):
        f = os.path.join(WORK, f"consumers_imutk_{triad}.calib")
        if A is None:
            check(not os.path.exists(f), f"imu-tk: no {triad} file for a calibration without it")
            continue
        v = np.array([float(x) for x in open(f).read().split()])
        check(v.size == 21, f"imu-tk {triad}: 21 numbers")
        T, K, B = v[:9].reshape(3, 3), v[9:18].reshape(3, 3), v[18:]
        check(close(T @ K, A, 4e-16) and close(B, b, 0), f"imu-tk {triad}: T K = A, B = b")
        check(close(T @ K @ (raw - B), ours if triad == "gyro" else ours_a, 1e-14), f"imu-tk {triad}: X' = T K (X - B) equals A (X - b)")
        if triad == "gyro" and not acc:
            check(close(T @ K @ (raw - B), applied_w, APPLY_TOL), "imu-tk gyro: imu_tk's correction equals imualign apply")

    # imucal: json, imucal's own formulas, gyro in deg/s.
    run("export", "--calibration", path, "--format", "imucal", "--out", "consumers_imucal.json")
    m = json.load(open(os.path.join(WORK, "consumers_imucal.json")))
    check(m["cal_type"] == "Ferraris" and m["_format_version"] == "2.0.0" and m["gyr_unit"] == "deg/s", "imucal: cal_type, version, unit")
    check(close(np.array(m["K_g"]) @ np.array(m["R_g"]), M_g, 4e-16), "imucal: K_g R_g = M_gyro")
    if acc:
        acc_c = np.linalg.inv(m["R_a"]) @ np.linalg.inv(m["K_a"]) @ (raw_a - np.array(m["b_a"]))
        check(close(acc_c, ours_a, 1e-14), "imucal: R_a^-1 K_a^-1 (acc - b_a) equals A_a (a - b_a)")
    else:
        check(m["K_a"] is None and m["b_a"] is None, "imucal: no accelerometer -> null K_a, R_a, b_a")
        acc_c = raw_a
    gyr_c = np.linalg.inv(m["R_g"]) @ np.linalg.inv(m["K_g"]) @ (np.degrees(raw_w) - np.array(m["K_ga"]) @ acc_c - np.array(m["b_g"]))
    check(close(np.radians(gyr_c), ours_w, 1e-14), "imucal: imucal's gyro correction equals A_g (w - b_g)")
    if not acc:
        check(close(np.radians(gyr_c), applied_w, APPLY_TOL), "imucal: imucal's gyro correction equals imualign apply")

    # C header: the macros hold A and b exactly (17 digits).
    run("export", "--calibration", path, "--format", "c-header", "--name", "fw", "--out", "consumers_fw.h")
    h = open(os.path.join(WORK, "consumers_fw.h")).read()
    num = r"-?[0-9.]+(?:e[+-]?[0-9]+)?"

    def macro(name):
        return np.array([float(x) for x in re.findall(num, re.search(r"#define " + name + r" (.*)", h).group(1))])

    check(close(macro("FW_GYRO_A").reshape(3, 3), A_g, 1e-15), "c-header: FW_GYRO_A = A_gyro")
    check(close(np.radians(macro("FW_GYRO_BIAS_DPS")), b_g, 1e-18), "c-header: FW_GYRO_BIAS_DPS = b_gyro")
    if not acc:
        fw = macro("FW_GYRO_A").reshape(3, 3) @ (np.degrees(raw_w) - macro("FW_GYRO_BIAS_DPS"))
        check(close(np.radians(fw), applied_w, APPLY_TOL), "c-header: A (w - b) from the header equals imualign apply")
    check(("#define FW_HAS_ACCEL 1" in h) == bool(acc), "c-header: FW_HAS_ACCEL")
    if acc:
        check(close(macro("FW_ACCEL_A").reshape(3, 3), A_a, 1e-15) and close(macro("FW_ACCEL_BIAS_M_S2"), b_a, 0), "c-header: accelerometer A, b")

# Short values (2e-06 in the catalogue's allan JSON) stay YAML floats for PyYAML.
run("export", "--calibration", os.path.join(SRC, "tests", "runtime", "data", "cal_v1.json"), "--format", "openvins", "--noise",
    os.path.join(SRC, "tests", "cli", "catalogue", "consumers_allan_imu.json"), "--out", "consumers_short.yaml")
y = yaml.safe_load(open(os.path.join(WORK, "consumers_short.yaml")))["imu0"]
check(y["gyroscope_random_walk"] == 2e-6 and isinstance(y["gyroscope_random_walk"], float), "openvins/PyYAML: 2e-06 is read as a float")

print("accelerometer-only files: version 3 of the calibration file (not readable before read_imu_calibration lands); "
      "covered by tests/io/test_exchange_formats.cpp")
if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("all consumer parse-back checks passed")
