#!/usr/bin/env python3
"""Checks the samples that `nadc echo TOPIC --json` printed (one JSON object per line).

  check_samples.py diagnostics FILE --min N      innovations finite, k increasing, mean diag(P)
                                                 decreasing over the window
  check_samples.py health FILE --level L [--robot ID]
                                                 HealthStatus of the robot: newest of every
                                                 service OK (L = OK), or of some service at L
  check_samples.py stopped FILE --min N          RobotState: zero applied torque, stale
                                                 intervals counting up (no controller)
  check_samples.py applied FILE --min N          RobotState: a non-zero torque applied in at
                                                 least 90 % of the samples (a controller)

Exit 0 when the check holds; otherwise 1 with one line saying what does not hold.
"""
import argparse
import json
import math
import sys


def fail(message):
    print(f"check_samples: {message}", file=sys.stderr)
    sys.exit(1)


def load(path):
    samples = []
    with open(path, encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.strip()
            if not line or not line.startswith("{"):
                continue  # progress or log lines are not samples
            try:
                obj = json.loads(line)
            except json.JSONDecodeError as e:
                fail(f"{path}:{number}: not JSON ({e}): {line[:120]}")
            # The sample itself, whether printed bare or wrapped with its topic.
            for wrapper in ("sample", "data", "value"):
                if isinstance(obj.get(wrapper), dict):
                    obj = obj[wrapper]
                    break
            samples.append(obj)
    return samples


def field(sample, *names):
    for name in names:
        if name in sample:
            return sample[name]
    fail(f"no field {' or '.join(names)} in sample: {json.dumps(sample)[:200]}")


def finite(values):
    if isinstance(values, (int, float)):
        values = [values]
    return all(isinstance(v, (int, float)) and math.isfinite(v) for v in values)


LEVELS = {0: "OK", 1: "DEGRADED", 2: "FAULT"}


def level_name(value):
    if isinstance(value, int):
        return LEVELS.get(value, str(value))
    return str(value).upper().removeprefix("HEALTH_")


def check_diagnostics(samples, minimum):
    if len(samples) < minimum:
        fail(f"{len(samples)} EstimatorDiagnostics samples, expected at least {minimum}")
    ks = [field(s, "k") for s in samples]
    if any(b <= a for a, b in zip(ks, ks[1:])):
        fail(f"step k does not increase from sample to sample: {ks[:20]}...")
    for s in samples:
        if not finite(field(s, "innovation_Nm", "innovation")):
            fail(f"non-finite innovation at k = {s['k']}: {field(s, 'innovation_Nm', 'innovation')}")
    p = [field(s, "p_diag_mean") for s in samples]
    if not finite(p):
        fail("non-finite mean diag(P)")
    tenth = max(1, len(p) // 10)
    first, last = sum(p[:tenth]) / tenth, sum(p[-tenth:]) / tenth
    if not last < first:
        fail(f"mean diag(P) does not decrease: first {tenth} samples {first:.6g}, last {tenth} {last:.6g}")
    print(f"{len(samples)} samples, k {ks[0]}..{ks[-1]}, innovations finite, "
          f"mean diag(P) {first:.6g} -> {last:.6g}")


def check_health(samples, level, robot):
    """OK: the newest sample of every service of the robot is OK. Otherwise: the newest
    sample of some service is at `level`. (HealthStatus is durable: a late joiner also gets
    older states, so only the newest per service counts.)"""
    mine = [s for s in samples if field(s, "robot_id") == robot]
    if not mine:
        fail(f"no HealthStatus of robot {robot} among {len(samples)} samples")
    newest = {}
    for s in mine:
        newest[str(s.get("service", ""))] = s
    levels = {service: level_name(field(s, "level")) for service, s in newest.items()}
    at = [service for service, name in levels.items() if name == level]
    if level == "OK" and len(at) != len(levels):
        fail(f"robot {robot} is not OK everywhere: {levels}")
    if not at:
        fail(f"no service of robot {robot} at {level}: {levels}")
    reasons = sorted({r.get("code", "?") for service in at
                      for r in newest[service].get("reasons", [])})
    print(f"{len(mine)} HealthStatus samples of robot {robot}; newest per service {levels}; "
          f"reasons at {level}: {reasons or 'none'}")


def check_stopped(samples, minimum):
    if len(samples) < minimum:
        fail(f"{len(samples)} RobotState samples, expected at least {minimum}")
    torques = [field(s, "tau_applied_Nm") for s in samples]
    moving = [t for t in torques if any(abs(x) > 0.0 for x in t)]
    if moving:
        fail(f"{len(moving)} of {len(samples)} samples apply a torque without a controller: {moving[:3]}")
    stale = [field(s, "stale_intervals") for s in samples]
    if not stale[-1] > stale[0]:
        fail(f"stale intervals do not count up: {stale[0]} -> {stale[-1]}")
    print(f"{len(samples)} RobotState samples with zero applied torque; stale intervals "
          f"{stale[0]} -> {stale[-1]}")


def check_applied(samples, minimum):
    """Nearly every sample applies a torque: a late command (stale interval, zero torque) now
    and then is tolerated on a loaded machine, a missing controller is not."""
    if len(samples) < minimum:
        fail(f"{len(samples)} RobotState samples, expected at least {minimum}")
    idle = [s for s in samples if not any(abs(x) > 0.0 for x in field(s, "tau_applied_Nm"))]
    if len(idle) > len(samples) // 10:
        fail(f"{len(idle)} of {len(samples)} samples apply no torque: k = {[s['k'] for s in idle][:10]}")
    stale = [field(s, "stale_intervals") for s in samples]
    print(f"{len(samples) - len(idle)} of {len(samples)} RobotState samples apply a torque; "
          f"stale intervals {stale[0]} -> {stale[-1]}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("check", choices=["diagnostics", "health", "stopped", "applied"])
    parser.add_argument("file")
    parser.add_argument("--min", type=int, default=1)
    parser.add_argument("--level", default="OK")
    parser.add_argument("--robot", type=int, default=1)
    args = parser.parse_args()
    samples = load(args.file)
    if args.check == "diagnostics":
        check_diagnostics(samples, args.min)
    elif args.check == "health":
        check_health(samples, args.level.upper(), args.robot)
    elif args.check == "stopped":
        check_stopped(samples, args.min)
    else:
        check_applied(samples, args.min)


if __name__ == "__main__":
    main()
