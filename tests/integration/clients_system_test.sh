#!/usr/bin/env bash
# dds test: the `nadc` client commands against a running system (plant, controller, planner,
# monitor in realtime mode): topics, echo, hz, record (+ trace), inject, plan, health (with its
# condition, STALE when the monitor stops), plot, and their errors (unknown topic, no such
# robot, bad number).
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
N="timeout 60 $NADC_BIN_DIR/nadc"
service_mode=realtime run_s=120
start_service monitor nadc-monitor --http off
start_service controller nadc-controller
start_service planner nadc-planner --robot-id 1
start_service plant nadc-plant --robot-id 1

echo "== echo (positive control: the system runs)"
$N echo RobotState --count 3 --json --timeout 20 --domain $domain >"$work/echo.jsonl" \
  2>"$work/logs/echo.log" || fail "echo RobotState"
[ "$(wc -l <"$work/echo.jsonl")" -eq 3 ] || fail "echo printed $(wc -l <"$work/echo.jsonl") lines"
grep -c '"robot_id":1' "$work/echo.jsonl" | grep -qx 3 || fail "echo: $(cat "$work/echo.jsonl")"
$N echo EstimatorDiagnostics --robot 1 --count 1 --timeout 10 --domain $domain \
  >"$work/echo_diag.txt" 2>>"$work/logs/echo.log" || fail "echo EstimatorDiagnostics"
grep -q '^nis: ' "$work/echo_diag.txt" || fail "human echo: $(cat "$work/echo_diag.txt")"
if $N echo Bogus --domain $domain 2>"$work/err.txt"; then fail "echo Bogus succeeded"; fi
grep -q "unknown topic 'Bogus'" "$work/err.txt" || fail "echo Bogus: $(cat "$work/err.txt")"
if $N echo RobotState --robot 9 --timeout 2 --domain $domain >/dev/null 2>"$work/err.txt"; then
  fail "echo of a missing robot succeeded"
fi
grep -q "from robot 9" "$work/err.txt" || fail "echo robot 9: $(cat "$work/err.txt")"

echo "== topics"
$N topics --wait 2 --domain $domain >"$work/topics.txt" 2>"$work/logs/topics.log" || fail "topics"
cat "$work/topics.txt"
grep -q '^nadc/RobotState  \[nadc::msg::RobotState\]' "$work/topics.txt" || fail "topics: RobotState"
grep -q 'publisher: nadc-plant' "$work/topics.txt" || fail "topics: plant not named"
grep -q 'publisher: nadc-controller' "$work/topics.txt" || fail "topics: controller not named"

echo "== hz"
$N hz RobotState --window 2 --windows 2 --timeout 10 --domain $domain >"$work/hz.txt" \
  2>"$work/logs/hz.log" || fail "hz"
cat "$work/hz.txt"
rate=$(awk '/robot 1:/ { r = $4 } END { print r }' "$work/hz.txt")
awk -v r="$rate" 'BEGIN { exit !(r > 15 && r < 25) }' || fail "RobotState at $rate Hz, expected 20"

echo "== record"
$N record --out "$work/rec" --duration 4 --domain $domain >"$work/record.txt" \
  2>"$work/logs/record.log" || fail "record"
cat "$work/record.txt"
for t in RobotState Reference WheelTorque EstimatorDiagnostics HealthStatus; do
  [ -f "$work/rec/$t.csv" ] || fail "record: no $t.csv"
  [ "$(wc -l <"$work/rec/$t.csv")" -gt 10 ] || fail "record: $t.csv has $(wc -l <"$work/rec/$t.csv") lines"
done
head -1 "$work/rec/RobotState.csv" | grep -q '^robot_id,k,t_s,pose_0,pose_1,pose_2' \
  || fail "RobotState.csv header: $(head -1 "$work/rec/RobotState.csv")"
head -1 "$work/rec/trace_robot1.csv" | grep -q '^k,t,x,y,phi,nu_r,nu_l,tau_r,tau_l,x_r,y_r,phi_r,err_norm' \
  || fail "trace header: $(head -1 "$work/rec/trace_robot1.csv")"
[ "$(wc -l <"$work/rec/trace_robot1.csv")" -gt 40 ] || fail "trace has few rows"

echo "== plot"
$N plot "$work/rec" >"$work/plot.txt" 2>"$work/logs/plot.log" || fail "plot: $(cat "$work/logs/plot.log")"
[ -s "$work/rec/fig4_robot1.png" ] && [ -s "$work/rec/estimator_robot1.png" ] || fail "plot: no PNG"
if $N plot "$work/nothing" 2>"$work/err.txt"; then fail "plot of a missing dir succeeded"; fi

echo "== inject"
$N inject payload --mass 15 --offset 0.4 --robot 1 --domain $domain >"$work/inject.txt" \
  2>"$work/logs/inject.log" || fail "inject: $(cat "$work/logs/inject.log")"
cat "$work/inject.txt"
grep -q 'robot 1 queued it' "$work/inject.txt" || fail "inject not confirmed"
grep -q 'disturbance' "$work/logs/plant.log" || fail "plant did not log the disturbance"
if $N inject friction --wheel left --factor 3 --robot 7 --wait 2 --domain $domain \
    2>"$work/err.txt"; then fail "inject to robot 7 succeeded"; fi
grep -q 'no such robot 7' "$work/err.txt" || fail "inject robot 7: $(cat "$work/err.txt")"
if $N inject payload --mass heavy --domain $domain 2>"$work/err.txt"; then
  fail "inject --mass heavy succeeded"
fi
grep -qi 'mass' "$work/err.txt" || fail "bad number message: $(cat "$work/err.txt")"

echo "== plan"
$N plan circle --radius 2 --speed 0.8 --robot 1 --domain $domain >"$work/plan.txt" \
  2>"$work/logs/plan.log" || fail "plan circle: $(cat "$work/logs/plan.log")"
cat "$work/plan.txt"
grep -q 'robot 1 follows plan 1' "$work/plan.txt" || fail "plan not followed"
$N plan waypoints --points "0,0;2,0;2,2" --speed 0.5 --robot 1 --domain $domain \
  >"$work/plan2.txt" 2>>"$work/logs/plan.log" || fail "plan waypoints: $(cat "$work/logs/plan.log")"
grep -q 'robot 1 follows plan 2' "$work/plan2.txt" || fail "waypoint plan not followed"
$N echo Reference --count 1 --json --domain $domain --timeout 5 2>/dev/null \
  | grep -q '"plan_id":2' || fail "Reference does not carry plan 2"
if $N plan waypoints --points "0,0;1,x" --domain $domain 2>"$work/err.txt"; then
  fail "bad waypoint accepted"
fi
grep -q "bad number 'x'" "$work/err.txt" || fail "bad waypoint message: $(cat "$work/err.txt")"

echo "== health"
$N health --once --wait 10 --domain $domain >"$work/health.txt" 2>"$work/logs/health.log" \
  || fail "health: $(cat "$work/logs/health.log")"
cat "$work/health.txt"
grep -Eq '^1 +(OK|DEGRADED|FAULT)' "$work/health.txt" || fail "health table"
# The condition column is the level in ROS diagnostics' words while the monitor speaks
grep -Eq '^1 +(OK +OK|DEGRADED +WARN|FAULT +ERROR) ' "$work/health.txt" \
  || fail "health: condition is not the level's: $(cat "$work/health.txt")"
# …and STALE once no HealthStatus of the robot came for --stale-after: the monitor (which
# publishes every robot every second) is SIGSTOPped under a live view. Positive control: the
# live view shows no STALE while the monitor runs.
timeout 60 "$NADC_BIN_DIR/nadc" health --interval 0.25 --stale-after 3 --domain $domain \
  >"$work/health_live.txt" 2>"$work/logs/health_live.log" &
live_pid=$!
sleep 4
grep -Eq '^1 +[A-Z]+ +STALE ' "$work/health_live.txt" \
  && fail "health: STALE while the monitor runs: $(grep -E '^1 ' "$work/health_live.txt" | sort | uniq -c)"
kill -STOP "${pid[monitor]}"
sleep 5  # 3 s without a HealthStatus, and margin
kill -CONT "${pid[monitor]}"
kill -INT "$live_pid"
wait "$live_pid" || true
grep -Eq '^1 +[A-Z]+ +STALE ' "$work/health_live.txt" \
  || fail "health: no STALE with the monitor stopped: $(tail -n 4 "$work/health_live.txt")"
echo "health: STALE with the monitor stopped ($(grep -Ec '^1 +[A-Z]+ +STALE ' "$work/health_live.txt") tables)"

echo "== --help has an example for every command"
for c in topics echo hz record health plot inject plan; do
  "$NADC_BIN_DIR/nadc" $c --help | grep -q 'Example' || fail "nadc $c --help has no example"
done
finish
