#!/usr/bin/env python3
"""Tracking error around a controller restart (checkpoint_restart_test.sh).

  checkpoint_windows.py k CKPT_FILE          the step k of a checkpoint (-1: no file yet)
  checkpoint_windows.py windows TRACE_CSV RESTART_K WINDOW_STEPS FIRST_WINDOW_K

TRACE_CSV is `nadc record`'s trace_robot1.csv (err_norm = |p_r - p| of the true pose, per k);
RESTART_K the first step answered by the new controller (its log). Prints NAME=VALUE fields:
  before      RMS over [restart_k - W, restart_k)         (the old controller)
  after       RMS over [restart_k + 1, restart_k + 1 + W) (the new one; row restart_k still
              shows the old controller's last torque)
  tolerance   largest ratio RMS(next window) / RMS(window) between consecutive W-step
              windows from FIRST_WINDOW_K to restart_k: how much the error of this very run
              varies from one window to the next without any restart (at least 1)
  limit       before * tolerance: "no worse than before the kill"
Exit code 0; 2 on a malformed input (a trace missing a row of a window).
"""
import csv
import math
import struct
import sys


def rms(errors, lo, hi):
    values = [errors[k] for k in range(lo, hi)]
    return math.sqrt(sum(e * e for e in values) / len(values))


def checkpoint_k(path):
    try:
        with open(path, "rb") as f:
            data = f.read(92)
    except FileNotFoundError:
        return -1
    # header 16 bytes, identity 68 bytes, then k (i64, little-endian): core's layout, v1.
    return struct.unpack_from("<q", data, 84)[0] if len(data) == 92 else -1


def windows(trace_csv, restart_k, w, first):
    errors = {}
    with open(trace_csv) as f:
        for row in csv.DictReader(f):
            errors[int(row["k"])] = float(row["err_norm"])
    missing = [k for k in range(first, restart_k + 1 + w) if k not in errors]
    if missing:
        print(f"trace misses {len(missing)} rows in [{first}, {restart_k + 1 + w}), "
              f"first {missing[0]}", file=sys.stderr)
        return 2
    before = rms(errors, restart_k - w, restart_k)
    after = rms(errors, restart_k + 1, restart_k + 1 + w)
    series = [rms(errors, lo, lo + w) for lo in range(restart_k - w, first - 1, -w)][::-1]
    ratios = [b / a for a, b in zip(series, series[1:])]
    tolerance = max([1.0] + ratios)
    print(f"restart_k={restart_k} before={before:.6f} after={after:.6f} "
          f"tolerance={tolerance:.3f} limit={before * tolerance:.6f} windows={len(series)}")
    return 0


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "k":
        print(checkpoint_k(sys.argv[2]))
        return 0
    if len(sys.argv) == 6 and sys.argv[1] == "windows":
        return windows(sys.argv[2], *(int(a) for a in sys.argv[3:]))
    sys.exit(__doc__)


if __name__ == "__main__":
    sys.exit(main())
