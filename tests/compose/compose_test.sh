#!/usr/bin/env bash
# The docker compose deployment, built and run for real (ctest label "compose").
#
# From nothing: installs docker.io, docker-compose and debootstrap if missing; prepares (or
# reuses a cached) Debian 12 base image; starts a private dockerd in a network namespace that
# holds only loopback (scripts/compose_env.sh), with all its state in a temporary folder;
# builds the images offline from the binaries of BIN_DIR; `up`; then checks, with a client
# container on the compose network (`nadc echo … --json`, `nadc inject …`) and the monitor's
# published /healthz:
#   - /healthz says OK, /metrics carries the per-robot series; HealthStatus says OK
#   - EstimatorDiagnostics flow: finite innovations, mean diag(P) decreasing
#   - the paper's disturbance (15 kg at 0.4 m, right wheel friction ×10, at t = 20 s)
#     degrades health, and health recovers once the estimator has adapted
#   - with the controller container stopped the plant applies zero torque (stale intervals
#     count up) and health reports the fault
# then `down`, stops dockerd by its PID and removes its state. Cleans up on every exit path;
# a failure names the step that broke. Needs root. If docker cannot run here, it fails.
#
# Usage: tests/compose/compose_test.sh BIN_DIR
# Environment (optional):
#   NADC_COMPOSE_CACHE   base image cache folder (default /var/cache/nadc-compose, else
#                        /tmp/nadc-compose-cache)
#   NADC_DEBIAN_MIRROR   debootstrap mirror (default http://deb.debian.org/debian)
#   NADC_COMPOSE_KEEP=1  keep the work folder (logs, samples) after a failure
set -euo pipefail

if [ $# -ne 1 ]; then
  echo "usage: $0 BIN_DIR" >&2
  exit 2
fi
repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
bin_dir=$(cd "$1" && pwd)
compose_file=$repo/deploy/docker-compose.yml
packages_file=$repo/deploy/docker/runtime-packages.txt
check=$repo/tests/compose/check_samples.py
env_helper=$repo/scripts/compose_env.sh
mirror=${NADC_DEBIAN_MIRROR:-http://deb.debian.org/debian}
budget_s=840  # the whole run, below the ctest TIMEOUT, so that this script cleans up itself

work=$(mktemp -d /tmp/nadc-compose.XXXXXX)
engine=$work/engine
echo $$ >"$work/owner.pid"
domain=$(($$ % 200 + 1))
export COMPOSE_PROJECT_NAME=nadctest
export NADC_DOCKER_CONTEXT=$work/context NADC_DOMAIN=$domain NADC_TAG=test
export NADC_HTTP_PUBLISH=127.0.0.1:9464
export DOCKER_HOST=unix://$engine/docker.sock
# The services' containers weigh like 8 ordinary processes on the CPU: the realtime loop
# (T = 50 ms) holds its period while other jobs (builds, tests) load this shared machine.
export NADC_ENGINE_CPU_SHARES=${NADC_ENGINE_CPU_SHARES:-8192}
export COMPOSE_DOCKER_CLI_BUILD=0 DOCKER_BUILDKIT=0  # the classic builder: no registry lookups
health_url=http://127.0.0.1:9464
profile_in_container=/etc/nadc/profiles/compose.xml
dds_options="--profile $profile_in_container --domain $domain"

# --- steps, timing, failure -----------------------------------------------------------------
t_start=$(date +%s.%N)
step_name=""
step_t0=""
timings=()

elapsed() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}'; }

step() {
  step_end
  step_name=$1
  step_t0=$(date +%s.%N)
  echo "== compose test: $step_name"
  local total
  total=$(elapsed "$t_start")
  if awk -v t="$total" -v b="$budget_s" 'BEGIN {exit !(t > b)}'; then
    fail "the run took longer than its budget of $budget_s s"
  fi
}

step_end() {
  [ -n "$step_name" ] || return 0
  local s
  s=$(elapsed "$step_t0")
  timings+=("$(printf '%-34s %6s s' "$step_name" "$s")")
  echo "-- $step_name: $s s"
  step_name=""
}

engine_up=false
fail() {
  echo "compose test FAILED at step '${step_name:-setup}': $*" >&2
  if $engine_up; then
    echo "---- container states ----" >&2
    compose ps >&2 2>&1 || true
    echo "---- last container logs ----" >&2
    timeout 20 docker-compose -f "$compose_file" logs --no-color --tail=25 >&2 2>&1 || true
  fi
  exit 1
}

# Runs the compose CLI (the Debian client, v1) against the private engine.
compose() { timeout 120 docker-compose -f "$compose_file" "$@"; }
# The nadc command in a one-off client container on the compose network.
nadc_client() {
  local seconds=$1
  shift
  # shellcheck disable=SC2086 # two options and their values
  timeout "$seconds" docker-compose -f "$compose_file" run --rm -T cli "$@" $dds_options
}
# HealthStatus of SECONDS seconds from a client container into FILE. The topic is durable: a
# late joiner first gets the kept history, then the live states (published at least every
# second), so the newest sample of each service in the window is its current state.
health_window() {
  local seconds=$1 out=$2
  timeout $((seconds + 60)) docker-compose -f "$compose_file" run --rm -T --entrypoint /bin/sh \
    cli -c "timeout -s INT $seconds nadc echo HealthStatus --json $dds_options; test \$? -eq 124" \
    >"$out" 2>"$work/health.err" \
    || { tail -20 "$work/health.err" >&2; fail "nadc echo HealthStatus failed"; }
}
# A command inside the private namespace (where the published ports are).
in_netns() { nsenter --net="$engine/netns" "$@"; }

# GET a path of the monitor: prints the HTTP status code; the body goes to FILE.
http_get() {
  local path=$1 out=$2
  in_netns curl -s -m 3 -o "$out" -w '%{http_code}' "$health_url$path" || echo 000
}

# Polls /healthz until its status code is CODE (and, if given, the body matches REGEX).
wait_healthz() {
  local code=$1 seconds=$2 regex=${3:-} got t0
  t0=$(date +%s.%N)
  while :; do
    got=$(http_get /healthz "$work/healthz.json")
    if [ "$got" = "$code" ] && { [ -z "$regex" ] || grep -Eq "$regex" "$work/healthz.json"; }; then
      echo "/healthz $got after $(elapsed "$t0") s: $(head -c 400 "$work/healthz.json")"
      return 0
    fi
    if awk -v t="$(elapsed "$t0")" -v s="$seconds" 'BEGIN {exit !(t > s)}'; then
      echo "/healthz still $got after $seconds s (wanted $code${regex:+ matching $regex}):" \
        "$(head -c 400 "$work/healthz.json" 2>/dev/null)" >&2
      return 1
    fi
    sleep 0.5
  done
}

cleanup() {
  local status=$?
  trap - EXIT INT TERM
  set +e
  step_end
  if [ -n "${diag_pid:-}" ]; then kill "$diag_pid" 2>/dev/null; fi
  if $engine_up; then
    echo "== compose test: cleanup (down, engine stop)"
    timeout 60 docker-compose -f "$compose_file" --profile tools --profile recorder \
      down -v -t 1 --remove-orphans >/dev/null 2>&1
  fi
  "$env_helper" stop "$engine" || echo "compose test: could not remove $engine" >&2
  if [ "$status" -ne 0 ] && [ "${NADC_COMPOSE_KEEP:-0}" = 1 ]; then
    echo "compose test: work folder kept: $work" >&2
  else
    rm -rf --one-file-system "$work"
  fi
  echo "== compose test timings"
  printf '  %s\n' "${timings[@]}"
  printf '  %-34s %6s s\n' total "$(elapsed "$t_start")"
  if [ "$status" -eq 0 ]; then echo "compose test PASSED"; else echo "compose test FAILED"; fi
  exit "$status"
}
trap cleanup EXIT
trap 'fail "interrupted"' INT TERM

# --- 1. tools ---------------------------------------------------------------------------------
step "install docker.io, docker-compose, debootstrap"
[ "$(id -u)" -eq 0 ] || fail "needs root (dockerd, network namespaces, debootstrap)"
missing=()
for p in docker.io docker-compose debootstrap curl iproute2 util-linux python3; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing ${missing[*]}"
  apt-get -o DPkg::Lock::Timeout=300 update -qq || fail "apt-get update failed"
  DEBIAN_FRONTEND=noninteractive apt-get -o DPkg::Lock::Timeout=300 install -y -qq \
    --no-install-recommends "${missing[@]}" \
    >"$work/apt.log" 2>&1 || { tail -20 "$work/apt.log" >&2; fail "cannot install ${missing[*]}"; }
fi
for tool in /usr/sbin/dockerd /usr/bin/docker docker-compose debootstrap nsenter unshare ip curl; do
  command -v "$tool" >/dev/null || fail "$tool is not installed"
done
# The Debian client (20.10) and compose v1; a newer `docker` first in PATH lacks compose v1.
hash -p /usr/bin/docker docker

# Earlier runs killed before their cleanup (ctest timeout, SIGKILL) left engines: stop them.
for old in /tmp/nadc-compose.*/; do
  old=${old%/}
  if [ "$old" = "$work" ] || [ ! -f "$old/owner.pid" ]; then continue; fi
  kill -0 "$(cat "$old/owner.pid")" 2>/dev/null && continue
  echo "removing the engine of an earlier run that did not clean up: $old"
  "$env_helper" stop "$old/engine" && rm -rf --one-file-system "$old"
done

# --- 2. build context -------------------------------------------------------------------------
step "stage build context"
"$repo/deploy/docker/stage-context.sh" "$bin_dir" "$work/context" || fail "cannot stage $bin_dir"
# compose.xml carries the QoS profiles of localhost.xml (services run unchanged with it).
"$repo/deploy/docker/compose-profile.py" --check || fail "deploy/profiles/compose.xml is stale"
# The deployment's scenario, with the health rules of the monitor's own DDS test: the
# innovation rule alone decides DEGRADED/OK. (With the default NIS-rate rule the paper's
# estimator needs about 10 minutes after the disturbance before its NIS exceedance rate is
# nominal again: a realtime run cannot wait for that here; tests/unit/health_rules_test.cpp
# covers it on simulated time.)
export NADC_SCENARIO=$work/scenario.yaml
{
  cat "$repo/deploy/docker/scenario.yaml"
  printf '%s\n' "# compose test: the innovation rule decides DEGRADED/OK" "health:" \
    "  nis_rate_degraded: 1" "  nis_rate_clear: 0.9"
} >"$NADC_SCENARIO"
"$bin_dir/nadc" scenario --scenario "$NADC_SCENARIO" >/dev/null \
  || fail "the test scenario $NADC_SCENARIO is not valid"
docker-compose -f "$compose_file" --profile tools --profile recorder config -q \
  || fail "docker-compose config rejects $compose_file"

# --- 3. base image rootfs (cached, keyed by the package list) --------------------------------
step "base rootfs (debootstrap or cache)"
cache=${NADC_COMPOSE_CACHE:-/var/cache/nadc-compose}
mkdir -p "$cache" 2>/dev/null && [ -w "$cache" ] || cache=/tmp/nadc-compose-cache
mkdir -p "$cache/debs"
mapfile -t runtime_packages < <(grep -v '^[[:space:]]*#' "$packages_file" | grep -v '^[[:space:]]*$')
include=$(IFS=,; echo "${runtime_packages[*]}")
key=$(printf 'bookworm minbase amd64 trim-v1 %s\n' "$include" | sha256sum | cut -c1-16)
base_tar=$cache/base-bookworm-$key.tar
if [ -s "$base_tar" ]; then
  echo "cached base: $base_tar"
else
  echo "debootstrap bookworm (minbase + ${#runtime_packages[@]} runtime packages) from $mirror"
  rootfs=$work/rootfs
  if ! debootstrap --variant=minbase --include="$include" --cache-dir="$cache/debs" \
    bookworm "$rootfs" "$mirror" >"$work/debootstrap.log" 2>&1; then
    tail -20 "$work/debootstrap.log" >&2
    fail "debootstrap failed (log above)"
  fi
  # Slim like debian:bookworm-slim: no package lists, caches, docs, man pages or locales.
  rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/*.bin \
    "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/usr/share/doc/* "$rootfs"/usr/share/man/* \
    "$rootfs"/usr/share/info/*
  find "$rootfs/usr/share/locale" -mindepth 1 -maxdepth 1 ! -name locale.alias -exec rm -rf {} +
  tar --numeric-owner -C "$rootfs" -cf "$base_tar.partial" . || fail "cannot write $base_tar"
  mv "$base_tar.partial" "$base_tar"
  rm -rf --one-file-system "$rootfs"
  # Older bases (other package lists) are no longer needed.
  find "$cache" -maxdepth 1 -name 'base-bookworm-*.tar' ! -path "$base_tar" -delete
  echo "base cached: $base_tar ($(du -h "$base_tar" | cut -f1))"
fi

# --- 4. the private engine --------------------------------------------------------------------
step "start dockerd in a private netns"
"$env_helper" start "$engine" >/dev/null || fail "dockerd does not run on this machine"
engine_up=true  # (cleanup stops a half-started engine too)
links=$(in_netns ip -o link show | awk -F': ' '{print $2}' | grep -v -e '^lo$' -e '^docker0' \
  -e '^br-' -e '^veth' || true)
[ -z "$links" ] || fail "the engine's namespace has unexpected links: $links"
if in_netns ip route get 1.1.1.1 >/dev/null 2>&1; then
  fail "the engine's namespace has a route off the machine"
fi

step "import base image"
docker import - debian:bookworm-slim <"$base_tar" >/dev/null || fail "docker import failed"

step "build images (offline)"
compose --profile tools --profile recorder build >"$work/build.log" 2>&1 \
  || { tail -30 "$work/build.log" >&2; fail "docker-compose build failed (log above)"; }
grep -q '^installing:' "$work/build.log" && fail "the base lacked runtime packages (apt ran)"
docker images --format '{{.Repository}}:{{.Tag}} {{.Size}}' | grep '^nadc/' | sed 's/^/  /'

# --- 5. up ------------------------------------------------------------------------------------
step "up"
compose up -d >"$work/up.log" 2>&1 || { cat "$work/up.log" >&2; fail "docker-compose up failed"; }
# Subscribe at once, so the window starts while the estimator is still learning (P falls);
# 300 samples are 15 s, over before the disturbance at t = 20 s.
nadc_client 120 echo EstimatorDiagnostics --count 300 --json --timeout 60 \
  >"$work/diagnostics.jsonl" 2>"$work/diagnostics.err" &
diag_pid=$!

step "wait for /healthz OK"
wait_healthz 200 120 || fail "the monitor's /healthz did not answer 200 OK"
code=$(http_get /metrics "$work/metrics.txt")
[ "$code" = 200 ] || fail "/metrics answered $code"
for series in nadc_innovation_norm nadc_nis nadc_covariance_trace nadc_covariance_diag_mean \
  nadc_tracking_error_norm nadc_torque_saturation_ratio nadc_deadline_missed_total \
  nadc_health_state; do
  grep -Eq "^$series\{[^}]*robot=\"1\"" "$work/metrics.txt" \
    || fail "/metrics has no series $series for robot 1"
  grep -q "^# TYPE $series " "$work/metrics.txt" || fail "/metrics has no TYPE line for $series"
done

# The optional recorder (compose profile "recorder") records from here until the disturbance.
compose --profile recorder up -d recorder >"$work/recorder.log" 2>&1 \
  || { cat "$work/recorder.log" >&2; fail "docker-compose up recorder failed"; }

step "HealthStatus OK (client container)"
health_window 5 "$work/health_ok.jsonl"
"$check" health "$work/health_ok.jsonl" --level OK || fail "HealthStatus is not OK"

# --- 6. the paper's disturbance ---------------------------------------------------------------
# Scheduled at t = 20 s of the run (the paper's is at 10 s, before this test can have checked
# health): the estimator's gain falls as P shrinks, so the later the disturbance the longer it
# takes to adapt (in the in-process simulation ~70 s at 10-20 s, ~220 s at 30 s). Sent late,
# it applies at once. `nadc inject` returns once the plant's RobotState counts it as queued;
# it sends once both subscribers (plant and recorder) matched, so the recorder has both too.
step "inject the paper's disturbance"
timeout 90 docker-compose -f "$compose_file" run --rm -T --entrypoint /bin/sh cli -c "
  set -e
  nadc inject payload --mass 15 --offset 0.4 --at 20 --robot 1 --subscribers 2 $dds_options
  nadc inject friction --wheel right --factor 10 --at 20 --robot 1 --subscribers 2 $dds_options" \
  >"$work/inject.log" 2>&1 || { cat "$work/inject.log" >&2; fail "nadc inject failed"; }
grep -v '^Creating' "$work/inject.log" | sed 's/^/  /'

step "diagnostics flow (client container)"
if ! wait "$diag_pid"; then
  diag_pid=""
  tail -20 "$work/diagnostics.err" >&2
  fail "nadc echo EstimatorDiagnostics did not deliver 300 samples"
fi
diag_pid=""
"$check" diagnostics "$work/diagnostics.jsonl" --min 300 || fail "EstimatorDiagnostics check"

step "recorder: CSV per topic in the volume"
compose --profile recorder stop -t 30 recorder >>"$work/recorder.log" 2>&1 \
  || fail "docker-compose stop recorder failed"
timeout 60 docker-compose -f "$compose_file" --profile recorder logs --no-color recorder \
  >>"$work/recorder.log" 2>&1 || true
docker run --rm --network none -v "${COMPOSE_PROJECT_NAME}_records:/records:ro" \
  --entrypoint /bin/sh "nadc/cli:$NADC_TAG" -c 'cd /records/latest && wc -l *.csv' \
  >"$work/records.txt" 2>&1 || { cat "$work/records.txt" "$work/recorder.log" >&2; fail "no records"; }
sed 's/^/  /' "$work/records.txt"
# Rows at least (about 20 s at 20 Hz were recorded; both disturbances are durable commands).
for expected in RobotState:200 Reference:200 WheelTorque:200 EstimatorDiagnostics:200 \
  trace_robot1:200 HealthStatus:10 Disturbance:2; do
  file=${expected%%:*}.csv
  rows=$(awk -v f="$file" '$2 == f {print $1 - 1}' "$work/records.txt")
  if [ "${rows:-0}" -lt "${expected##*:}" ]; then
    cat "$work/recorder.log" >&2
    fail "the recorder wrote ${rows:-no} rows to $file, expected at least ${expected##*:}"
  fi
done

step "health degrades"
# The estimator sees the change first: its innovations jump (reason innovation_high).
wait_healthz 503 60 'innovation_high' || fail "health did not degrade after the disturbance"

step "health recovers (estimator adapts)"
wait_healthz 200 200 || fail "health did not recover after the disturbance"
docker stats --no-stream --format '  {{.Name}}: CPU {{.CPUPerc}}, memory {{.MemUsage}}' || true

# --- 8. controller down -----------------------------------------------------------------------
step "stop controller: zero torque, fault"
compose stop -t 2 controller >/dev/null 2>&1 || fail "docker-compose stop controller failed"
sleep 1  # past the command deadline (timing.deadline_s = 0.1 s) with margin
nadc_client 60 echo RobotState --count 20 --json --timeout 30 >"$work/state_stopped.jsonl" 2>"$work/state.err" \
  || { tail -20 "$work/state.err" >&2; fail "nadc echo RobotState did not deliver samples"; }
"$check" stopped "$work/state_stopped.jsonl" --min 20 || fail "the plant still applies torque"
wait_healthz 503 30 '"FAULT"' || fail "/healthz does not report the fault"
health_window 5 "$work/health_fault.jsonl"
"$check" health "$work/health_fault.jsonl" --level FAULT || fail "HealthStatus does not report FAULT"

# --- 9. down ----------------------------------------------------------------------------------
step "down"
compose --profile tools --profile recorder down -v -t 1 >"$work/down.log" 2>&1 \
  || { cat "$work/down.log" >&2; fail "docker-compose down failed"; }
left=$(docker ps -aq)
[ -z "$left" ] || fail "containers remain after down: $left"

step "stop dockerd, remove its state"
engine_up=false
dockerd_pid=$(cat "$engine/dockerd.pid")
"$env_helper" stop "$engine" || fail "cannot stop the engine"
! kill -0 "$dockerd_pid" 2>/dev/null || fail "dockerd $dockerd_pid still runs"
[ ! -e "$engine" ] || fail "$engine remains"
step_end
