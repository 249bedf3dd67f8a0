"""No-rate-table methods (accelerometer static poses, rigid alignment, angle method) on
exact synthetic data, and the exchange formats (C header, OpenVINS intrinsics) round trip."""
import math
import re

import numpy as np

import imualign as ia


def rot(v):
    return ia.rotation_from_vector(np.asarray(v, dtype=float))


def test_accel_least_squares_recovers_exact_model():
    M = ia.compose(np.array([1.002, 0.997, 1.001]), np.array([0.002, -0.001, 0.0015]), np.eye(3))
    b = np.array([0.05, -0.03, 0.08])
    g = 9.80665
    rng = np.random.default_rng(2)
    poses = []
    for k in range(18):
        d = rng.normal(size=3)
        d /= np.linalg.norm(d)
        p = ia.StaticInterval()
        p.label = f"p{k}"
        p.count = 1000
        p.mean_accel_m_s2 = M @ (g * d) + b
        p.accel_var_m2_s4 = np.full(3, 1e-6)
        p.accel_cov_of_mean_m2_s4 = np.eye(3) * 1e-9
        poses.append(p)
    o = ia.AccelStaticOptions()
    o.gravity_m_s2 = g
    r = ia.calibrate_accel_static(poses, o)
    # M_a is determined up to a rotation by |f| = g; the non-rotational part and the bias are exact
    np.testing.assert_allclose(r.estimate.bias_si, b, atol=1e-8)
    np.testing.assert_allclose(r.estimate.M @ r.estimate.M.T, M @ M.T, atol=1e-8)


def test_rigid_alignment_recovers_rotation():
    R = rot([0.01, -0.02, 0.03])
    obs = [ia.VectorObservation(R @ w, w, 0.0, str(i)) for i, w in enumerate(np.eye(3) * 1.7)]
    r = ia.solve_rigid_alignment(obs)
    np.testing.assert_allclose(r.R_sensor_ref, R, atol=1e-12)


def test_rigid_residual_check_flags_a_scale_error():
    R = rot([0.01, -0.02, 0.03])
    rng = np.random.default_rng(4)
    sigma = 1e-3
    axes = np.vstack([np.eye(3), -np.eye(3)]) * 1.5
    for scale, suspect in ((1.0, False), (1.02, True)):
        S = np.diag([scale, 1.0, 1.0])
        obs = [ia.VectorObservation(R @ S @ w + rng.normal(scale=sigma, size=3), w, sigma, str(i))
               for i, w in enumerate(axes)]
        r = ia.solve_rigid_alignment(obs)
        assert r.estimate.check.tested and r.estimate.check.dof == 15
        assert r.estimate.check.suspect == suspect, r.estimate.check.summary
        assert abs(r.estimate.condition_number - 1.0) < 1e-12


def test_angle_method_recovers_M():
    M = ia.compose(np.array([1.001, 0.999, 1.0005]), np.full(3, 1e-3), rot([0.01, 0.0, -0.01]))
    rots = []
    for i, axis in enumerate(np.vstack([np.eye(3), -np.eye(3)])):
        a = ia.AngleRotation()
        a.label = str(i)
        a.t_begin_s, a.t_end_s = 0.0, 4.0
        a.reference_rad = axis * 2 * math.pi
        a.integrated_rad = M @ a.reference_rad
        rots.append(a)
    r = ia.calibrate_angles(rots)
    np.testing.assert_allclose(r.estimate.M, M, atol=1e-12)


def test_c_header_holds_A_and_bias():
    m = ia.TriadModel(ia.compose(np.array([1.001, 1, 1]), np.full(3, 1e-3), rot([0.01, 0, 0])), np.radians([0.2, 0, -0.1]))
    h = ia.c_header(m, name="fw_gyro", unit="dps")
    num = r"(-?[0-9.]+(?:e[+-]?[0-9]+)?)"
    a = re.search(r"#define FW_GYRO_GYRO_A (.*)", h).group(1)
    vals = np.array([float(x) for x in re.findall(num, a)]).reshape(3, 3)
    np.testing.assert_allclose(vals, np.linalg.inv(m.M), rtol=0, atol=1e-15)
    bias = re.search(r"#define FW_GYRO_GYRO_BIAS_DPS (.*)", h).group(1)
    np.testing.assert_allclose(np.array([float(x) for x in re.findall(num, bias)]), np.degrees(m.b_rad_s), rtol=1e-15, atol=0)
    assert "#define FW_GYRO_HAS_ACCEL 0" in h


# CONSISTENCY TEST (compares the code with itself, not a correctness test): an export-then-read round trip.
def test_openvins_intrinsics_round_trip():
    Mg = ia.compose(np.array([1.001, 0.999, 1.0]), np.full(3, 1e-3), rot([0.01, -0.01, 0.02]))
    Ma = ia.compose(np.array([1.0, 1.002, 0.998]), np.full(3, -1e-3), rot([-0.01, 0.005, 0.0]))
    i = ia.intrinsics_from_models(Mg, Ma)
    assert np.allclose(np.triu(i.Tw, 1), 0) and np.allclose(np.triu(i.Ta, 1), 0)
    text = ia.imu_chain_yaml(i, update_rate_hz=400.0, gyroscope_noise_density_rad_s_rthz=1e-4)
    back = ia.parse_imu_chain_yaml(text)
    np.testing.assert_allclose(ia.gyro_M_from_intrinsics(back), Mg, atol=1e-15)
    np.testing.assert_allclose(ia.accel_M_from_intrinsics(back), Ma, atol=1e-15)
    assert "gyroscope_noise_density: 0.0001" in text


def test_static_detection_uses_the_gyro_for_a_turn_about_the_vertical():
    """Issue 13: a 5 deg/s yaw turn (gravity fixed in the sensor frame) between rests is no
    static interval; the accelerometer alone calls all of it static and the rotation check
    names it (E67)."""
    rng = np.random.default_rng(5)
    rate_hz, g = 100.0, 9.80665
    rate = np.concatenate([np.zeros(1000), np.full(1800, math.radians(5.0)), np.zeros(1000)])
    n = rate.size
    t = np.arange(n) / rate_hz
    accel = np.tile([0.0, 0.0, g], (n, 1)) + rng.normal(scale=0.02, size=(n, 3))
    bias = np.array([0.004, -0.002, 0.003])
    gyro = np.outer(rate, [0.0, 0.0, 1.0]) + bias + rng.normal(scale=0.003, size=(n, 3))
    log = ia.ImuLog(t, accel, gyro)
    d = ia.detect_static_intervals(log)
    assert len(d.intervals) == 2
    assert d.intervals[0].t_end_s < 10.0 and d.intervals[1].t_begin_s > 28.0
    np.testing.assert_allclose(d.gyro_bias_estimate_rad_s, bias, atol=5e-4)
    assert d.gyro_rejected_s > 17.0 and not d.warnings
    o = ia.StaticDetectionOptions()
    o.use_gyro = False
    a = ia.detect_static_intervals(log, o)
    assert len(a.intervals) == 1 and a.rotation[0].rotates and len(a.warnings) == 1
    assert abs(a.rotation[0].angle_rad - math.radians(90.0)) < math.radians(1.0)
