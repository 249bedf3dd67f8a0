#!/usr/bin/python3
"""Every export format read back by its consumer's own parser (issue 11 item 3, issue 14
item 2): PyYAML as Kalibr reads its YAML, OpenCV's FileStorage as OpenVINS reads
kalibr_imu_chain.yaml (through the small C++ reader tests/consumers/opencv_read_imu_chain.cpp),
json as imucal reads its files, and whitespace-separated numbers as imu_tk's
CalibratedTriad_::load reads .calib files. For gyro-only, accelerometer-only and two-sensor
calibration files (versions 1-3; `combine` and the Ferraris `calibrate-accel --out` through
the CLI), each format must give back the file's matrices, and a raw sample corrected by the
consumer's formula must equal A (raw - b) computed from the calibration file and the output
of `imualign apply` on the same sample to apply's 9 printed decimals.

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
raw_dps = np.degrees(raw_w)
# `imualign apply` on a 6-channel log holding raw_w (written in deg/s) and raw_a: what every
# consumer's correction must give, to apply's 9 printed decimals (deg/s, m/s^2).
with open(os.path.join(WORK, "consumers_apply_in.csv"), "w") as f:
    f.write("t_s,gyro_x_dps,gyro_y_dps,gyro_z_dps,accel_x_m_s2,accel_y_m_s2,accel_z_m_s2\n")
    f.write("0.0," + ",".join(repr(float(x)) for x in (*raw_dps, *raw_a)) + "\n")
APPLY_TOL_DPS = 1e-9 * 1.0001  # half a unit of the 9th decimal, plus rounding of the inputs
APPLY_TOL_M_S2 = 1e-9 * 1.0001


def apply_sample(path, has_gyro, has_accel):
    flags = [] if has_gyro and has_accel else ["--gyro-only"] if has_gyro else ["--accel-only"]
    if os.path.basename(path) == "consumers_ferraris.json":
        flags.append("--force")  # the imucal session's gyro in raw counts has det(M) < 0 (a mirrored axis)
    run("apply", "-q", "--calibration", path, "--in", "consumers_apply_in.csv", "--out", "consumers_apply_out.csv", *flags)
    rows = [l.strip() for l in open(os.path.join(WORK, "consumers_apply_out.csv")) if l.strip() and not l.startswith("#")]
    head, vals = rows[0].split(","), [float(x) for x in rows[1].split(",")]
    col = dict(zip(head, vals))
    w = np.radians([col[f"gyro_{c}_dps"] for c in "xyz"])
    a = np.array([col[f"accel_{c}_m_s2"] for c in "xyz"])
    return w, a


def load(path):
    """(M_g, A_g, b_g rad/s) or Nones, (M_a, A_a, b_a) or Nones, K_ga rad/s per m/s^2, for versions 1-3."""
    cal = json.load(open(path))
    if cal.get("version", 1) < 3:
        g = (np.array(cal["M"]), np.array(cal["A"]), np.radians(cal["bias_dps"]))
        acc = cal.get("accel")
        a = (np.array(acc["M"]), np.array(acc["A"]), np.array(acc["bias_m_s2"])) if acc else (None, None, None)
        return g, a, np.zeros((3, 3))
    gb, ab, k = cal.get("gyro"), cal.get("accelerometer"), cal.get("gyro_g_sensitivity")
    g = (np.array(gb["M"]), np.linalg.inv(gb["M"]), np.radians(gb["bias_dps"])) if gb else (None, None, None)
    a = (np.array(ab["M"]), np.linalg.inv(ab["M"]), np.array(ab["bias_m_s2"])) if ab else (None, None, None)
    return g, a, np.array(k["K_ga_rad_s_per_m_s2"]) if k else np.zeros((3, 3))


# The calibration files: the fixtures of versions 1 and 2 (gyro only; gyro and accelerometer)
# and, through the CLI, version-3 files: accelerometer only, `combine` of a gyro-only and an
# accelerometer-only file, and the Ferraris file of `calibrate-accel --out` (accelerometer,
# gyro and g-sensitivity; real imucal session, when ../shared/data is present).
data = os.path.join(SRC, "tests", "runtime", "data")
cat = os.path.join(SRC, "tests", "cli", "catalogue")
files = [os.path.join(data, "cal_v1.json"), os.path.join(data, "cal_v2_imu.json"), os.path.join(cat, "spine_cal_accel.json")]
run("combine", "--gyro", os.path.join(cat, "spine_cal_gyro.json"), "--accel", os.path.join(cat, "spine_cal_accel.json"),
    "--out", "consumers_combined.json")
files.append(os.path.join(WORK, "consumers_combined.json"))
imucal_session = os.path.join(SRC, "..", "shared", "data", "imucal", "annotated_session.csv")
if os.path.exists(imucal_session):
    r = subprocess.run([CLI, "calibrate-accel", "--imucal", imucal_session, "--sample-rate-hz", "204.8", "--gravity-m-s2", "9.81",
                        "--out", "consumers_ferraris.json"], cwd=WORK, capture_output=True, text=True)
    check(r.returncode in (0, 3) and os.path.exists(os.path.join(WORK, "consumers_ferraris.json")),
          "calibrate-accel --out writes the Ferraris file: " + r.stderr.strip())
    files.append(os.path.join(WORK, "consumers_ferraris.json"))
else:
    print("skip the Ferraris file: ../shared/data/imucal/annotated_session.csv is absent")

for path in files:
    name = os.path.basename(path)
    (M_g, A_g, b_g), (M_a, A_a, b_a), K_ga = load(path)
    gyro, acc = M_g is not None, M_a is not None
    print(f"== {name} ({' + '.join(s for s, h in (('gyro', gyro), ('accelerometer', acc), ('g-sensitivity', K_ga.any())) if h)})")
    ours_a = A_a @ (raw_a - b_a) if acc else raw_a
    ours_w = A_g @ (raw_w - b_g - K_ga @ ours_a) if gyro else raw_w
    applied_w, applied_a = apply_sample(path, gyro, acc)
    check(close(np.degrees(ours_w), np.degrees(applied_w), APPLY_TOL_DPS) and close(ours_a, applied_a, APPLY_TOL_M_S2),
          "A_a (a - b_a), A_g (w - b_g - K_ga a_c) from the file equal imualign apply")

    def agrees(what, w, a):
        check(close(np.degrees(w), np.degrees(applied_w), APPLY_TOL_DPS) and close(a, applied_a, APPLY_TOL_M_S2),
              what + " equals imualign apply to its printed decimals")

    # A mirrored M (det < 0: the imucal session's raw gyro axes) has no OpenVINS rotation:
    # the export refuses it.
    mirrored = (gyro and np.linalg.det(M_g) < 0) or (acc and np.linalg.det(M_a) < 0)
    if mirrored:
        r = subprocess.run([CLI, "export", "--calibration", path, "--format", "openvins", "--noise", "consumers_allan.json",
                            "--out", "consumers_openvins_mirrored.yaml"], cwd=WORK, capture_output=True, text=True)
        check(r.returncode == 1 and "left-handed" in r.stderr and not os.path.exists(os.path.join(WORK, "consumers_openvins_mirrored.yaml")),
              "openvins: a mirrored M is refused (no rotation decomposes it), nothing written")
    else:
        # OpenVINS kalibr_imu_chain.yaml: PyYAML (Kalibr's reader) and OpenCV (OpenVINS's).
        out = "consumers_openvins.yaml"
        run("export", "--calibration", path, "--format", "openvins", "--noise", "consumers_allan.json", "--rostopic", "/imu/data",
            "--out", out)
        y = yaml.safe_load(open(os.path.join(WORK, out)))["imu0"]
        R = np.array(y["imualign_R_IMU_global"])
        Tw, Rg, Ta, Ra, Tg = (np.array(y.get(k, np.eye(3) if k != "Tg" else np.zeros((3, 3)))) for k in ("Tw", "R_IMUtoGYRO", "Ta", "R_IMUtoACC", "Tg"))
        if gyro:
            check(close(Tw @ Rg @ R, M_g, 1e-15), "openvins/PyYAML: Tw R_IMUtoGYRO R_IMU_global = M_gyro")
        if acc:
            check(close(Ta @ Ra @ R, M_a, 1e-15), "openvins/PyYAML: Ta R_IMUtoACC R_IMU_global = M_accel")
        # OpenVINS "kalibr" model: a_I = R_ACCtoIMU Da (a_m - b_a), w_I = R_GYROtoIMU Dw (w_m - Tg a_I - b_g)
        # (Dw = Tw^-1, Da = Ta^-1; biases from the file: OpenVINS estimates them online); our
        # corrected values are in the global frame = R^T (.)_I. An absent sensor: Tw = R = I.
        a_I = Ra.T @ np.linalg.inv(Ta) @ (raw_a - (b_a if acc else 0))
        w_I = Rg.T @ np.linalg.inv(Tw) @ (raw_w - Tg @ a_I - (b_g if gyro else 0))
        if gyro:
            check(close(R.T @ w_I, ours_w, 1e-14), "openvins: OpenVINS's gyro correction equals A (w - b - K_ga a_c)")
        if acc:
            check(close(R.T @ a_I, ours_a, 1e-14), "openvins: OpenVINS's accelerometer correction equals A_a (a - b_a)")
        agrees("openvins: OpenVINS's correction", R.T @ w_I, R.T @ a_I)
        if not gyro:
            check(close(Tw, np.eye(3), 0) and close(Rg, np.eye(3), 0), "openvins: no gyro -> Tw = R_IMUtoGYRO = I")
        if not acc:
            check(close(Ta, np.eye(3), 0) and close(Ra, np.eye(3), 0), "openvins: no accelerometer -> Ta = R_IMUtoACC = I")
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
                if gyro:
                    check(close(cvm["Tw"] @ cvm["R_IMUtoGYRO"] @ cvm["imualign_R_IMU_global"], M_g, 1e-15), "openvins/OpenCV: M_gyro")
                if acc:
                    check(close(cvm["Ta"] @ cvm["R_IMUtoACC"] @ cvm["imualign_R_IMU_global"], M_a, 1e-15), "openvins/OpenCV: M_accel")
                Rc = cvm["imualign_R_IMU_global"]
                a_Ic = cvm["R_IMUtoACC"].T @ np.linalg.inv(cvm["Ta"]) @ (raw_a - (b_a if acc else 0))
                w_Ic = cvm["R_IMUtoGYRO"].T @ np.linalg.inv(cvm["Tw"]) @ (raw_w - cvm.get("Tg", np.zeros((3, 3))) @ a_Ic - (b_g if gyro else 0))
                agrees("openvins/OpenCV: OpenVINS's correction", Rc.T @ w_Ic, Rc.T @ a_Ic)
                check(all(float(cv[k][0]) == v for k, v in noise.items()), "openvins/OpenCV: noise keys")
                check(cv["model"] == ["kalibr"], "openvins/OpenCV: model kalibr")
        else:
            print("skip openvins/OpenCV: the OpenCV reader was not built (install libopencv-core-dev)")

    # Kalibr imu.yaml: PyYAML (noise only: Kalibr's imu.yaml has no intrinsics).
    run("export", "--calibration", path, "--format", "kalibr", "--noise", "consumers_allan.json", "--out", "consumers_kalibr.yaml")
    k = yaml.safe_load(open(os.path.join(WORK, "consumers_kalibr.yaml")))
    check(all(k[key] == v for key, v in noise.items()) and k["update_rate"] == fs and k["rostopic"] == "/imu0",
          "kalibr/PyYAML: imu.yaml keys equal the allan JSON's values")

    # imu_tk: 21 whitespace-separated numbers per triad, as CalibratedTriad_::load reads them.
    # imu_tk has no g-sensitivity: with K_ga != 0 its gyro correction is not apply's.
    for stale in ("gyro", "acc"):
        if os.path.exists(os.path.join(WORK, f"consumers_imutk_{stale}.calib")):
            os.remove(os.path.join(WORK, f"consumers_imutk_{stale}.calib"))
    flipped = any(A is not None and np.diag(A).min() <= 0 for A in (A_g, A_a))
    if flipped:  # imu_tk's scale factors are positive: a flipped axis cannot be written as T K
        r = subprocess.run([CLI, "export", "--calibration", path, "--format", "imu-tk", "--out", "consumers_imutk_flipped",
                            "--drop-g-sensitivity"], cwd=WORK, capture_output=True, text=True)
        check(r.returncode == 1 and "is not positive" in r.stderr and not os.path.exists(os.path.join(WORK, "consumers_imutk_flipped_gyro.calib")),
              "imu-tk: a non-positive diagonal of A is refused, nothing written")
    else:
        if K_ga.any():
            r = subprocess.run([CLI, "export", "--calibration", path, "--format", "imu-tk", "--out", "consumers_imutk"], cwd=WORK,
                               capture_output=True, text=True)
            check(r.returncode == 1 and "--drop-g-sensitivity" in r.stderr, "imu-tk: a calibration with K_ga is refused without --drop-g-sensitivity")
        run("export", "--calibration", path, "--format", "imu-tk", "--out", "consumers_imutk", *(["--drop-g-sensitivity"] if K_ga.any() else []))
        tk = {}
        for triad, A, b, raw in (("gyro", A_g, b_g, raw_w), ("acc", A_a, b_a, raw_a)):
            f = os.path.join(WORK, f"consumers_imutk_{triad}.calib")
            if A is None:
                check(not os.path.exists(f), f"imu-tk: no {triad} file for a calibration without it")
                tk[triad] = raw
                continue
            v = np.array([float(x) for x in open(f).read().split()])
            check(v.size == 21, f"imu-tk {triad}: 21 numbers")
            T, K, B = v[:9].reshape(3, 3), v[9:18].reshape(3, 3), v[18:]
            check(close(T @ K, A, 1e-15 * max(1.0, np.abs(A).max())) and close(B, b, 0), f"imu-tk {triad}: T K = A, B = b")
            tk[triad] = T @ K @ (raw - B)
        check(close(tk["acc"], ours_a, 1e-14 * max(1.0, np.abs(ours_a).max())), "imu-tk acc: X' = T K (X - B) equals A_a (a - b_a)")
        if not K_ga.any():
            if gyro:
                check(close(tk["gyro"], ours_w, 1e-14), "imu-tk gyro: X' = T K (X - B) equals A_g (w - b_g)")
            agrees("imu-tk: imu_tk's correction", tk["gyro"], tk["acc"])
        else:
            agrees("imu-tk: imu_tk's accelerometer correction (its gyro lacks K_ga)", applied_w, tk["acc"])

    # imucal: json, imucal's own formulas, gyro in deg/s.
    run("export", "--calibration", path, "--format", "imucal", "--out", "consumers_imucal.json")
    m = json.load(open(os.path.join(WORK, "consumers_imucal.json")))
    check(m["cal_type"] == "Ferraris" and m["_format_version"] == "2.0.0" and m["gyr_unit"] == "deg/s", "imucal: cal_type, version, unit")
    if gyro:
        check(close(np.array(m["K_g"]) @ np.array(m["R_g"]), M_g, 1e-15 * max(1.0, np.abs(M_g).max())), "imucal: K_g R_g = M_gyro")
    else:
        check(m["K_g"] is None and m["b_g"] is None and m["K_ga"] is None, "imucal: no gyro -> null K_g, R_g, K_ga, b_g")
    if acc:
        acc_c = np.linalg.inv(m["R_a"]) @ np.linalg.inv(m["K_a"]) @ (raw_a - np.array(m["b_a"]))
        check(close(acc_c, ours_a, 1e-14 * max(1.0, np.abs(ours_a).max())), "imucal: R_a^-1 K_a^-1 (acc - b_a) equals A_a (a - b_a)")
    else:
        check(m["K_a"] is None and m["b_a"] is None, "imucal: no accelerometer -> null K_a, R_a, b_a")
        acc_c = raw_a
    if gyro:
        gyr_c = np.radians(np.linalg.inv(m["R_g"]) @ np.linalg.inv(m["K_g"]) @ (raw_dps - np.array(m["K_ga"]) @ acc_c - np.array(m["b_g"])))
        check(close(gyr_c, ours_w, 1e-14), "imucal: imucal's gyro correction equals A_g (w - b_g - K_ga a_c)")
    else:
        gyr_c = raw_w
    agrees("imucal: imucal's correction", gyr_c, acc_c)

    # C header: the macros hold A and b exactly (17 digits); the firmware's formula on them.
    run("export", "--calibration", path, "--format", "c-header", "--name", "fw", "--out", "consumers_fw.h")
    h = open(os.path.join(WORK, "consumers_fw.h")).read()
    num = r"-?[0-9.]+(?:e[+-]?[0-9]+)?"

    def macro(name):
        return np.array([float(x) for x in re.findall(num, re.search(r"#define " + name + r" (.*)", h).group(1))])

    check(("#define FW_HAS_GYRO 1" in h) == gyro and ("#define FW_HAS_ACCEL 1" in h) == acc, "c-header: FW_HAS_GYRO, FW_HAS_ACCEL")
    if gyro:
        check(close(macro("FW_GYRO_A").reshape(3, 3), A_g, 1e-15 * max(1.0, np.abs(A_g).max())), "c-header: FW_GYRO_A = A_gyro")
        check(close(np.radians(macro("FW_GYRO_BIAS_DPS")), b_g, 1e-18 * max(1.0, np.abs(b_g).max())), "c-header: FW_GYRO_BIAS_DPS = b_gyro")
    if acc:
        check(close(macro("FW_ACCEL_A").reshape(3, 3), A_a, 1e-15 * max(1.0, np.abs(A_a).max())) and close(macro("FW_ACCEL_BIAS_M_S2"), b_a, 0),
              "c-header: accelerometer A, b")
    a_fw = macro("FW_ACCEL_A").reshape(3, 3) @ (raw_a - macro("FW_ACCEL_BIAS_M_S2"))
    w_fw = macro("FW_GYRO_A").reshape(3, 3) @ (raw_dps - macro("FW_GYRO_BIAS_DPS") - macro("FW_K_GA_DPS_PER_M_S2").reshape(3, 3) @ a_fw)
    agrees("c-header: a_c = A_a (a - b_a), w_c = A_g (w - b_g - K_ga a_c) from the header", np.radians(w_fw), a_fw)

# Short values (2e-06 in the catalogue's allan JSON) stay YAML floats for PyYAML.
run("export", "--calibration", os.path.join(SRC, "tests", "runtime", "data", "cal_v1.json"), "--format", "openvins", "--noise",
    os.path.join(SRC, "tests", "cli", "catalogue", "consumers_allan_imu.json"), "--out", "consumers_short.yaml")
y = yaml.safe_load(open(os.path.join(WORK, "consumers_short.yaml")))["imu0"]
check(y["gyroscope_random_walk"] == 2e-6 and isinstance(y["gyroscope_random_walk"], float), "openvins/PyYAML: 2e-06 is read as a float")

if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("all consumer parse-back checks passed")
