#!/usr/bin/env python3
"""Reads the log of `nadc-test-probe watch` (tests/support/probe/watch.cpp) and measures what a fault
test asserts. Every time is on the steady clock shared by the plant's sent_ns and the probe.
Prints the figures; exits 1 when an assertion fails (the message says which), 2 on bad input.

  safe_stop LOG --deadline-s D --period-s T    time from the signal to zero torque, and after
  health LOG --since-signal                    what HealthStatus said about the controller
  resume LOG --deadline-s D [--from-ns T]      after SIGCONT (or T): old commands applied or not
  period LOG --from-s A --to-s B               loop period and jitter in a window
  progress LOG --after-s A --min-steps N       RobotState k keeps increasing after A (and, with
             [--min-fraction F]               --min-fraction, by F of the periods of the span)
  counters LOG --marks PROBE-LOG ...           drop counters across an injection
  finite LOG                                   every applied torque is finite
  converge LOG --from-ns T --threshold-m E     when |e| came below E to stay (for --hold-s)
  rematch LOG --from-ns T --hold-s H           when missing_reference stopped growing (for H)
"""
import argparse
import math
import sys


def load(path):
    states, torques, diags, health, signals = [], [], [], [], []
    with open(path) as f:
        for line in f:
            p = line.split()
            if not p:
                continue
            if p[0] == "S":
                states.append(dict(recv=int(p[1]), k=int(p[2]), t=float(p[3]),
                                   tau=(float(p[4]), float(p[5])), stale=int(p[6]),
                                   late=int(p[7]), sent=int(p[8])))
            elif p[0] == "T":
                torques.append(dict(recv=int(p[1]), k=int(p[2]), tau=(float(p[3]), float(p[4])),
                                    state_sent=int(p[5]), sent=int(p[6])))
            elif p[0] == "D":
                diags.append(dict(recv=int(p[1]), k=int(p[2]), dropped=int(p[3]),
                                  rejected=int(p[4]), missing=int(p[5]), error=float(p[6])))
            elif p[0] == "H":
                health.append(dict(recv=int(p[1]), service=p[2], level=p[3],
                                   deadline=int(p[4]), liveliness=int(p[5]), stale=int(p[6]),
                                   dropped=int(p[7]), codes=p[8]))
            elif p[0] == "K":
                signals.append(dict(t=int(p[1]), sig=int(p[2]), pid=int(p[3])))
    if not states:
        print("no RobotState in", path)
        sys.exit(2)
    return states, torques, diags, health, signals


def ms(ns):
    return ns / 1e6


failed = []


def expect(ok, what):
    print(("PASS  " if ok else "FAIL  ") + what)
    if not ok:
        failed.append(what)


def answer_budget(a):
    """How long after sampling the plant waits for the answer of its sample [s]
    (plant_sim/plant_app.cpp: min(0.8 T, deadline) unless --answer-budget-s says otherwise)."""
    if a.answer_budget_s is not None:
        return a.answer_budget_s
    return min(0.8 * a.period_s, a.deadline_s)


def zero(tau):
    return tau[0] == 0.0 and tau[1] == 0.0


def cmd_safe_stop(a):
    states, torques, _, _, signals = load(a.log)
    if not signals:
        print("no signal sent")
        return 2
    kill = signals[0]["t"]
    cont = signals[1]["t"] if len(signals) > 1 else None
    T, D, budget = a.period_s * 1e9, a.deadline_s * 1e9, answer_budget(a) * 1e9
    before = [s for s in states if s["sent"] < kill]
    moving = [s for s in before if not zero(s["tau"])]
    expect(len(moving) >= 20, f"positive control: {len(moving)} RobotState with a non-zero "
           "applied torque before the signal")
    last_cmd = [w for w in torques if w["recv"] <= kill]
    t_last = last_cmd[-1]["recv"] if last_cmd else kill
    after = [s for s in states if s["sent"] > kill and (cont is None or s["sent"] < cont)]
    first_zero = next((i for i, s in enumerate(after) if zero(s["tau"])), None)
    if first_zero is None:
        expect(False, "zero torque applied after the signal")
        return 1
    z = after[first_zero]
    # RobotState k carries the torque of [t_{k-1}, t_k), chosen at tick_{k-1} + answer budget:
    # zero torque is applied from there (tick_{k-1} = sent_ns of RobotState k-1).
    prev = [s for s in states if s["k"] == z["k"] - 1]
    zero_from = (prev[0]["sent"] if prev else z["sent"] - T) + budget
    print(f"signal at 0; last command received {ms(t_last - kill):+.1f} ms; zero torque "
          f"applied from {ms(zero_from - kill):+.1f} ms (step {z['k']}), first zero-torque "
          f"RobotState published {ms(z['sent'] - kill):+.1f} ms")
    print(f"time_to_safe_stop_ms={ms(zero_from - kill):.1f} "
          f"command_age_at_stop_ms={ms(zero_from - t_last):.1f}")
    expect(zero_from - kill <= D + T + 5e6,
           f"zero torque within one deadline of the last command ({ms(D):.0f} ms + one period "
           f"{ms(T):.0f} ms of sampling): {ms(zero_from - kill):.1f} ms")
    expect(zero_from - t_last > D - 5e6,
           f"the last command was applied while it was fresh (age at stop "
           f"{ms(zero_from - t_last):.1f} ms >= deadline)")
    rest = after[first_zero:]
    nonzero = [s["k"] for s in rest if not zero(s["tau"])]
    expect(not nonzero and len(rest) >= 10,
           f"zero torque in all {len(rest)} intervals until the end / SIGCONT "
           f"(non-zero at steps {nonzero[:5]})")
    stale = rest[-1]["stale"] - before[-1]["stale"]
    expect(stale >= len(rest) - 1, f"stale_intervals counted every stopped interval: "
           f"+{stale} for {len(rest)} zero-torque samples")
    ks = [s["k"] for s in after]
    expect(all(b == a_ + 1 for a_, b in zip(ks, ks[1:])),
           f"the plant kept sampling every period while stopped (k {ks[0]}..{ks[-1]})")
    return 1 if failed else 0


def dds_events(path):
    q, l_ = [], []
    with open(path) as f:
        for line in f:
            p = line.split()
            if p and p[0] == "Q":
                q.append(dict(t=int(p[1]), topic=p[2], total=int(p[3]), rc=int(p[4]),
                              robot=int(p[5])))
            elif p and p[0] == "L":
                l_.append(dict(t=int(p[1]), topic=p[2], alive=int(p[3]), not_alive=int(p[4]),
                               change=int(p[5])))
    return q, l_


def cmd_health(a):
    _, _, _, health, signals = load(a.log)
    kill = signals[0]["t"]
    # What DDS itself reports to an independent reader with the services' QoS (the probe).
    q, lv_ = dds_events(a.log)
    qd = next((e for e in q if e["t"] > kill), None)
    ql = next((e for e in lv_ if e["t"] > kill and e["change"] > 0), None)
    print("probe reader (same QoS): first requested-deadline-missed " +
          (f"{ms(qd['t'] - kill):+.0f} ms (get_key_value rc {qd['rc']}, robot {qd['robot']})"
           if qd else "never") + "; first liveliness lost " +
          (f"{ms(ql['t'] - kill):+.0f} ms" if ql else "never"))
    if qd and ql:
        print(f"dds_deadline_missed_ms={ms(qd['t'] - kill):.0f} "
              f"dds_liveliness_lost_ms={ms(ql['t'] - kill):.0f}")
    ctl = [h for h in health if h["service"] == "controller"]
    before = [h for h in ctl if h["recv"] < kill]
    after = [h for h in ctl if h["recv"] >= kill]
    expect(bool(before) and before[-1]["level"] == "OK",
           f"positive control: controller health OK before the signal "
           f"({before[-1]['level'] + ' ' + before[-1]['codes'] if before else 'no report'})")
    if not after or not before:
        expect(False, "HealthStatus of the controller after the signal")
        return 1
    b = before[-1]

    def first(pred):
        return next((h for h in after if pred(h)), None)

    dl = first(lambda h: h["deadline"] > b["deadline"])
    lv = first(lambda h: h["liveliness"] > b["liveliness"])
    fault = first(lambda h: h["level"] == "FAULT")
    deg = first(lambda h: h["level"] != "OK")
    for name, h in (("deadline_missed counted", dl), ("liveliness_lost counted", lv),
                    ("not OK", deg), ("FAULT", fault)):
        print(f"controller {name}: " +
              (f"{ms(h['recv'] - kill):+.0f} ms ({h['level']} {h['codes']})" if h else "never"))
    expect(fault is not None, "the monitor reports the controller FAULT after the signal")
    # DDS itself (a probe reader with the same QoS) is the positive control of each counter.
    expect(qd is not None, "DDS reported missed deadlines of the torque writer to the probe" +
           (f" ({ms(qd['t'] - kill):+.0f} ms)" if qd else ""))
    expect(ql is not None, "DDS reported the torque writer's liveliness lost to the probe" +
           (f" ({ms(ql['t'] - kill):+.0f} ms)" if ql else ""))
    expect(dl is not None and "deadline_missed" in dl["codes"].split(","),
           "the monitor counts the deadline misses of robot 1's controller, reason deadline_missed")
    expect(lv is not None and "liveliness_lost" in lv["codes"].split(","),
           "the monitor counts the controller's liveliness loss, reason liveliness_lost")
    if dl and lv:
        # The writer asserts its liveliness every announcement period, so the lease runs out
        # between lease - announcement and lease after the signal; a deadline (200 ms) sooner.
        earliest = a.lease_s - a.announcement_s
        expect(dl["recv"] < lv["recv"] and lv["recv"] - kill >= earliest * 1e9,
               f"deadline miss ({ms(dl['recv'] - kill):.0f} ms) first, liveliness loss after the "
               f"lease ({ms(lv['recv'] - kill):.0f} ms >= {earliest * 1e3:.0f} ms): the two are "
               "distinguished")
    return 1 if failed else 0


def cmd_resume(a):
    states, torques, _, _, signals = load(a.log)
    if not a.from_ns and len(signals) < 2:
        print("no SIGCONT")
        return 2
    # From SIGCONT, or from a given instant (a restarted plant: only its own states, whose k
    # start over, are looked at).
    cont = a.from_ns or signals[1]["t"]
    what = "SIGCONT" if not a.from_ns else "the restart"
    D = a.deadline_s * 1e9
    budget = answer_budget(a) * 1e9
    late = [w for w in torques if w["recv"] > cont]
    old = [w for w in late if w["recv"] - w["state_sent"] > D]
    print(f"after {what}: {len(late)} WheelTorque, {len(old)} answering a RobotState older "
          f"than the deadline (ages ms: {sorted(round(ms(w['recv'] - w['state_sent'])) for w in old)[:8]})")
    after = [s for s in states if s["sent"] > cont]
    resumed = next((s for s in after if not zero(s["tau"])), None)
    expect(resumed is not None, f"the loop resumed with non-zero torque after {what}" +
           (f" ({ms(resumed['sent'] - cont):.0f} ms)" if resumed else ""))
    # Step k: the plant samples, publishes RobotState k, waits for WheelTorque k until its
    # scheduled tick + budget (not at all when it woke up later than that), else takes the
    # newest command it has (late_commands + 1 in RobotState k+1). RobotState k+1 carries the
    # torque applied: the command with exactly that torque is the one applied (the probe sees
    # what the plant saw). If it answers an older state j < k, its age at the decision is the
    # decision instant minus state j's sent_ns. A tick is t0 + kT and a state is sent after its
    # tick, so min(sent - kT) bounds t0 from above: the decision instant is never taken too
    # early, the age never too small. (A command answering k itself is applied on arrival,
    # within the budget <= the deadline.)
    T = a.period_s * 1e9
    ticked = [s for s in after if s["k"] >= 1]
    t0 = min(s["sent"] - s["k"] * T for s in ticked) if ticked else 0
    by_tau = {}
    for w in torques:
        by_tau.setdefault(w["tau"], []).append(w)
    applied_old, unmatched, checked = [], 0, 0
    by_k = {s["k"]: s for s in after}
    for s in after:
        nxt = by_k.get(s["k"] + 1)
        if nxt is None or nxt["late"] <= s["late"] or zero(nxt["tau"]):
            continue
        sent = [w for w in by_tau.get(nxt["tau"], []) if w["state_sent"] <= s["sent"]]
        if not sent:
            unmatched += 1
            continue
        w = max(sent, key=lambda x: x["state_sent"])
        checked += 1
        decision = max(s["sent"], t0 + s["k"] * T + budget)
        if w["state_sent"] < s["sent"] and decision - w["state_sent"] > D:
            applied_old.append((s["k"], w["k"], round(ms(decision - w["state_sent"]))))
    print(f"late steps with a non-zero torque: {checked} matched to the command applied, "
          f"{unmatched} not seen by the probe")
    expect(not applied_old and unmatched <= checked,
           f"no command older than the deadline is applied after {what} (step, command k "
           f"applied, its age ms: {applied_old[:5]})")
    return 1 if failed else 0


def cmd_rejoin(a):
    """After SIGCONT of a stopped controller the robot goes on from where it stopped: the
    planner's plan clock stopped while the plant braked (RobotState.braked_intervals), so the
    controller's tracking error |e_k| (EstimatorDiagnostics) over --after-s s from the first
    non-zero torque stays within --threshold-m, instead of the distance the plan ran on."""
    states, _, diags, _, signals = load(a.log)
    if len(signals) < 2:
        print("no SIGSTOP and SIGCONT")
        return 2
    stop, cont = signals[0]["t"], signals[1]["t"]
    T = a.period_s
    stopped = next((s for s in states if s["sent"] > stop), None)
    resumed = next((s for s in states if s["sent"] > cont and not zero(s["tau"])), None)
    if stopped is None or resumed is None:
        expect(False, "a RobotState after SIGSTOP and a non-zero torque after SIGCONT")
        return 1
    steps = round(a.after_s / T)
    before = [d["error"] for d in diags if stopped["k"] - steps <= d["k"] < stopped["k"]]
    after = [d["error"] for d in diags if resumed["k"] <= d["k"] < resumed["k"] + steps]
    if not before or len(after) < steps // 2:
        expect(False, f"diagnostics around the stop ({len(before)} before, {len(after)} after)")
        return 1
    print(f"stopped at k = {stopped['k']} for {ms(cont - stop) / 1e3:.2f} s, resumed at k = "
          f"{resumed['k']}; |e| max {max(before):.3f} over {a.after_s} s before the stop, "
          f"max {max(after):.3f} (mean {sum(after) / len(after):.3f}) over {a.after_s} s from "
          f"the resume")
    print(f"rejoin_error_max={max(after):.4f} before_error_max={max(before):.4f}")
    expect(max(after) <= a.threshold_m,
           f"the robot rejoined its plan where it stopped: |e| <= {a.threshold_m} over "
           f"{a.after_s} s from the resume (max {max(after):.3f})")
    return 1 if failed else 0


def window(states, a):
    t0 = states[0]["sent"]
    return [s for s in states if a.from_s * 1e9 <= s["sent"] - t0 <= a.to_s * 1e9]


def cmd_period(a):
    states = load(a.log)[0]
    w = window(states, a)
    if len(w) < 10:
        print(f"only {len(w)} samples in the window")
        return 2
    T = a.period_s * 1e9
    d = [b["sent"] - x["sent"] for x, b in zip(w, w[1:]) if b["k"] == x["k"] + 1]
    gaps = [b["k"] - x["k"] for x, b in zip(w, w[1:]) if b["k"] != x["k"] + 1]
    dev = sorted(abs(x - T) for x in d)
    mean = sum(d) / len(d)
    std = math.sqrt(sum((x - mean) ** 2 for x in d) / len(d))
    p95, p99 = (dev[min(len(dev) - 1, int(q * len(dev)))] for q in (0.95, 0.99))
    recv = [b["recv"] - x["recv"] for x, b in zip(w, w[1:]) if b["k"] == x["k"] + 1]
    rdev = sorted(abs(x - T) for x in recv)
    print(f"window {a.from_s}..{a.to_s} s: {len(w)} samples, steps {w[0]['k']}..{w[-1]['k']}, "
          f"missing {sum(g - 1 for g in gaps if g > 1)}; plant period mean {ms(mean):.2f} ms "
          f"std {ms(std):.2f} ms p95|dev| {ms(p95):.2f} ms p99|dev| {ms(p99):.2f} ms max|dev| {ms(dev[-1]):.2f} ms; "
          f"received max|dev| {ms(rdev[-1]):.2f} ms; stale +{w[-1]['stale'] - w[0]['stale']} "
          f"late +{w[-1]['late'] - w[0]['late']}")
    print(f"jitter_p95_ms={ms(p95):.2f} jitter_p99_ms={ms(p99):.2f} jitter_max_ms={ms(dev[-1]):.2f} "
          f"stale={w[-1]['stale'] - w[0]['stale']} late={w[-1]['late'] - w[0]['late']} "
          f"received_max_dev_ms={ms(rdev[-1]):.2f}")
    return 0


def cmd_progress(a):
    states = load(a.log)[0]
    t0 = states[0]["sent"]
    w = [s for s in states if s["sent"] - t0 >= a.after_s * 1e9]
    n = (w[-1]["k"] - w[0]["k"]) if w else 0
    expect(n >= a.min_steps, f"RobotState k kept increasing after {a.after_s} s: "
           f"{w[0]['k'] if w else '-'} -> {w[-1]['k'] if w else '-'} (+{n} >= {a.min_steps})")
    if a.min_fraction is not None and w:
        # Realtime: the steps the plant's clock made over the span, whatever its length.
        due = (w[-1]["sent"] - w[0]["sent"]) / 1e9 / a.period_s
        expect(n >= a.min_fraction * due, f"{n} steps of the {due:.0f} periods of that span "
               f"(>= {a.min_fraction:.0%})")
    if a.max_stale is not None and w:
        stale = w[-1]["stale"] - w[0]["stale"]
        expect(stale <= a.max_stale, f"stale intervals in that span: +{stale} <= {a.max_stale}")
    return 1 if failed else 0


def cmd_finite(a):
    states = load(a.log)[0]
    bad = [s["k"] for s in states if not all(math.isfinite(x) for x in s["tau"])]
    moving = sum(1 for s in states if not zero(s["tau"]))
    expect(not bad and moving > 20, f"all {len(states)} applied torques finite ({moving} "
           f"non-zero; non-finite at steps {bad[:5]})")
    return 1 if failed else 0


def marks(path):
    m = {}
    with open(path) as f:
        for line in f:
            p = line.split()
            if len(p) == 3 and p[0] == "mark":
                m[p[1]] = int(p[2])
    if "start" not in m or "end" not in m:
        print("no start/end mark in", path)
        sys.exit(2)
    return m["start"], m["end"]


def cmd_counters(a):
    """Drop counters of the controller (EstimatorDiagnostics) and the monitor (HealthStatus)
    across an injection [start, end] (marks of the injecting probe's log)."""
    states, _, diags, health, _ = load(a.log)
    start, end = marks(a.marks)
    settle = end + int(1.5e9)
    pre_d = [d for d in diags if d["recv"] < start]
    post_d = [d for d in diags if d["recv"] > settle]
    sys_h = [h for h in health if h["service"] == "system"]
    pre_h = [h for h in sys_h if h["recv"] < start]
    post_h = [h for h in sys_h if h["recv"] > settle]
    if not (pre_d and post_d and pre_h and post_h):
        expect(False, f"diagnostics and health before and after the injection "
               f"({len(pre_d)}, {len(post_d)}, {len(pre_h)}, {len(post_h)})")
        return 1
    cd = post_d[-1]["dropped"] - pre_d[-1]["dropped"]
    md = post_h[-1]["dropped"] - pre_h[-1]["dropped"]
    rj = post_d[-1]["rejected"] - pre_d[-1]["rejected"]
    during = [s for s in states if start <= s["sent"] <= settle]
    stale = during[-1]["stale"] - during[0]["stale"] if during else -1
    print(f"injection {ms(end - start):.0f} ms; controller dropped_samples "
          f"{pre_d[-1]['dropped']} -> {post_d[-1]['dropped']} (+{cd}); monitor dropped_samples "
          f"{pre_h[-1]['dropped']} -> {post_h[-1]['dropped']} (+{md}); controller "
          f"rejected_inputs (core) +{rj}; stale intervals during +{stale} over {len(during)} steps")
    print(f"controller_dropped={cd} monitor_dropped={md} core_rejected={rj} stale={stale}")
    expect(pre_d[-1]["dropped"] == 0 and pre_h[-1]["dropped"] == 0,
           "positive control: no drop counted before the injection")
    expect(cd >= a.min_controller, f"the controller counted >= {a.min_controller} drops: +{cd}")
    expect(md >= a.min_monitor, f"the monitor counted >= {a.min_monitor} drops: +{md}")
    expect(rj == 0, f"nothing refused reached the controller's core (rejected_inputs +{rj})")
    expect(0 <= stale <= a.max_stale,
           f"the loop kept its commands during the injection (stale +{stale} <= {a.max_stale})")
    return 1 if failed else 0


def cmd_diag(a):
    """EstimatorDiagnostics and HealthStatus in [from_ns, to_ns]: reference misses, tracking error,
    health per service."""
    _, _, diags, health, _ = load(a.log)
    w = [d for d in diags if a.from_ns <= d["recv"] <= a.to_ns and a.from_k <= d["k"] <= a.to_k]
    if len(w) < 2:
        print(f"only {len(w)} diagnostics in the window")
        return 1
    miss = w[-1]["missing"] - w[0]["missing"]
    err = [d["error"] for d in w]
    h = [x for x in health if a.from_ns <= x["recv"] <= a.to_ns]
    levels = {}
    for x in h:
        levels.setdefault(x["service"], set()).add(x["level"])
    print(f"window {ms(a.to_ns - a.from_ns):.0f} ms: {len(w)} diagnostics, steps {w[0]['k']}.."
          f"{w[-1]['k']}, missing_reference +{miss}, |e| mean {sum(err) / len(err):.4f} max "
          f"{max(err):.4f}; health {dict((k, sorted(v)) for k, v in sorted(levels.items()))}")
    print(f"missing={miss} error_mean={sum(err) / len(err):.5f} error_max={max(err):.5f} "
          f"health_samples={len(h)}")
    return 0


def cmd_converge(a):
    """The first instant after --from-ns from which |e_k| stays <= --threshold-m for --hold-s."""
    _, _, diags, _, _ = load(a.log)
    w = [d for d in diags if d["recv"] >= a.from_ns]
    hold = a.hold_s * 1e9
    for i, d in enumerate(w):
        rest = [x for x in w[i:] if x["recv"] <= d["recv"] + hold]
        if w[-1]["recv"] - d["recv"] < hold:
            break
        if all(x["error"] <= a.threshold_m for x in rest):
            print(f"converged_s={(d['recv'] - a.from_ns) / 1e9:.2f} (|e| <= {a.threshold_m:.4f} m "
                  f"for {a.hold_s} s from step {d['k']})")
            return 0
    print(f"not converged: |e| of the last diagnostics {w[-1]['error'] if w else '-'} m")
    return 1


def cmd_rematch(a):
    """The first diagnostics after --from-ns from which missing_reference stays flat for
    --hold-s: from there every step has its reference again (a planner re-matched)."""
    _, _, diags, _, _ = load(a.log)
    w = [d for d in diags if d["recv"] >= a.from_ns]
    hold = a.hold_s * 1e9
    for i, d in enumerate(w):
        if w[-1]["recv"] - d["recv"] < hold:
            break
        rest = [x for x in w[i:] if x["recv"] <= d["recv"] + hold]
        if all(x["missing"] == d["missing"] for x in rest):
            print(f"rematch_ns={d['recv']} rematch_s={(d['recv'] - a.from_ns) / 1e9:.2f} "
                  f"(missing_reference flat at {d['missing']} for {a.hold_s} s from step {d['k']})")
            return 0
    print(f"no re-match yet: missing_reference {w[-1]['missing'] if w else '-'} and growing")
    return 1


def main():
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="cmd", required=True)
    for name in ("safe_stop", "health", "resume", "period", "progress", "finite", "counters", "diag",
                 "converge", "rematch", "rejoin"):
        p = sub.add_parser(name)
        p.add_argument("log")
        p.add_argument("--deadline-s", type=float, default=0.1)
        p.add_argument("--period-s", type=float, default=0.05)
        # liveliness of the control writers (deploy/profiles/localhost.xml)
        p.add_argument("--lease-s", type=float, default=1.0)
        p.add_argument("--announcement-s", type=float, default=0.25)
        p.add_argument("--answer-budget-s", type=float, default=None)
        p.add_argument("--from-s", type=float, default=0)
        p.add_argument("--to-s", type=float, default=1e9)
        p.add_argument("--after-s", type=float, default=0)
        p.add_argument("--min-steps", type=int, default=1)
        p.add_argument("--min-fraction", type=float, default=None)
        p.add_argument("--max-stale", type=int, default=None)
        p.add_argument("--marks", default="")
        p.add_argument("--from-ns", type=int, default=0)
        p.add_argument("--from-k", type=int, default=0)
        p.add_argument("--to-k", type=int, default=2**62)
        p.add_argument("--to-ns", type=int, default=2**63)
        p.add_argument("--min-controller", type=int, default=1)
        p.add_argument("--min-monitor", type=int, default=1)
        p.add_argument("--threshold-m", type=float, default=0.0)
        p.add_argument("--hold-s", type=float, default=1.0)
    a = ap.parse_args()
    return globals()["cmd_" + a.cmd](a)


if __name__ == "__main__":
    sys.exit(main())
