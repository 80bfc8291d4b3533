#!/usr/bin/env python3
"""Tracking across a controller failover (failover_test.sh).

  failover.py WATCH_LOG SIGNAL_T_S TRACE_CSV REF_CSV WINDOW_S LEASE_S PERIOD_S MARGIN [--cold]

WATCH_LOG is the watch probe's log of robot 1 (S lines: k, t, applied torque, stale counter);
SIGNAL_T_S the sim time of the primary's SIGKILL/SIGSTOP; TRACE_CSV `nadc record`'s trace of
the robot (err_norm per k; realtime: a step whose samples did not all arrive is left out);
REF_CSV the same robot, scenario and seed run in process (`nadc sim`), never interrupted.
Prints NAME=VALUE fields:
  gap         intervals in [signal, signal + 5 s] with a stale or zero torque (watch log;
              robot 1 only, the warm standby's robot)
  gap_limit   LEASE_S / PERIOD_S: the owner changes within the liveliness lease
  switch_t    first t after the signal's braked intervals with a non-zero torque again (the
              new owner's first command; the signal's t when no interval braked)
  before, ref_before   RMS of err_norm over [signal - WINDOW_S, signal): run and reference
  after, ref_after     RMS over [switch_t, switch_t + WINDOW_S)
  ratio       after / ref_after: the run after the switch against the uninterrupted run
  before_ratio  before / ref_before: the same before the signal (the realtime run tracks as the
              in-process one, a control of the comparison itself)
  inn_ratio, inn_before_ratio, inn_after   the same for the RMS of |innovation| (innov_r,
              innov_l): the estimator's own error, which stalls of the machine barely move
  stale_before, stale_after   intervals the plant counted stale or late in those windows
              (robot 1)
  limit       1 + MARGIN
With --cold the gap is not computed (another robot than the watch's). Exit 2 on bad input.
"""
import csv
import math
import sys

sys.path.insert(0, __import__("os").path.dirname(__file__))
import analyse  # noqa: E402  (the watch log parser)


def columns(path, value):
    with open(path) as f:
        return {int(r["k"]): (float(r["t"]), value(r)) for r in csv.DictReader(f)}


def errors(path):
    return columns(path, lambda r: float(r["err_norm"]))


def innovations(path):
    return columns(path, lambda r: math.hypot(float(r["innov_r"]), float(r["innov_l"])))


def stale_between(states, lo, hi):
    """Intervals the plant counted stale or late in [lo, hi) (its cumulative counters): a
    command that came late or not at all, which a realtime run shares with no other run."""
    span = [s["stale"] + s["late"] for s in states if lo <= s["t"] < hi]
    return span[-1] - span[0] if span else 0


def rms(rows, lo, hi):
    values = [e for (t, e) in rows.values() if lo <= t < hi]
    if len(values) < 0.5 * (hi - lo) / 0.05:
        print(f"too few rows in [{lo:.2f}, {hi:.2f}): {len(values)}")
        sys.exit(2)
    return math.sqrt(sum(e * e for e in values) / len(values))


def main():
    args = [a for a in sys.argv[1:] if a != "--cold"]
    cold = "--cold" in sys.argv
    if len(args) != 8:
        print(__doc__)
        sys.exit(2)
    watch, signal_t = args[0], float(args[1])
    trace, ref = errors(args[2]), errors(args[3])
    trace_inn, ref_inn = innovations(args[2]), innovations(args[3])
    window, lease, period, margin = (float(a) for a in args[4:8])
    out = {}
    switch_t = signal_t + lease
    if not cold:
        states = analyse.load(watch)[0]
        span = [s for s in states if signal_t <= s["t"] < signal_t + 5.0]
        if not span:
            print("no RobotState after the signal")
            sys.exit(2)
        stale0 = span[0]["stale"]
        gap = 0
        for s in span:
            if analyse.zero(s["tau"]) or s["stale"] > stale0:
                gap += 1
            stale0 = max(stale0, s["stale"])
        # The old owner's last command holds until the deadline; the robot then brakes (zero
        # torque) until the new owner's first command. No zero at all: a seamless switch.
        first_zero = next((s["t"] for s in span if analyse.zero(s["tau"])), None)
        switch_t = signal_t if first_zero is None else next(
            (s["t"] for s in span if s["t"] > first_zero and not analyse.zero(s["tau"])),
            signal_t + 5.0)
        out.update(gap=gap, gap_limit=int(round(lease / period)))
    out["switch_t"] = round(switch_t, 3)
    out["before"] = rms(trace, signal_t - window, signal_t)
    out["ref_before"] = rms(ref, signal_t - window, signal_t)
    out["after"] = rms(trace, switch_t, switch_t + window)
    out["ref_after"] = rms(ref, switch_t, switch_t + window)
    out["ratio"] = out["after"] / out["ref_after"]
    out["before_ratio"] = out["before"] / out["ref_before"]
    # The estimator itself: |i_k| (the Kalman innovation, (25)) of the run against the
    # reference. It measures what the weights know of the robot whatever torque was applied, so
    # a braked interval (a stall of the machine) barely moves it, unlike the tracking error.
    out["inn_before_ratio"] = rms(trace_inn, signal_t - window, signal_t) / rms(
        ref_inn, signal_t - window, signal_t)
    out["inn_after"] = rms(trace_inn, switch_t, switch_t + window)
    out["inn_ratio"] = out["inn_after"] / rms(ref_inn, switch_t, switch_t + window)
    if not cold:
        out["stale_before"] = stale_between(states, signal_t - window, signal_t)
        out["stale_after"] = stale_between(states, switch_t, switch_t + window)
    out["limit"] = 1.0 + margin
    print(" ".join(f"{k}={v:.6g}" if isinstance(v, float) else f"{k}={v}" for k, v in out.items()))


if __name__ == "__main__":
    main()
