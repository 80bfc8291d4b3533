# shellcheck shell=bash disable=SC2034 # (variables for the test scripts)
# The one harness of every script test (tests/fault, tests/security, tests/integration,
# tests/compose). Sourced, not run, by bash. A test script:
#
#   source "$NADC_SOURCE_DIR/tests/support/lib.sh"   # or a path relative to the script
#   enter_private_netns "$@"     # first: re-executes the script in its own namespaces
#   setup_work                   # work folder, logs, one DDS domain, cleanup traps
#   start_services; start_watch 30; start_plant; wait_states 100 60
#   check "what is asserted" COMMAND...; stop_and_check plant; finish
#
# What it gives every test:
#   - namespaces: a private network namespace with only loopback (no DDS packet can leave the
#     machine) and a private mount namespace with its own tmpfs on /dev/shm (Fast DDS's
#     shared-memory files of the test are its own; tests/support/netns_run.sh);
#   - a work folder with logs/, kept in /tmp/nadc_test_logs.NAME.PID when the test fails (or
#     NADC_TEST_KEEP=1), removed otherwise;
#   - a DDS domain id that no concurrent test holds: an flock on a file of a lock folder, held
#     by the test's shell (and its children) until it exits (allocate_domain);
#   - services and probes started in the background under `timeout`, stopped with a bounded
#     wait, and CPU weight for them (service_nice: the realtime loop, T = 50 ms, keeps its
#     period when other processes load the machine);
#   - check/finish that print PASS/FAIL lines with their evidence and, at the end, every
#     failed check again;
#   - cleanup on every exit path (EXIT, INT, TERM): children ended, Fast DDS shm files removed,
#     the domain released.
#
# Environment: NADC_BIN_DIR (the build's bin folder) and NADC_SOURCE_DIR (the source tree),
# set by the tests' CMakeLists.txt. Optional: NADC_TEST_KEEP=1 (keep the logs),
# NADC_TEST_LOCK_DIR (domain locks, default /tmp/nadc-test-domains), NADC_TEST_CHILD_TIMEOUT_S
# (bound of every child, default 200), NADC_TEST_STOP_TIMEOUT_S (bound of a stop, default 15),
# NADC_TEST_SERVICE_NICE (niceness of services and probes, default -10; 0: none).
set -euo pipefail

: "${NADC_BIN_DIR:?NADC_BIN_DIR must name the bin directory of the build}"
: "${NADC_SOURCE_DIR:?NADC_SOURCE_DIR must name the source tree}"
test_name=$(basename "$0" .sh)
# The one probe program (tests/support/probe/): watch, raw, rogue, flood, match, send.
probe="$NADC_BIN_DIR/nadc-test-probe"
netns_run="$NADC_SOURCE_DIR/tests/support/netns_run.sh"
profile="$NADC_SOURCE_DIR/deploy/profiles/localhost.xml"
localhost_profile=$profile
analyse="$NADC_SOURCE_DIR/tests/fault/analyse.py"
make_pki="$NADC_SOURCE_DIR/deploy/security/make_pki.sh"
# Every child is bounded by this [s] (the ctest TIMEOUT bounds the whole script).
child_timeout_s=${NADC_TEST_CHILD_TIMEOUT_S:-200}
# A stopped service must exit within this [s] of its SIGTERM, else it is SIGKILLed (exit 137).
stop_timeout_s=${NADC_TEST_STOP_TIMEOUT_S:-15}
# How long a security probe waits before a missing match counts as a refusal [s]:
# authentication and matching on loopback take well under a second; the positive controls
# bound it from above.
negative_wait_s=${NADC_SECURITY_WAIT_S:-6}
# Niceness of the services and probes. The tests measure a realtime loop (the plant samples
# every T = 50 ms, a command is stale after 100 ms): with 2 busy processes on 2 cores a
# service at nice 0 gets about a third of a core and waits up to a scheduler period (several
# ms per runnable task) for it; at nice -10 its CFS weight is 9548 against 1024, so it runs
# when it is runnable. Each service also gets its own autogroup at that nice value
# (/proc/PID/autogroup): with sched_autogroup the load of another session is weighed as one
# group, whatever the nice values inside it. Needs root (else left at 0).
service_nice=${NADC_TEST_SERVICE_NICE:--10}
[ "$(id -u)" -eq 0 ] || service_nice=0

# The system's python3 (Debian's; the scripts need its standard library only): a python3 first
# in PATH may be a version manager's shim that takes seconds to start on a loaded machine.
if [ -x /usr/bin/python3 ]; then python3() { /usr/bin/python3 "$@"; }; fi

failures=0
checks=0
failed_checks=()
children=()
declare -A pid=() wrapper=() probe_pid=()
work=""
domain=""
domain_fds=()
stopped=""
kept_dir="" # what a failed test keeps (default: $work/logs)
# Hooks: functions a part of the harness (lib_compose.sh) or a script adds. on_exit: run first
# by cleanup with the exit status; on_fail: run by fail before it exits.
on_exit=()
on_fail=()

# enter_private_netns "$@": continue this script (with its arguments) inside
# tests/support/netns_run.sh: a private network namespace with only loopback up, and a private
# mount namespace with its own tmpfs on /dev/shm. Inside, it refuses to go on if any link but
# loopback exists or /dev/shm is not the test's own mount. Call it before anything that
# starts a DDS participant; install what the test needs (ensure_packages) before it.
enter_private_netns() {
  if [ -z "${NADC_TEST_IN_NETNS:-}" ]; then
    export NADC_TEST_IN_NETNS=1
    exec "$netns_run" bash "$0" "$@"
  fi
  local others
  others=$(ip -o link show | awk -F': ' '{print $2}' | sed 's/@.*//' | grep -v '^lo$' || true)
  if [ -n "$others" ]; then
    echo "FATAL: not in a private network namespace (interfaces: $others)" >&2
    exit 1
  fi
  mountpoint -q /dev/shm || { echo "FATAL: /dev/shm is not the test's own tmpfs" >&2; exit 1; }
}

# ensure_packages PACKAGE...: installs the Debian packages that are missing (apt-get needs the
# host network: call it before enter_private_netns; inside, it only checks).
ensure_packages() {
  local missing=() p
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  if [ -n "${NADC_TEST_IN_NETNS:-}" ]; then
    echo "FATAL: missing packages ${missing[*]} (install them before enter_private_netns)" >&2
    exit 1
  fi
  echo "installing ${missing[*]} (missing)"
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get -o DPkg::Lock::Timeout=300 update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get -o DPkg::Lock::Timeout=300 install -y -qq \
    --no-install-recommends "${missing[@]}" >/dev/null
}

# allocate_domain VAR: sets VAR to a DDS domain id (20..229) that no other test holds: the
# first id whose lock file in NADC_TEST_LOCK_DIR this shell can flock. The lock is held on an
# open descriptor until the test's shell and every child that inherited it exit, so a domain
# is never handed out twice while anything of a test may still use it (a PID modulo can be).
# Each call takes one more domain. (Every test also has its own network namespace: the locks
# make the ids unique on the host too, for tests that share a namespace or a capture.)
allocate_domain() {
  local var=$1 dir=${NADC_TEST_LOCK_DIR:-/tmp/nadc-test-domains} d fd start
  mkdir -p "$dir"
  chmod 1777 "$dir" 2>/dev/null || true
  start=$((20 + ($$ % 210)))  # where to start looking: spreads concurrent tests
  for i in $(seq 0 209); do
    d=$((20 + (start - 20 + i) % 210))
    exec {fd}>>"$dir/domain_$d.lock"
    if flock -n "$fd"; then
      domain_fds+=("$fd")
      printf -v "$var" '%s' "$d"
      return 0
    fi
    exec {fd}>&-
  done
  echo "FATAL: every DDS domain 20..229 is held by another test ($dir)" >&2
  exit 1
}

# setup_work: a private work folder ($work, logs in $work/logs), the test's DDS domain
# ($domain, allocate_domain), cleanup traps on EXIT, INT and TERM.
setup_work() {
  work=$(mktemp -d "/tmp/nadc_test.$test_name.XXXXXX")
  trap cleanup EXIT
  trap 'echo "$test_name: interrupted" >&2; exit 130' INT
  trap 'echo "$test_name: terminated" >&2; exit 143' TERM
  mkdir -p "$work/logs"
  # The script's own polls, timestamps (a kill at a step, mono_ns) and tools (openssl,
  # analyses) get the services' weight.
  if [ "$service_nice" -ne 0 ]; then renice -n "$service_nice" -p $$ >/dev/null 2>&1 || true; fi
  allocate_domain domain
  mono_ns >/dev/null # measures the clock offset once, in this shell
  echo "$test_name: domain $domain, work $work"
}

# cleanup: (the EXIT trap) ends every child still running (a SIGSTOPped one is continued
# first), waits for them (bounded: each runs under `timeout --kill-after`), removes the Fast
# DDS shared-memory files of the test's private /dev/shm, keeps the logs of a failed test,
# removes the work folder. The domain locks go with the shell.
cleanup() {
  local status=$? p h
  trap - EXIT INT TERM
  set +e
  for h in "${on_exit[@]}"; do "$h" "$status"; done
  for p in "${pid[@]}"; do kill -CONT "$p" 2>/dev/null; done
  for p in "${children[@]}"; do kill -TERM "$p" 2>/dev/null; done
  for p in "${children[@]}"; do wait "$p" 2>/dev/null; done
  if [ -n "${NADC_TEST_IN_NETNS:-}" ] && mountpoint -q /dev/shm; then
    find /dev/shm -maxdepth 1 \( -name 'fastrtps_*' -o -name 'sem.fastrtps_*' \) -delete 2>/dev/null
  fi
  if [ -n "$work" ] && [ -d "$work" ]; then
    if [ "$failures" -ne 0 ] || [ "$status" -ne 0 ] || [ -n "${NADC_TEST_KEEP:-}" ]; then
      local kept="/tmp/nadc_test_logs.$test_name.$$"
      cp -r "${kept_dir:-$work/logs}" "$kept" 2>/dev/null && echo "$test_name: logs kept in $kept"
    fi
    rm -rf --one-file-system "$work"
  fi
  exit "$status"
}

# weighted: the command prefix that gives a child its CPU weight (service_nice): `nice` and,
# through nadc_autogroup_exec, an autogroup of its own at that niceness.
weighted() {
  if [ "$service_nice" -eq 0 ]; then return 0; fi
  echo "nice -n $service_nice setsid $NADC_SOURCE_DIR/tests/support/autogroup_exec.sh $service_nice"
}

# service_args: the common options of every service: the profile (service_profile, else
# fault_profile, else deploy/profiles/localhost.xml), the test's domain, the timing mode
# (service_mode, else fault_mode, else realtime), the run length run_s [s] (default 60; the
# plant then idles) and log level info. A script may set these variables for all services, or
# for one call: `service_profile=P start_service ...`.
service_args() {
  echo "--profile ${service_profile:-${fault_profile:-$profile}} --domain $domain" \
    "--mode ${service_mode:-${fault_mode:-realtime}} --set timing.duration_s=${run_s:-60}" \
    "--log-level info"
}

# start_service NAME EXECUTABLE ARGS...: the service $NADC_BIN_DIR/EXECUTABLE with
# $(service_args) and ARGS in the background, under `timeout` (child_timeout_s) and with its
# CPU weight; log in $work/logs/NAME.log; pid[NAME] is the service's own PID (for signals),
# wrapper[NAME] the PID of its `timeout` (for wait).
start_service() {
  local name=$1 exe=$2
  shift 2
  # shellcheck disable=SC2046 # word splitting of the option lists is meant
  timeout --kill-after=5 "$child_timeout_s" $(weighted) "$NADC_BIN_DIR/$exe" $(service_args) "$@" \
    >"$work/logs/$name.log" 2>&1 &
  wrapper[$name]=$!
  children+=($!)
  pid[$name]=$(exec_pid "${wrapper[$name]}" "$NADC_BIN_DIR/$exe") \
    || { echo "FATAL: $name ($exe) did not start" >&2; tail -5 "$work/logs/$name.log" >&2; exit 1; }
}

# exec_pid WRAPPER EXE: the PID of the process below WRAPPER (a `timeout`, through nice/setsid,
# which exec) once it runs EXE. Before the background child has exec'd `timeout` its child is a
# $(...) subshell that exits at once: a PID taken then would be wrong (the service would never
# get its signals and a stop would wait forever). Waits up to 5 s.
exec_pid() {
  local w=$1 exe=$2 i child arg0 arg1
  for ((i = 0; i < 250; i++)); do
    child="" arg0="" arg1=""
    read -r child _ 2>/dev/null <"/proc/$w/task/$w/children" || true
    if [ -n "$child" ]; then
      # (bash builtins only: a poll loop that forks is slow on a loaded machine)
      { IFS= read -r -d '' arg0 && IFS= read -r -d '' arg1; } 2>/dev/null <"/proc/$child/cmdline" || true
      # arg1: an interpreted EXECUTABLE (a script) runs as "INTERPRETER EXECUTABLE ..."
      if [ "$arg0" = "$exe" ] || [ "$arg1" = "$exe" ]; then
        echo "$child"
        return 0
      fi
    fi
    nap 0.02
  done
  return 1
}

# now_us: the wall clock [us] (no fork).
now_us() { echo "${EPOCHREALTIME/[.,]/}"; }

# nap SECONDS: sleep without a fork (a read that times out on a pipe nobody writes).
nap() {
  [ -n "${nap_fd:-}" ] || exec {nap_fd}<> <(:)
  read -r -t "$1" -u "$nap_fd" _ || true
}

# start_services: controller, planner, monitor of robot 1 (fault tests); start_plant [ARGS...]
# after start_watch: the plant waits for the controller's torque writer and 4 RobotState
# readers (controller, planner, monitor, watch), so the watch sees every step from k = 0.
start_services() {
  start_service controller nadc-controller
  start_service planner nadc-planner --robot-id 1 --wait-readers 2
  start_service monitor nadc-monitor --http off --publish-period 0.2
}
start_plant() { start_service plant nadc-plant --robot-id 1 --wait-readers 4 "$@"; }

# probe_cmd ARGS...: the probe with the test's profile (service_profile, fault_profile or the
# default) and domain, under `timeout` and with the services' CPU weight.
# Sets probe_argv; a background start must run "${probe_argv[@]}" itself: `probe_cmd … &` would
# fork a subshell whose PID ($!) is not the probe's, and a SIGTERM to it ends the subshell only,
# leaving the probe running (with its Fast DDS shared-memory files).
set_probe_argv() {
  # shellcheck disable=SC2207 # weighted prints a word list
  probe_argv=(timeout --kill-after=5 "$child_timeout_s" $(weighted) "$probe"
    --profile "${service_profile:-${fault_profile:-$profile}}" --domain "$domain")
}
probe_cmd() {
  set_probe_argv
  "${probe_argv[@]}" "$@"
}

# start_watch DURATION_S [WATCH-ARGS...]: the observer (nadc-test-probe watch) in the
# background; its lines in $work/logs/watch.log (tests/support/probe/watch.cpp), $watch_pid.
start_watch() {
  local d=$1
  shift
  set_probe_argv
  "${probe_argv[@]}" watch --duration-s "$d" "$@" >"$work/logs/watch.log" 2>"$work/logs/watch.err" &
  watch_pid=$!  # the timeout wrapper itself: it passes a SIGTERM on to the probe
  children+=($!)
}

# run_probe NAME ARGS...: the probe in the foreground (log $work/logs/NAME.log); its exit code.
run_probe() {
  local name=$1
  shift
  probe_cmd "$@" >"$work/logs/$name.log" 2>&1
}

# start_probe NAME ARGS...: the probe in the background (log $work/logs/NAME.log); with
# finish_probe NAME EXPECTED DESCRIPTION a check of its exit code.
start_probe() {
  local name=$1
  shift
  set_probe_argv
  "${probe_argv[@]}" "$@" >"$work/logs/$name.log" 2>&1 &
  probe_pid[$name]=$!
  children+=($!)
}
finish_probe() {
  local code=0
  wait "${probe_pid[$1]}" || code=$?
  verdict "$2" "$code" "$3" "$work/logs/$1.log"
}

# expect_probe NAME EXPECTED DESCRIPTION ARGS...: the probe in the foreground, and a check
# that it exits EXPECTED (the `match` exit codes name observations: tests/support/probe/).
expect_probe() {
  local name=$1 expected=$2 what=$3 code=0
  shift 3
  run_probe "$name" "$@" || code=$?
  verdict "$expected" "$code" "$what" "$work/logs/$name.log"
}

# verdict EXPECTED-CODE ACTUAL-CODE DESCRIPTION LOG: one check of a probe's exit code; shows
# the probe's report line ("nadc-test-probe: key=value ...") as the evidence.
verdict() {
  local line
  line=$(grep '^nadc-test-probe:' "$4" | tail -1 || true)
  if [ "$2" -eq "$1" ]; then
    pass "$3"
  else
    failed "$3: expected exit $1, got $2"
    sed 's/^/      | /' "$4" | tail -20
  fi
  echo "      ${line:-no report line (exit $2)}"
}

# probe_field NAME FIELD: a count from the report line of probe NAME (e.g. unauthorized).
probe_field() { sed -n "s/^nadc-test-probe:.* $2=\([0-9]*\) .*/\1/p" "$work/logs/$1.log" | tail -1; }

# wait_until SECONDS COMMAND...: true as soon as COMMAND succeeds (polled every 50 ms), false
# after SECONDS. Bounds are upper bounds: a wait ends at the event, not at the bound.
wait_until() {
  local end
  end=$(($(now_us) + $1 * 1000000))
  shift
  while :; do
    "$@" >/dev/null 2>&1 && return 0
    [ "$(now_us)" -lt "$end" ] || return 1
    nap 0.05
  done
}

# count_states: the RobotState lines of the watch log so far.
count_states() { grep -c '^S ' "$work/logs/watch.log" 2>/dev/null || true; }
has_states() { [ "$(count_states)" -ge "$1" ]; }

# wait_states N SECONDS: until the watch log holds N RobotState lines; fatal after SECONDS.
wait_states() {
  wait_until "$2" has_states "$1" && return 0
  echo "FATAL: fewer than $1 RobotState samples within $2 s ($(count_states))" >&2
  tail -5 "$work/logs/"*.log >&2
  exit 1
}

# wait_for_log NAME PATTERN SECONDS: true once the extended regex PATTERN is in NAME's log.
wait_for_log() { wait_until "$3" grep -q -E "$2" "$work/logs/$1.log"; }

# last_k: the newest k of the watch log; rss_kb PID: resident memory [kB].
last_k() { awk '$1 == "S" { k = $3 } END { print k + 0 }' "$work/logs/watch.log"; }
rss_kb() { awk '/^VmRSS:/ { print $2 }' "/proc/$1/status"; }

# alive PID: the process exists and is not a zombie.
alive() {
  local stat
  read -r stat 2>/dev/null <"/proc/$1/stat" || return 1
  stat=${stat##*) } # the state follows the command name in parentheses
  [ -n "$stat" ] && [ "${stat:0:1}" != Z ]
}

# pass DESCRIPTION / failed DESCRIPTION: count one check (failed ones are listed by finish).
pass() {
  checks=$((checks + 1))
  echo "PASS  $1"
}
failed() {
  checks=$((checks + 1))
  failures=$((failures + 1))
  failed_checks+=("$1")
  echo "FAIL  $1"
}

# check DESCRIPTION COMMAND...: one assertion: COMMAND succeeds. Its output (the evidence) is
# shown indented, on success too.
check() {
  local what=$1 out code=0
  shift
  out=$("$@" 2>&1) || code=$?
  if [ "$code" -eq 0 ]; then pass "$what"; else failed "$what (exit $code)"; fi
  [ -z "$out" ] || echo "$out" | sed 's/^/      /'
}
# fails COMMAND...: true when COMMAND fails (check "..." fails CMD).
fails() { ! "$@"; }

# check_log NAME PATTERN DESCRIPTION: a line of a log (service or probe; colour codes removed)
# proves an observation; on failure the log's end is shown.
check_log() {
  local plain
  plain=$(sed 's/\x1b\[[0-9;]*m//g' "$work/logs/$1.log" 2>/dev/null || true)
  if grep -q -E "$2" <<<"$plain"; then
    pass "$3"
    echo "      $(grep -E -m1 "$2" <<<"$plain" | cut -c1-220)"
  else
    failed "$3: /$2/ not in $1.log"
    sed 's/^/      | /' "$work/logs/$1.log" 2>/dev/null | tail -15
  fi
}

# log_has NAME PATTERN: prints the first line of NAME's log matching PATTERN (false if none).
log_has() { grep -E -m1 "$2" "$work/logs/$1.log"; }

# stop_service NAME: SIGTERM to the service, a wait bounded by stop_timeout_s (then SIGKILL);
# sets stopped="NAME exit=CODE seconds=S" (exit=137 killed: it did not stop in time). Not in a
# subshell: only this shell can wait for its children.
stop_service() {
  local name=$1 code=0 t0 t1 end
  t0=$(date +%s%N)
  kill -CONT "${pid[$name]}" 2>/dev/null || true
  kill -TERM "${pid[$name]}" 2>/dev/null || true
  end=$((${EPOCHREALTIME/[.,]/} + stop_timeout_s * 1000000))
  while alive "${wrapper[$name]}" && [ "${EPOCHREALTIME/[.,]/}" -lt "$end" ]; do nap 0.02; done
  if alive "${wrapper[$name]}"; then
    echo "$name did not stop within $stop_timeout_s s of SIGTERM: SIGKILL" >&2
    kill -KILL "${pid[$name]}" 2>/dev/null || true
  fi
  wait "${wrapper[$name]}" || code=$?
  t1=$(date +%s%N)
  stopped="$name exit=$code seconds=$(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.3f", (b - a) / 1e9 }')"
}

# stop_and_check NAME [MAX_S]: stop_service and a check that it exited 0 (within MAX_S [s]).
stop_and_check() {
  local name=$1 max=${2:-} secs
  stop_service "$name"
  secs=${stopped##*seconds=}
  if [[ $stopped == *" exit=0 "* ]] && { [ -z "$max" ] || awk -v s="$secs" -v m="$max" 'BEGIN { exit !(s <= m) }'; }; then
    pass "$name stops on SIGTERM${max:+ within $max s} with exit 0: $stopped"
  else
    failed "$name stops on SIGTERM${max:+ within $max s} with exit 0: $stopped"
    sed 's/^/      | /' "$work/logs/$name.log" | tail -15
  fi
}

# finish: the summary line, every failed check again; the script's exit status (last command).
finish() {
  echo "$test_name: $checks checks, $failures failed"
  local f
  for f in "${failed_checks[@]}"; do echo "  failed: $f"; done
  [ "$failures" -eq 0 ]
}

# same_traces SIM_DIR UP_DIR ROWS: for both controllers, the trace of `nadc up` has ROWS lines
# (the positive control: a real trace, not two empty files) and equals `nadc sim`'s, byte for
# byte; fatal otherwise.
same_traces() {
  local c rows
  for c in adaptive nonadaptive; do
    rows=$(wc -l < "$2/trace_$c.csv")
    [ "$rows" -eq "$3" ] || fail "$c: nadc up trace has $rows lines, expected $3"
    cmp "$1/trace_$c.csv" "$2/trace_$c.csv" || {
      diff "$1/trace_$c.csv" "$2/trace_$c.csv" | head -5
      fail "$c: DDS lockstep trace differs from nadc sim"; }
    ok "$c trace identical to nadc sim ($rows lines)"
  done
}

# fail MESSAGE: a fatal failure (the rest of the test cannot run): counted, shown with the end
# of every log of the test, exit 1.
fail() {
  failed "$*"
  local f h
  for h in "${on_fail[@]}"; do "$h"; done
  for f in "$work"/logs/*.log; do
    [ -f "$f" ] || continue
    echo "== $f (end)" >&2
    tail -n 20 "$f" >&2
  done
  finish || true
  exit 1
}
# ok MESSAGE: a passed step of a script that asserts with `... || fail`.
ok() { pass "$*"; }

# mono_ns: now on the steady clock of the probes and of the plant's sent_ns [ns], without a
# fork: the wall clock (EPOCHREALTIME, us) minus the offset between the two clocks, measured
# once by setup_work (a python3 start per call took 0.3 s and more on a loaded machine, and
# the instant it reports is the end of that start-up).
mono_offset_ns=""
mono_ns() {
  [ -n "$mono_offset_ns" ] ||
    mono_offset_ns=$(python3 -c 'import time; print(time.time_ns() - time.monotonic_ns())')
  echo $((${EPOCHREALTIME/[.,]/}000 - mono_offset_ns))
}

# field NAME TEXT: the value of NAME=VALUE in TEXT.
field() { sed -n "s/.*\\b$1=\\([-0-9.e]*\\).*/\\1/p" <<<"$2"; }

# column FILE NAME: a column of a CSV file (a trace), by name, one value a line.
column() {
  python3 - "$1" "$2" <<'PY'
import csv, sys
with open(sys.argv[1]) as f:
    for row in csv.DictReader(f):
        print(row[sys.argv[2]])
PY
}

# compose_init NAME BUDGET_S: a compose test (tests/compose): loads the compose part of the
# harness (tests/support/lib_compose.sh: steps and budget, private dockerd, offline images,
# client containers, `down`) and sets up the run (work folder, domain, exit hooks).
compose_init() {
  # shellcheck source=tests/support/lib_compose.sh
  source "$NADC_SOURCE_DIR/tests/support/lib_compose.sh"
  compose_setup "$@"
}

# --- DDS-Security ----------------------------------------------------------------------------
# setup_pki: the genuine PKI of deploy/security/make_pki.sh in $work/pki ($pki).
setup_pki() {
  pki="$work/pki"
  "$make_pki" --out "$pki" >"$work/logs/make_pki.log"
  echo "PKI in $pki"
}
# profile_of ROLE: the secure profile of ROLE (plant, controller, planner, monitor, client).
profile_of() { echo "$pki/profiles/secure-$1.xml"; }

# derive_profile SRC DEST SED-EXPR...: a copy of a profile with paths rewritten; fatal when
# nothing changed (the expression no longer matches the profile).
derive_profile() {
  local src=$1 dest=$2 e
  shift 2
  local args=()
  for e in "$@"; do args+=(-e "$e"); done
  sed "${args[@]}" "$src" >"$dest"
  cmp -s "$src" "$dest" && { echo "derive_profile: nothing rewritten in $dest" >&2; exit 1; }
  return 0
}
