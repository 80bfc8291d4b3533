#!/usr/bin/env bash
# Issue 9, defects 4, 5 and 8, against the real services (realtime, robot 1):
#   - a second nadc-monitor on the HTTP port of the first exits non-zero naming the port, and
#     the first keeps answering every request (before: both bound it, SO_REUSEPORT);
#   - a healthy realtime run is not DEGRADED by deadline misses before its first command
#     (positive control: a 0.6 s SIGSTOP of the plant after the loop closed is a miss);
#   - `nadc hz` does not count the durable history it gets at connect;
#   - `nadc health` shows "stopped" and no nan / k -1 for a stopped controller (positive
#     control: a running one shows its k);
#   - `nadc up --controller both` says that it runs the system twice, its "x real time" is
#     per robot, and a 2 s run prints only the window it has ([0,2]), no ratio.
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
nadc="$NADC_BIN_DIR/nadc"
allocate_domain other_domain
run_s=120  # the plant's run: longer than the test

# --- one HTTP port, one monitor ---------------------------------------------------------------
start_service controller nadc-controller
start_service planner nadc-planner --robot-id 1 --wait-readers 2
# publish period 30 s: after start-up, HealthStatus is written only on a change (for hz below)
start_service monitor nadc-monitor --http 127.0.0.1:0 --publish-period 30
wait_for_log monitor 'HTTP on 127\.0\.0\.1:[0-9]+' 30 || fail "monitor: no HTTP port in its log"
port=$(sed -n 's/.*HTTP on 127\.0\.0\.1:\([0-9]*\).*/\1/p' "$work/logs/monitor.log" | head -1)
code=0
timeout --kill-after=5 30 "$NADC_BIN_DIR/nadc-monitor" --profile "$profile" --domain "$other_domain" \
  --mode realtime --http "127.0.0.1:$port" >"$work/logs/monitor2.log" 2>&1 || code=$?
check "a second monitor on 127.0.0.1:$port exits 1 (got $code; 124: it ran, sharing the port)" \
  test "$code" -eq 1
check_log monitor2 "port $port is in use" "its message names the port"
answered=0
for _ in $(seq 10); do
  c=$(curl -s -o /dev/null -w '%{http_code}' --max-time 5 "http://127.0.0.1:$port/healthz" || true)
  case $c in 200 | 503) answered=$((answered + 1)) ;; esac
done
check "positive control: the first monitor answers 10 of 10 /healthz ($answered)" test "$answered" -eq 10

# --- no deadline miss before the loop closed ----------------------------------------------------
start_watch 110
start_plant
wait_states 60 60  # 3 s of loop at T = 50 ms
check "a healthy realtime start has no deadline miss (monitor log)" \
  fails grep -E 'deadline_missed' "$work/logs/monitor.log"
check "…and /healthz is 200 once running" \
  test "$(curl -s -o /dev/null -w '%{http_code}' --max-time 5 "http://127.0.0.1:$port/healthz")" = 200

# --- nadc hz: live samples only -----------------------------------------------------------------
changes_before=$(grep -c 'robot 1:' "$work/logs/monitor.log" || true)
timeout 30 "$nadc" hz HealthStatus --domain "$domain" --window 2 --windows 1 \
  >"$work/logs/hz.log" 2>&1 || true
changes_after=$(grep -c 'robot 1:' "$work/logs/monitor.log" || true)
history=$(sed -n 's/^HealthStatus: \([0-9]*\) sample(s) of the writers. history.*/\1/p' "$work/logs/hz.log")
check "hz receives the monitor's durable history (${history:-none}) and says it is not counted" \
  test "${history:-0}" -ge 1
if [ "$changes_before" = "$changes_after" ]; then
  # no HealthStatus was written during the window: nothing live to count
  check_log hz 'no sample yet' "hz counts no sample when the monitor wrote none in its window"
else
  echo "      (the monitor logged a change during the window: live samples possible, not checked)"
fi

# --- nadc health: a running controller, then a stopped one ---------------------------------------
timeout 30 "$nadc" health --once --domain "$domain" >"$work/logs/health_running.log" 2>&1 || true
check "positive control: a running controller's row has its k" \
  grep -E '^1 +[A-Z]+ +[A-Z]+ +[0-9]+ ' "$work/logs/health_running.log"

# positive control of the deadline rule: a miss after the loop closed is one
kill -STOP "${pid[plant]}"
sleep 0.6
kill -CONT "${pid[plant]}"
wait_for_log monitor 'deadline_missed' 10
check_log monitor 'deadline_missed' "positive control: a 0.6 s stop of the plant is a deadline miss"

stop_service controller
wait_for_log monitor 'controller\.(service_gone|not_alive)' 20 || true
timeout 30 "$nadc" health --once --domain "$domain" >"$work/logs/health_stopped.log" 2>&1 || true
check "a stopped controller's row says stopped" grep -E '^1 +[A-Z]+ +[A-Z]+ +stopped ' "$work/logs/health_stopped.log"
check "…and shows no nan and no k -1" fails grep -E -i 'nan| -1 ' "$work/logs/health_stopped.log"
sed 's/^/      | /' "$work/logs/health_stopped.log" | head -6

# --- nadc up --controller both, 2 robots, 2 s ---------------------------------------------------
code=0
timeout --kill-after=5 120 "$nadc" up --mode lockstep --controller both --robots 2 --duration 2 \
  --domain "$other_domain" --profile "$profile" >"$work/logs/up.log" 2>&1 || code=$?
check "nadc up --controller both --robots 2 --duration 2 exits 0 ($code)" test "$code" -eq 0
check_log up 'run 2 of 2: starting the whole system .*nonadaptive.*previous system was stopped' \
  "it says that the second controller gets a new system"
check "x real time is per robot: ratio x wall = 2 s, not 4 s" python3 - "$work/logs/up.log" <<'PY'
import re, sys
runs = re.findall(r"ran 2 s x 2 robot\(s\) .* in ([0-9.e+-]+) s wall \(([0-9.e+-]+)x real time\)",
                  open(sys.argv[1]).read())
assert len(runs) == 2, runs
for wall, ratio in runs:
    print(f"wall {wall} s, {ratio}x real time: product {float(wall) * float(ratio):.3f} s")
    assert abs(float(wall) * float(ratio) - 2.0) < 0.01 * 2.0 + 1e-3
PY
check "a 2 s run reports only [0,2] (no [40,…] window, no ratio)" python3 - "$work/logs/up.log" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
rows = re.findall(r"^  (\[[0-9.]+,[0-9.]+[\])]) ", text, re.M)
print("windows:", rows)
assert rows and set(rows) == {"[0,2]"}, rows
assert "RMS =" not in text, "a ratio was printed"
PY
finish
