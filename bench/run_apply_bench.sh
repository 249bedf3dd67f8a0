#!/usr/bin/env bash
# Issue 2, point 3: `apply` on a 10-million-row log. Generates the log (about 550 MB) in a
# temporary folder, runs the parse-only baseline and the library's correct_log, then the
# whole `imualign apply` command with its peak memory (from the kernel's rusage of the
# child). Usage: bash bench/run_apply_bench.sh [ROWS]   (build first: bash scripts/build.sh)
# BENCH_DIR (default /tmp) is where the logs go: the output is fsync'ed before it replaces
# its target, so on a disk the figure is bounded by the disk's write speed (printed first);
# BENCH_DIR=/dev/shm measures the tool itself.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bin=$root/build/bin
rows=${1:-10000000}
work=$(mktemp -d "${BENCH_DIR:-/tmp}/imualign_apply_bench.XXXXXX")
trap 'rm -rf "$work"' EXIT
echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "work folder: $work ($(df --output=fstype "$work" | tail -1)); its fsync'ed write speed:"
dd if=/dev/zero of="$work/dd" bs=1M count=500 conv=fsync 2>&1 | tail -1
rm -f "$work/dd"
"$bin/bench_apply" generate "$work/log.csv" "$rows"
"$bin/bench_apply" parse "$work/log.csv"
"$bin/bench_apply" parse "$work/log.csv"
sync; "$bin/bench_apply" apply "$work/log.csv" "$work/out_lib.csv"
# A calibration file for the CLI, from a quick simulated session.
"$bin/imualign" simulate --schedule "$root/examples/schedules/six_position_100dps.json" --sample-rate-hz 200 \
  --out "$work/s.csv" --truth "$work/t.json" --quiet 2>/dev/null
"$bin/imualign" calibrate --log "$work/s.csv" --schedule "$root/examples/schedules/six_position_100dps.json" \
  --out "$work/cal.json" >/dev/null 2>&1
python3 - "$bin/imualign" "$work" <<'PY'
import resource, subprocess, sys, time
exe, work = sys.argv[1], sys.argv[2]
t0 = time.monotonic()
r = subprocess.run([exe, "apply", "--calibration", f"{work}/cal.json", "--in", f"{work}/log.csv",
                    "--out", f"{work}/out_cli.csv", "--quiet"], capture_output=True, text=True)
dt = time.monotonic() - t0
peak_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0
print(f"cli      {r.stderr.strip()}  wall {dt:.3f} s  peak RSS {peak_mb:.1f} MB  exit {r.returncode}")
# Row count and time stamps preserved (text of the first field of every data row).
def times(path):
    with open(path, "rb") as f:
        return [line.split(b",", 1)[0] for line in f if not line.startswith(b"#")]
a, b = times(f"{work}/log.csv"), times(f"{work}/out_cli.csv")
print(f"check    rows in {len(a) - 1}, rows out {len(b) - 1}, time stamps identical: {a == b}")
PY

# Issue 11: both sensors, 6 channels (accelerometer, gyro with g-sensitivity).
"$bin/bench_apply" generate-imu "$work/imu.csv" "$rows"
sync; "$bin/bench_apply" apply-imu "$work/imu.csv" "$work/imu_lib.csv"
rm -f "$work/log.csv" "$work/out_lib.csv" "$work/out_cli.csv" "$work/imu_lib.csv"
python3 - "$bin/imualign" "$work" "$root/tests/cli/catalogue/spine_cal_imu.json" <<'PY'
import os, resource, subprocess, sys, time
exe, work, cal = sys.argv[1], sys.argv[2], sys.argv[3]
size = os.path.getsize(f"{work}/imu.csv")
t0 = time.monotonic()
r = subprocess.run([exe, "apply", "--calibration", cal, "--in", f"{work}/imu.csv", "--out", f"{work}/imu_cli.csv",
                    "--quiet"], capture_output=True, text=True)
dt = time.monotonic() - t0
peak_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0
print(f"cli-imu  {r.stderr.strip()}  wall {dt:.3f} s ({size / 1e6 / dt:.0f} MB/s of input)  peak RSS {peak_mb:.1f} MB"
      f"  exit {r.returncode}")
PY
