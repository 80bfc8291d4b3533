# Shared by the fault test scripts (sourced, not run). A script calls enter_private_netns "$@"
# first: it re-executes the script under tests/support/netns_run.sh (private network
# namespace, only loopback) and in a private mount namespace with its own tmpfs on /dev/shm,
# so every Fast DDS shared-memory file of the test is the test's own (counted for leftovers,
# gone with the namespace) and no other test's file is touched.
# Environment (set by tests/fault/CMakeLists.txt): NADC_BIN_DIR, NADC_SOURCE_DIR. A failing
# test (or NADC_FAULT_KEEP=1) keeps its logs in /tmp/nadc_fault_logs.SCRIPT.PID.
set -euo pipefail

: "${NADC_BIN_DIR:?NADC_BIN_DIR must name the bin directory of the build}"
: "${NADC_SOURCE_DIR:?NADC_SOURCE_DIR must name the source tree}"
probe="$NADC_BIN_DIR/fault_probe"
analyse="$NADC_SOURCE_DIR/tests/fault/analyse.py"
netns_run="$NADC_SOURCE_DIR/tests/support/netns_run.sh"
profile="$NADC_SOURCE_DIR/deploy/profiles/localhost.xml"
# Every child is bounded by this [s] (the ctest TIMEOUT bounds the whole script).
child_timeout_s=${NADC_FAULT_CHILD_TIMEOUT_S:-150}

failures=0
checks=0
children=()
declare -A pid=() wrapper=()
work=""

enter_private_netns() {
  if [ -z "${NADC_FAULT_IN_NETNS:-}" ]; then
    export NADC_FAULT_IN_NETNS=1
    exec "$netns_run" unshare -m bash -c \
      'mount -t tmpfs -o size=512m,mode=1777 nadc_fault_shm /dev/shm && exec bash "$@"' \
      fault_shm "$0" "$@"
  fi
  # Refuse to start a participant if anything but loopback exists here.
  local others
  others=$(ip -o link show | awk -F': ' '{print $2}' | sed 's/@.*//' | grep -v '^lo$' || true)
  if [ -n "$others" ]; then
    echo "FATAL: not in a private network namespace (interfaces: $others)" >&2
    exit 1
  fi
  mountpoint -q /dev/shm || { echo "FATAL: /dev/shm is not the test's own tmpfs" >&2; exit 1; }
}

cleanup() {
  local p
  for p in "${pid[@]}"; do kill -CONT "$p" 2>/dev/null || true; done  # a stopped service
  for p in "${children[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${children[@]}"; do wait "$p" 2>/dev/null || true; done
  if [ -n "$work" ]; then
    if [ "$failures" -ne 0 ] || [ -n "${NADC_FAULT_KEEP:-}" ]; then
      echo "logs kept in $work/logs"
      cp -r "$work/logs" "/tmp/nadc_fault_logs.$(basename "$0" .sh).$$" 2>/dev/null || true
    fi
    rm -rf "$work"
  fi
}

# setup_work: a private temp dir (removed on exit), a domain id from the PID.
setup_work() {
  work=$(mktemp -d /tmp/nadc_fault.XXXXXX)
  trap cleanup EXIT
  mkdir -p "$work/logs"
  domain=$((($$ % 200) + 20))
  echo "domain $domain, work $work"
}

# The common options of every service: realtime (or $fault_mode), the test's domain and profile.
# run_s: simulated run length (the plant then idles).
service_args() {
  echo "--profile ${fault_profile:-$profile} --domain $domain --mode ${fault_mode:-realtime}" \
    "--set timing.duration_s=${run_s:-60} --log-level info"
}

# start_service NAME EXECUTABLE ARGS...: in the background under `timeout`; logs in
# $work/logs/NAME.log; pid[NAME] is the service's own PID (the child of `timeout`).
start_service() {
  local name=$1 exe=$2
  shift 2
  # shellcheck disable=SC2046
  timeout --kill-after=5 "$child_timeout_s" "$NADC_BIN_DIR/$exe" $(service_args) "$@" \
    >"$work/logs/$name.log" 2>&1 &
  wrapper[$name]=$!
  children+=($!)
  # Until the wrapper's child is the service itself: before the background child has exec'd
  # `timeout`, its child is the $(service_args) subshell, which exits at once (a wrong PID:
  # the service would never get its SIGTERM and stop_service would wait forever).
  local i child="" cmd
  for i in $(seq 250); do
    child=$(cat "/proc/${wrapper[$name]}/task/${wrapper[$name]}/children" 2>/dev/null || true)
    child=${child%% *}
    cmd=""
    [ -n "$child" ] && cmd=$(tr '\0' '\n' <"/proc/$child/cmdline" 2>/dev/null | head -1 || true)
    [ "$cmd" = "$NADC_BIN_DIR/$exe" ] && break
    child=""
    sleep 0.02
  done
  [ -n "$child" ] || { echo "FATAL: $name did not start" >&2; exit 1; }
  pid[$name]=$child
}

# start_services: controller, planner, monitor; start_plant [ARGS...] after start_watch: the
# plant waits for the controller's torque writer and 4 RobotState readers (controller,
# planner, monitor, watch), so the watch sees every step from k = 0.
start_services() {
  start_service controller nadc-controller
  start_service planner nadc-planner --robot-id 1 --wait-readers 2
  start_service monitor nadc-monitor --http off --publish-period 0.2
}
start_plant() { start_service plant nadc-plant --robot-id 1 --wait-readers 4 "$@"; }

# start_watch DURATION_S [WATCH-ARGS...]: the observer probe; its log is $work/logs/watch.log.
start_watch() {
  local d=$1
  shift
  timeout --kill-after=5 "$child_timeout_s" "$probe" --profile "${fault_profile:-$profile}" \
    --domain "$domain" watch --duration-s "$d" "$@" >"$work/logs/watch.log" 2>"$work/logs/watch.err" &
  watch_pid=$!
  children+=($!)
}

# run_probe NAME ARGS...: a probe in the foreground (log $work/logs/NAME.log).
run_probe() {
  local name=$1
  shift
  timeout --kill-after=5 60 "$probe" --profile "${fault_profile:-$profile}" --domain "$domain" \
    "$@" >"$work/logs/$name.log" 2>&1
}

# wait_states N SECONDS: until the watch log holds N RobotState lines.
wait_states() {
  local deadline=$((SECONDS + $2))
  while [ "$SECONDS" -lt "$deadline" ]; do
    [ "$(grep -c '^S ' "$work/logs/watch.log" 2>/dev/null || true)" -ge "$1" ] && return 0
    sleep 0.1
  done
  echo "FATAL: fewer than $1 RobotState samples within $2 s" >&2
  tail -5 "$work/logs/"*.log >&2
  exit 1
}

last_k() { awk '$1 == "S" { k = $3 } END { print k + 0 }' "$work/logs/watch.log"; }

rss_kb() { awk '/^VmRSS:/ { print $2 }' "/proc/$1/status"; }

alive() { kill -0 "$1" 2>/dev/null; }

# check DESCRIPTION COMMAND...: one assertion; the command's output is the evidence.
check() {
  local what=$1 out code=0
  shift
  out=$("$@" 2>&1) || code=$?
  checks=$((checks + 1))
  if [ "$code" -eq 0 ]; then
    echo "PASS  $what"
  else
    echo "FAIL  $what"
    failures=$((failures + 1))
  fi
  [ -z "$out" ] || echo "$out" | sed 's/^/      /'
}

# stop_service NAME: SIGTERM, wait; sets stopped="NAME exit=CODE seconds=S" (not in a
# subshell: only this shell can wait for its children).
stopped=""
stop_service() {
  local name=$1 code=0 t0 t1
  t0=$(date +%s%N)
  kill -TERM "${pid[$name]}" 2>/dev/null || true
  wait "${wrapper[$name]}" || code=$?
  t1=$(date +%s%N)
  stopped="$name exit=$code seconds=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", (b - a) / 1e9 }')"
}

# log_has NAME PATTERN: the line of the service log proving an observation.
log_has() { grep -E -m1 "$2" "$work/logs/$1.log"; }

finish() {
  echo "$checks checks, $failures failed"
  [ "$failures" -eq 0 ]
}

# mono_ns: now on the steady clock of the probes and of the plant's sent_ns.
mono_ns() { python3 -c 'import time; print(time.monotonic_ns())'; }

# field NAME TEXT: the value of NAME=VALUE in TEXT.
field() { sed -n "s/.*\\b$1=\\([-0-9.e]*\\).*/\\1/p" <<<"$2"; }
