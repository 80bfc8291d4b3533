#!/bin/sh
# dds test: the `nadc` client commands against a running system (plant, controller, planner,
# monitor in realtime mode): topics, echo, hz, record (+ trace), inject, plan, health, plot,
# and their errors (unknown topic, no such robot, bad number).
# Usage (inside tests/support/netns_run.sh): clients_system_test.sh BIN_DIR
set -eu
BIN=$1
DOMAIN=$(( $$ % 150 + 60 ))
WORK=$(mktemp -d /tmp/nadc_clients_test.XXXXXX)
PIDS=""
cleanup() {
  for p in $PIDS; do kill "$p" 2>/dev/null || true; done
  for p in $PIDS; do wait "$p" 2>/dev/null || true; done
  rm -rf "$WORK"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*" >&2
  for f in "$WORK"/*.log; do echo "== $f" >&2; tail -n 20 "$f" >&2; done
  exit 1
}
N="timeout 60 $BIN/nadc"
SCEN="--domain $DOMAIN --mode realtime --set timing.duration_s=120 --log-level info"
timeout 150 "$BIN/nadc-monitor" $SCEN --http off >"$WORK/monitor.log" 2>&1 &
PIDS="$PIDS $!"
timeout 150 "$BIN/nadc-controller" $SCEN >"$WORK/controller.log" 2>&1 &
PIDS="$PIDS $!"
timeout 150 "$BIN/nadc-planner" $SCEN --robot-id 1 >"$WORK/planner.log" 2>&1 &
PIDS="$PIDS $!"
timeout 150 "$BIN/nadc-plant" $SCEN --robot-id 1 >"$WORK/plant.log" 2>&1 &
PIDS="$PIDS $!"

echo "== echo (positive control: the system runs)"
$N echo RobotState --count 3 --json --timeout 20 --domain $DOMAIN >"$WORK/echo.jsonl" \
  2>"$WORK/echo.log" || fail "echo RobotState"
[ "$(wc -l <"$WORK/echo.jsonl")" -eq 3 ] || fail "echo printed $(wc -l <"$WORK/echo.jsonl") lines"
grep -c '"robot_id":1' "$WORK/echo.jsonl" | grep -qx 3 || fail "echo: $(cat "$WORK/echo.jsonl")"
$N echo EstimatorDiagnostics --robot 1 --count 1 --timeout 10 --domain $DOMAIN \
  >"$WORK/echo_diag.txt" 2>>"$WORK/echo.log" || fail "echo EstimatorDiagnostics"
grep -q '^nis: ' "$WORK/echo_diag.txt" || fail "human echo: $(cat "$WORK/echo_diag.txt")"
if $N echo Bogus --domain $DOMAIN 2>"$WORK/err.txt"; then fail "echo Bogus succeeded"; fi
grep -q "unknown topic 'Bogus'" "$WORK/err.txt" || fail "echo Bogus: $(cat "$WORK/err.txt")"
if $N echo RobotState --robot 9 --timeout 2 --domain $DOMAIN >/dev/null 2>"$WORK/err.txt"; then
  fail "echo of a missing robot succeeded"
fi
grep -q "from robot 9" "$WORK/err.txt" || fail "echo robot 9: $(cat "$WORK/err.txt")"

echo "== topics"
$N topics --wait 2 --domain $DOMAIN >"$WORK/topics.txt" 2>"$WORK/topics.log" || fail "topics"
cat "$WORK/topics.txt"
grep -q '^nadc/RobotState  \[nadc::msg::RobotState\]' "$WORK/topics.txt" || fail "topics: RobotState"
grep -q 'publisher: nadc-plant' "$WORK/topics.txt" || fail "topics: plant not named"
grep -q 'publisher: nadc-controller' "$WORK/topics.txt" || fail "topics: controller not named"

echo "== hz"
$N hz RobotState --window 2 --windows 2 --timeout 10 --domain $DOMAIN >"$WORK/hz.txt" \
  2>"$WORK/hz.log" || fail "hz"
cat "$WORK/hz.txt"
rate=$(awk '/robot 1:/ { r = $4 } END { print r }' "$WORK/hz.txt")
awk -v r="$rate" 'BEGIN { exit !(r > 15 && r < 25) }' || fail "RobotState at $rate Hz, expected 20"

echo "== record"
$N record --out "$WORK/rec" --duration 4 --domain $DOMAIN >"$WORK/record.txt" \
  2>"$WORK/record.log" || fail "record"
cat "$WORK/record.txt"
for t in RobotState Reference WheelTorque EstimatorDiagnostics HealthStatus; do
  [ -f "$WORK/rec/$t.csv" ] || fail "record: no $t.csv"
  [ "$(wc -l <"$WORK/rec/$t.csv")" -gt 10 ] || fail "record: $t.csv has $(wc -l <"$WORK/rec/$t.csv") lines"
done
head -1 "$WORK/rec/RobotState.csv" | grep -q '^robot_id,k,t_s,pose_0,pose_1,pose_2' \
  || fail "RobotState.csv header: $(head -1 "$WORK/rec/RobotState.csv")"
head -1 "$WORK/rec/trace_robot1.csv" | grep -q '^k,t,x,y,phi,nu_r,nu_l,tau_r,tau_l,x_r,y_r,phi_r,err_norm' \
  || fail "trace header: $(head -1 "$WORK/rec/trace_robot1.csv")"
[ "$(wc -l <"$WORK/rec/trace_robot1.csv")" -gt 40 ] || fail "trace has few rows"

echo "== plot"
$N plot "$WORK/rec" >"$WORK/plot.txt" 2>"$WORK/plot.log" || fail "plot: $(cat "$WORK/plot.log")"
[ -s "$WORK/rec/fig4_robot1.png" ] && [ -s "$WORK/rec/estimator_robot1.png" ] || fail "plot: no PNG"
if $N plot "$WORK/nothing" 2>"$WORK/err.txt"; then fail "plot of a missing dir succeeded"; fi

echo "== inject"
$N inject payload --mass 15 --offset 0.4 --robot 1 --domain $DOMAIN >"$WORK/inject.txt" \
  2>"$WORK/inject.log" || fail "inject: $(cat "$WORK/inject.log")"
cat "$WORK/inject.txt"
grep -q 'robot 1 queued it' "$WORK/inject.txt" || fail "inject not confirmed"
grep -q 'disturbance' "$WORK/plant.log" || fail "plant did not log the disturbance"
if $N inject friction --wheel left --factor 3 --robot 7 --wait 2 --domain $DOMAIN \
    2>"$WORK/err.txt"; then fail "inject to robot 7 succeeded"; fi
grep -q 'no such robot 7' "$WORK/err.txt" || fail "inject robot 7: $(cat "$WORK/err.txt")"
if $N inject payload --mass heavy --domain $DOMAIN 2>"$WORK/err.txt"; then
  fail "inject --mass heavy succeeded"
fi
grep -qi 'mass' "$WORK/err.txt" || fail "bad number message: $(cat "$WORK/err.txt")"

echo "== plan"
$N plan circle --radius 2 --speed 0.8 --robot 1 --domain $DOMAIN >"$WORK/plan.txt" \
  2>"$WORK/plan.log" || fail "plan circle: $(cat "$WORK/plan.log")"
cat "$WORK/plan.txt"
grep -q 'robot 1 follows plan 1' "$WORK/plan.txt" || fail "plan not followed"
$N plan waypoints --points "0,0;2,0;2,2" --speed 0.5 --robot 1 --domain $DOMAIN \
  >"$WORK/plan2.txt" 2>>"$WORK/plan.log" || fail "plan waypoints: $(cat "$WORK/plan.log")"
grep -q 'robot 1 follows plan 2' "$WORK/plan2.txt" || fail "waypoint plan not followed"
$N echo Reference --count 1 --json --domain $DOMAIN --timeout 5 2>/dev/null \
  | grep -q '"plan_id":2' || fail "Reference does not carry plan 2"
if $N plan waypoints --points "0,0;1,x" --domain $DOMAIN 2>"$WORK/err.txt"; then
  fail "bad waypoint accepted"
fi
grep -q "bad number 'x'" "$WORK/err.txt" || fail "bad waypoint message: $(cat "$WORK/err.txt")"

echo "== health"
$N health --once --wait 10 --domain $DOMAIN >"$WORK/health.txt" 2>"$WORK/health.log" \
  || fail "health: $(cat "$WORK/health.log")"
cat "$WORK/health.txt"
grep -Eq '^1 +(OK|DEGRADED|FAULT)' "$WORK/health.txt" || fail "health table"

echo "== --help has an example for every command"
for c in topics echo hz record health plot inject plan; do
  "$BIN/nadc" $c --help | grep -q 'Example' || fail "nadc $c --help has no example"
done
echo "PASS"
