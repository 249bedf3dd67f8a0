"""Python reads calibration files through the C++ reader (io::read_imu_calibration,
io::read_calibration_file), so it is as strict (issue 12, "a file means one thing"): the
CLI's rate-table file reads back, and the same file with one key misspelt, at the top, in
the gyro block or in a nested extra, is refused with ValueError naming the key's path, its
line and column and the keys its object takes."""
import json

import pytest

import imualign as ia


def misspelt(src, dst, path, new_key):
    """Copies a calibration JSON with the key at `path` (a list of keys and indices) renamed."""
    j = json.loads(src.read_text())
    obj = j
    for p in path[:-1]:
        obj = obj[p]
    obj[new_key] = obj.pop(path[-1])
    dst.write_text(json.dumps(j, indent=2))
    return str(dst)


def test_a_misspelt_key_is_refused_by_both_readers(session_files, tmp_path):
    cal = session_files / "cal.json"
    back = ia.read_imu_calibration(str(cal))  # the CLI's own file, every extra included
    assert back.gyro is not None
    assert ia.read_calibration_file(str(cal)).version == 3
    cases = [
        (["gyro"], "gyr0", r":\d+:\d+: gyr0: unknown key; the top level takes format, version, created_by, frame, "),
        (["gyro", "bias_dps"], "bais_dps", r":\d+:\d+: gyro\.bais_dps: unknown key; gyro takes sensor, model, method, "),
        (["gyro", "segments", 2, "label"], "lable",
         r":\d+:\d+: gyro\.segments\[2\]\.lable: unknown key; gyro\.segments\[2\] takes step, label, t_begin_s, "),
        (["gyro", "provenance", "inputs", 0, "sha256"], "sha",
         r":\d+:\d+: gyro\.provenance\.inputs\[0\]\.sha: unknown key; gyro\.provenance\.inputs\[0\] takes role, path, sha256$"),
    ]
    for path, new_key, message in cases:
        bad = misspelt(cal, tmp_path / "bad.json", path, new_key)
        for read in (ia.read_imu_calibration, ia.read_calibration_file):
            with pytest.raises(ValueError, match="bad.json" + message):
                read(bad)


def test_the_python_writer_output_reads_back_strictly(session_files, tmp_path):
    imu = ia.read_imu_calibration(str(session_files / "cal.json"))
    ia.write_imu_calibration(str(tmp_path / "imu.json"), imu)
    back = ia.read_imu_calibration(str(tmp_path / "imu.json"))
    assert back.gyro.provenance.method == imu.gyro.provenance.method
    cal = ia.read_calibration_file(str(session_files / "cal.json"))
    ia.write_calibration_file(str(tmp_path / "v3.json"), cal)
    assert ia.read_calibration_file(str(tmp_path / "v3.json")).version == 3
