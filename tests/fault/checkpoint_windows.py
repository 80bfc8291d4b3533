#!/usr/bin/env python3
"""Tracking error around a controller restart (checkpoint_restart_test.sh).

  checkpoint_windows.py k CKPT_FILE          the step k of a checkpoint (-1: no file yet)
  checkpoint_windows.py windows TRACE_CSV RESTART_K WINDOW_STEPS REF_CSV MARGIN

TRACE_CSV is `nadc record`'s trace_robot1.csv (err_norm = |p_r - p| of the true pose, per k);
RESTART_K the first step answered by the new controller (its log); REF_CSV the trace of the
same scenario and seed without a restart (`nadc sim`: a lockstep DDS run equals it bit for bit,
so up to the restart the two traces are identical). Prints NAME=VALUE fields:
  compared    steps before the restart in both traces (the recorder may miss the first ones)
  mismatched  of those, rows whose physical columns differ from the reference (0 expected)
  lost_tail   rows just before restart_k missing from the trace: the killed controller's
              last torques, which the plant got (the run went on) but which a slower reader
              (the recorder, under load) had not yet received when SIGKILL ended the writer;
              they can never arrive. At most one window of them is accepted.
  before      RMS over [restart_k - lost_tail - W, restart_k - lost_tail) (the old controller)
  after       RMS over [restart_k + 1, restart_k + 1 + W) (the new one; row restart_k still
              shows the old controller's last torque)
  ref_before, ref_after   the same windows of the reference: how the error changes between
              these two windows along the path without any restart
  tolerance   ref_after / ref_before * (1 + MARGIN): "no worse than before the kill", the
              change the path itself brings allowed, plus MARGIN for the restart's own cost
  limit       before * tolerance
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


# The trace's physical columns (state, torque, reference, error): the estimator's diagnostic
# columns of the killed controller's last step may be missing (killed between its torque and
# its diagnostics sample).
PHYSICAL = ("k", "t", "x", "y", "phi", "nu_r", "nu_l", "tau_r", "tau_l", "x_r", "y_r", "phi_r",
            "err_norm")


def load(trace_csv):
    with open(trace_csv) as f:
        return {int(row["k"]): row for row in csv.DictReader(f)}


def windows(trace_csv, restart_k, w, ref_csv, margin):
    run, ref = load(trace_csv), load(ref_csv)
    lost_tail = 0
    while restart_k - lost_tail - 1 not in run and lost_tail <= w:
        lost_tail += 1
    if lost_tail > w:
        print(f"trace misses more than {w} rows before the restart", file=sys.stderr)
        return 2
    end_before = restart_k - lost_tail
    for name, rows in (("trace", run), ("reference", ref)):
        missing = [k for k in range(end_before - w, restart_k + 1 + w)
                   if k not in rows and not (name == "trace" and end_before <= k < restart_k)]
        if missing:
            print(f"{name} misses {len(missing)} rows of the windows, first {missing[0]}",
                  file=sys.stderr)
            return 2
    common = [k for k in run if k < restart_k and k in ref]
    mismatched = sum(1 for k in common if any(run[k][c] != ref[k][c] for c in PHYSICAL))
    err = {k: float(r["err_norm"]) for k, r in run.items()}
    ref_err = {k: float(r["err_norm"]) for k, r in ref.items()}
    before = rms(err, end_before - w, end_before)
    after = rms(err, restart_k + 1, restart_k + 1 + w)
    ref_before = rms(ref_err, end_before - w, end_before)
    ref_after = rms(ref_err, restart_k + 1, restart_k + 1 + w)
    tolerance = ref_after / ref_before * (1.0 + margin)
    print(f"restart_k={restart_k} compared={len(common)} mismatched={mismatched} lost_tail={lost_tail} "
          f"before={before:.6f} after={after:.6f} "
          f"ref_before={ref_before:.6f} ref_after={ref_after:.6f} tolerance={tolerance:.3f} "
          f"limit={before * tolerance:.6f}")
    return 0


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "k":
        print(checkpoint_k(sys.argv[2]))
        return 0
    if len(sys.argv) == 7 and sys.argv[1] == "windows":
        return windows(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), sys.argv[5],
                       float(sys.argv[6]))
    sys.exit(__doc__)


if __name__ == "__main__":
    sys.exit(main())
