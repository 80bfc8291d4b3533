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
  check_samples.py fleet FILE --robots SET --min N [--max-stale S | --switch W] [--from-k A]
                         [--to-k B] [--last-k N] [--sent-after NS]
                                                 RobotState of every robot of SET (e.g. 1-10)
                                                 of the steps A..B (or of each robot's last N
                                                 steps): at least N samples each, a torque
                                                 applied in 90 % of them; its stale intervals
                                                 grew by at most S over them (if given); its
                                                 newest sample sent at NS or later (sent_ns,
                                                 the plant's steady clock: the record is
                                                 current, not lagging behind the plant).
                                                 --switch W: the window holds a failover: its
                                                 longest run of steps without a torque (the
                                                 switch) is at most W, the steps without a
                                                 torque besides that run at most 10 %, and the
                                                 stale intervals grew by at most W + 10 %
  check_samples.py step-at FILE --sent-ns NS     prints the first step k that the plant sent
                                                 at its steady clock NS or later (any robot)
  check_samples.py owners FILE --robots SET --strength S [--more-changes-than EARLIER]
                         [--level L] [--no-fault] /healthz (FILE: its JSON body): every robot
                                                 of SET listed, its commands owned by a
                                                 controller of ownership strength S, more owner
                                                 changes than in the /healthz body EARLIER (if
                                                 given), at health level L (if given), none
                                                 FAULT (--no-fault); prints the reasons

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


def robot_set(text):
    """'1-10' or '1,3,5-7': the robot ids, sorted."""
    ids = set()
    try:
        for part in text.split(","):
            first, _, last = part.partition("-")
            ids.update(range(int(first), int(last or first) + 1))
    except ValueError:
        fail(f"--robots {text!r}: expected ids and ranges like 1-10 or 1,3,5-7")
    if not ids or min(ids) < 1:
        fail(f"--robots {text!r}: expected robot ids from 1")
    return sorted(ids)


def longest_run(ks):
    """The longest run of consecutive steps in the sorted list ks."""
    best = run = 0
    for i, k in enumerate(ks):
        run = run + 1 if i and k == ks[i - 1] + 1 else 1
        best = max(best, run)
    return best


def check_fleet(samples, robots, minimum, max_stale, from_k, to_k, last_k, sent_after,
                switch=None):
    """Per robot, over the steps from_k..to_k (or its last last_k steps): enough samples, nearly
    all applying a torque (as check_applied), and the growth of its stale-interval counter.
    With `switch` (a failover in the window), the switch's own run of braked steps is bounded
    by it and the rest of the window is held to check_applied's 10 %."""
    growth, idle_ks, runs, problems = {}, {}, {}, []
    for robot in robots:
        mine = [s for s in samples if field(s, "robot_id") == robot]
        if sent_after is not None and mine:
            newest = max(field(s, "sent_ns") for s in mine)
            if newest < sent_after:
                fail(f"robot {robot}: its newest RobotState was sent "
                     f"{(sent_after - newest) / 1e9:.2f} s before the bound: the record lags")
        if last_k is not None and mine:
            from_k = max(field(s, "k") for s in mine) - last_k + 1
        mine = [s for s in mine if (from_k is None or field(s, "k") >= from_k)
                and (to_k is None or field(s, "k") <= to_k)]
        if len(mine) < minimum:
            fail(f"robot {robot}: {len(mine)} RobotState samples, expected at least {minimum}")
        idle = sorted(field(s, "k") for s in mine
                      if not any(abs(x) > 0.0 for x in field(s, "tau_applied_Nm")))
        idle_ks[robot] = idle
        load = len(mine) // 10  # the braked steps check_applied allows (a loaded machine)
        if switch is None:
            # A stale interval brakes (zero torque): where the stale intervals have a bound of
            # their own, as many idle samples are allowed, not only 10 % of the window.
            allowed = load if max_stale is None else max(load, max_stale)
            if len(idle) > allowed:
                problems.append(f"robot {robot}: {len(idle)} of {len(mine)} samples apply no "
                                f"torque (at most {allowed}): k = {idle[:10]}")
        else:
            run = runs[robot] = longest_run(idle)
            if run > switch:
                problems.append(f"robot {robot}: {run} steps in a row without a torque (the "
                                f"switch may cost {switch}): k = {idle[:10]}")
            elif len(idle) - run > load:
                problems.append(f"robot {robot}: {len(idle) - run} of {len(mine)} samples apply "
                                f"no torque besides the switch's {run} (at most {load}): "
                                f"k = {idle[:10]}")
        stale = [field(s, "stale_intervals") for s in mine]
        growth[robot] = stale[-1] - stale[0]
        bound = max_stale if switch is None else switch + load
        if bound is not None and growth[robot] > bound:
            problems.append(f"robot {robot}: stale intervals grew by {growth[robot]}, more "
                            f"than {bound}")
    if problems:  # every robot's braked steps: a stall of the whole fleet shows as such
        for robot, ks in idle_ks.items():
            print(f"robot {robot}: no torque at k = {ks}", file=sys.stderr)
        fail("; ".join(problems))
    worst = max(growth.values())
    steps = (f" of each robot's last {last_k} steps" if last_k is not None else
             "" if from_k is None and to_k is None else f" of k = {from_k}..{to_k}")
    if switch is not None:
        applied = (f"at most {switch} steps in a row without a torque (the switch), and 10 % "
                   f"besides")
    elif max_stale is not None:
        applied = f"at most 10 % or {max_stale} of each robot's samples without a torque"
    else:
        applied = "a torque applied in >= 90 % of each robot's samples"
    longest = f"; longest run without a torque {max(runs.values())}" if runs else ""
    print(f"{len(robots)} robots, RobotState{steps}: {applied}{longest}; stale intervals grew by "
          f"{worst} at most (per robot: {' '.join(f'{r}:{g}' for r, g in growth.items())})")


def step_at(samples, sent_ns):
    """The first step the plant sent at its steady clock sent_ns or later."""
    later = [field(s, "k") for s in samples if field(s, "sent_ns") >= sent_ns]
    if not later:
        fail(f"no RobotState sent at {sent_ns} ns or later")
    print(min(later))


def healthz_robots(path):
    """The robots of a /healthz body, by id."""
    try:
        with open(path, encoding="utf-8") as f:
            body = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        fail(f"{path}: not the JSON of /healthz ({e})")
    return {r.get("robot"): r for r in body.get("robots", [])}


def check_owners(path, robots, strength, earlier, level, no_fault):
    """The monitor's /healthz body: who owns each robot's commands."""
    listed = healthz_robots(path)
    missing = [r for r in robots if r not in listed]
    if missing:
        fail(f"/healthz lists no robot {missing} (it lists {sorted(listed)})")
    wrong = {r: listed[r].get("owner", {}).get("strength") for r in robots
             if listed[r].get("owner", {}).get("strength") != strength}
    if wrong:
        fail(f"owner strength is not {strength} for robots {wrong}")
    if earlier:
        before = healthz_robots(earlier)
        same = {r: listed[r].get("owner_changes") for r in robots
                if not listed[r].get("owner_changes", 0) > before.get(r, {}).get("owner_changes", 0)}
        if same:
            fail(f"no owner change counted since {earlier} for robots {same}")
    if level:
        off = {r: listed[r].get("state") for r in robots if listed[r].get("state") != level}
        if off:
            fail(f"robots not {level}: {off}")
    if no_fault:
        faulty = {r: listed[r].get("state") for r in robots if listed[r].get("state") == "FAULT"}
        if faulty:
            fail(f"robots FAULT: {faulty}")
    reasons = {}
    for r in robots:
        for reason in listed[r].get("reasons", []):
            reasons[reason.get("code", "?")] = reasons.get(reason.get("code", "?"), 0) + 1
    controllers = sorted({listed[r]["owner"].get("controller", "") for r in robots})
    errors = [listed[r].get("tracking_error_norm", math.nan) for r in robots]
    changes = [listed[r].get("owner_changes", 0) for r in robots]
    print(f"{len(robots)} robots owned by strength {strength} ({'; '.join(controllers)}); "
          f"owner changes {min(changes)}..{max(changes)}; tracking error norm "
          f"mean {sum(errors) / len(errors):.4f} max {max(errors):.4f}; reasons (robots): "
          f"{reasons or 'none'}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("check",
                        choices=["diagnostics", "health", "stopped", "applied", "fleet", "owners",
                                 "step-at"])
    parser.add_argument("file")
    parser.add_argument("--min", type=int, default=1)
    parser.add_argument("--level", default="OK")
    parser.add_argument("--robot", type=int, default=1)
    parser.add_argument("--robots", default="1")
    parser.add_argument("--max-stale", type=int)
    parser.add_argument("--switch", type=int)
    parser.add_argument("--strength", type=int, default=100)
    parser.add_argument("--more-changes-than", default="")
    parser.add_argument("--from-k", type=int)
    parser.add_argument("--to-k", type=int)
    parser.add_argument("--last-k", type=int)
    parser.add_argument("--sent-after", type=int)
    parser.add_argument("--sent-ns", type=int)
    parser.add_argument("--no-fault", action="store_true")
    args = parser.parse_args()
    if args.check == "owners":
        level = args.level.upper() if "--level" in sys.argv else ""
        check_owners(args.file, robot_set(args.robots), args.strength, args.more_changes_than,
                     level, args.no_fault)
        return
    samples = load(args.file)
    if args.check == "diagnostics":
        check_diagnostics(samples, args.min)
    elif args.check == "health":
        check_health(samples, args.level.upper(), args.robot)
    elif args.check == "stopped":
        check_stopped(samples, args.min)
    elif args.check == "fleet":
        if args.switch is not None and args.max_stale is not None:
            fail("fleet: --switch and --max-stale exclude each other")
        check_fleet(samples, robot_set(args.robots), args.min, args.max_stale, args.from_k,
                    args.to_k, args.last_k, args.sent_after, args.switch)
    elif args.check == "step-at":
        if args.sent_ns is None:
            fail("step-at needs --sent-ns NS")
        step_at(samples, args.sent_ns)
    else:
        check_applied(samples, args.min)


if __name__ == "__main__":
    main()
