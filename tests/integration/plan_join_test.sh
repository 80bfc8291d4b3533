#!/usr/bin/env bash
# dds test: plans that do not jump (issue 9, defect 3). The whole system (`nadc up`, realtime,
# 2 robots, adaptive, no scheduled disturbance) gets the README's plan examples over DDS:
#   t ≈ 8 s:  `nadc plan circle --radius 2 --speed 0.8` (robot 1), `nadc plan line --robot 2`
#   t ≈ 24 s: `nadc plan waypoints --points "0,0;2,0;2,2;0,2" --speed 0.5` (robot 1)
# and a plan the planner would refuse (radius 0), which the client must refuse at once.
# Asserted, from the run's traces and the planners' logs:
#   - tracking error after each switch ≤ the pre-plan level + what the join's acceleration
#     limit allows: the join keeps |a_r| ≤ a_max, so the reference's acceleration changes by
#     at most 2 a_max; the loop follows a change with the Kanayama x-gain's time constant 1/k1
#     plus the one-step command delay and the one-step reference lookahead (2 T), so the
#     position lags by at most ½ (2 a_max) (1/k1 + 2T)² = 0.036 m (a_max 0.5 m/s², k1 6 /s,
#     T 0.05 s);
#   - no torque saturates after a switch (|τ| < torque_limit: a join needs ≤ a few N·m);
#   - robot 2 stays in its own area: x > spacing_x/2 = 5 m (nearer its origin than robot 1's)
#     for its whole run.
# Positive controls: before the plans the robots track (pre-plan error < 0.05 m), the plans
# are accepted, and after their joins the references lie on the new paths (circle of radius
# 2 about robot 1's origin, line y = 0 of robot 2, the waypoints' box).
# On the old planner (the new path from its start at once) the circle's error reached 5.1 m,
# and robot 2's line started at (0, 0).
# shellcheck source=../support/lib.sh
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work

run_s=45
a_max=0.5    # [m/s²] the client's default --accel: the join's limit
k1=6.0       # [1/s] controller.k1_per_s (default scenario)
T=0.05       # [s] timing.T_s
limit=50     # [N·m] torque_limit_Nm
spacing=10   # [m] fleet.spacing_x_m
up_dir="$work/up"
SET=(--set disturbance.payload_enabled=false --set disturbance.fault_enabled=false)

# shellcheck disable=SC2046 # word splitting of $(weighted) is meant
timeout --kill-after=5 "$child_timeout_s" $(weighted) "$NADC_BIN_DIR/nadc" up --mode realtime \
  --robots 2 --controller adaptive --duration "$run_s" "${SET[@]}" --domain "$domain" \
  --profile "$profile" --out "$up_dir" >"$work/logs/up.log" 2>&1 &
up_pid=$!
children+=("$up_pid")

# sim_time_at_least ROBOT T: `nadc up`'s live progress shows robot ROBOT at t ≥ T [s].
sim_time_at_least() {
  awk -v r="$1" -v t="$2" '$3 == r && $5 + 0 >= t { found = 1 } END { exit !found }' \
    <(sed -n 's/^ *\[[a-z]*\] robot \([0-9]*\) *t = *\([0-9.]*\) s.*/x x \1 x \2/p' \
      "$work/logs/up.log")
}
plan() {  # LOG ARGS...: `nadc plan ARGS` on the test's domain
  local log=$1
  shift
  timeout --kill-after=5 30 "$NADC_BIN_DIR/nadc" plan "$@" --domain "$domain" \
    --profile "$profile" --wait 15 >"$work/logs/$log.log" 2>&1
}

# A plan the planner would refuse is refused by the client at once, with the reason (before
# any DDS traffic: well within 2 s, against the 10 s --wait of the old refusal by timeout).
refuse_start=$(date +%s%N)
refused=0
"$NADC_BIN_DIR/nadc" plan circle --radius 0 --domain "$domain" --wait 10 \
  2>"$work/logs/refused.log" || refused=1
refuse_ms=$((($(date +%s%N) - refuse_start) / 1000000))
check "plan circle --radius 0 refused by the client in $refuse_ms ms, with the reason" \
  bash -c "[ $refused = 1 ] && [ $refuse_ms -lt 2000 ] && grep 'radius 0 m' '$work/logs/refused.log'"

wait_until 60 sim_time_at_least 1 8 || fail "the system did not reach t = 8 s: $(tail -5 "$work/logs/up.log")"
plan circle circle --radius 2 --speed 0.8 --robot 1 &
circle_pid=$!
check "plan line --robot 2 followed" plan line line --robot 2
if wait "$circle_pid"; then pass "plan circle followed"; else failed "plan circle followed"; fi
sed 's/^/      /' "$work/logs/circle.log"
wait_until 60 sim_time_at_least 1 24 || fail "the system did not reach t = 24 s"
check "plan waypoints followed" plan waypoints waypoints --points "0,0;2,0;2,2;0,2" --speed 0.5 --robot 1
if wait "$up_pid"; then pass "nadc up completed"; else
  failed "nadc up completed"
  tail -20 "$work/logs/up.log"
fi

check "the traces, the bounds and the areas" python3 - "$up_dir" "$a_max" "$k1" "$T" "$limit" "$spacing" <<'PY'
import csv, math, re, sys
up, a_max, k1, T, limit, spacing = sys.argv[1], *map(float, sys.argv[2:])
allowed = 0.5 * (2 * a_max) * (1 / k1 + 2 * T) ** 2
def trace(robot):
    return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(open(f"{up}/robot_{robot}/trace_adaptive.csv"))]
def switches(robot):  # [(plan id, switch time, join duration)]
    log = re.sub(r"\x1b\[[0-9;]*m", "", open(f"{up}/logs/nadc-planner.log").read())
    # (an old planner, which logs no join, reads as a join of 0 s: the test then judges it too)
    return [(int(a), float(b), float(c or 0)) for a, b, c in
            re.findall(rf"robot {robot}: plan (\d+) accepted, from reference \d+ \(t = ([0-9.]+) s\)(?:, joined in ([0-9.]+) s)?", log)]
ok = True
def expect(cond, what):
    global ok
    print(("ok   " if cond else "FAIL ") + what)
    ok &= bool(cond)
for robot, want in ((1, 2), (2, 1)):
    rows, sw = trace(robot), switches(robot)
    expect(len(sw) == want, f"robot {robot}: {want} plan(s) accepted: {sw}")
    if not sw:
        continue
    t1 = sw[0][1]
    pre = [r["err_norm"] for r in rows if t1 - 3 <= r["t"] < t1]
    e_pre = max(pre) if pre else math.inf
    expect(t1 >= 5 and e_pre < 0.05, f"robot {robot}: tracks before the plan (t = {t1} s, max error {e_pre:.4f} m in the 3 s before)")
    after = [r for r in rows if r["t"] >= t1]
    e_after = max(r["err_norm"] for r in after)
    expect(e_after <= e_pre + allowed, f"robot {robot}: max error after the switch {e_after:.4f} m <= {e_pre:.4f} + {allowed:.4f} m")
    tau = max(max(abs(r["tau_r"]), abs(r["tau_l"])) for r in after)
    expect(tau < limit, f"robot {robot}: max |tau| after the switch {tau:.2f} < {limit} N.m")
    if robot == 1:
        t2 = sw[1][1] if len(sw) > 1 else math.inf
        on = [r for r in rows if t1 + sw[0][2] + T <= r["t"] < t2]
        dev = max((abs(math.hypot(r["x_r"], r["y_r"]) - 2.0) for r in on), default=math.inf)
        expect(dev < 1e-6, f"robot 1: after the circle's join the reference is on the circle (|r - 2| <= {dev:.2e} m)")
        if len(sw) > 1:
            on = [r for r in rows if r["t"] >= t2 + sw[1][2] + T]
            box = all(-0.3 <= r["x_r"] <= 2.3 and -0.3 <= r["y_r"] <= 2.3 for r in on)
            expect(on and box, f"robot 1: after the waypoints' join the reference stays by the waypoints ({len(on)} rows)")
    else:
        on = [r for r in rows if r["t"] >= t1 + sw[0][2] + T]
        dev = max((abs(r["y_r"]) for r in on), default=math.inf)
        expect(dev < 1e-6, f"robot 2: after the line's join the reference is on y = 0 (|y| <= {dev:.2e} m)")
        x_min = min(r["x"] for r in rows)
        expect(x_min > spacing / 2, f"robot 2 stays in its own area: min x {x_min:.3f} m > {spacing / 2} m")
sys.exit(0 if ok else 1)
PY
finish
