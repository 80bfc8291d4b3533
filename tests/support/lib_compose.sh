# shellcheck shell=bash disable=SC2034,SC2120 # (variables for the test scripts; optional arguments)
# The compose part of the harness (tests/support/lib.sh loads it in compose_init; sourced, not
# run): steps with timings and a time budget, failures that name the step (with the
# containers' states and logs), the stages every compose test goes through before `up`
# (tools, cached base images, private engine, images built from source offline, checks on them), the clients
# (`nadc` in a one-off container on the compose network), the monitor's HTTP (inside the
# engine's namespace) and `down`. Work folder, DDS domain, cleanup traps and fail/ok come from
# lib.sh; the engine is stopped by an exit hook of lib.sh's cleanup on every exit path.
#
# A test script:
#   source "$(dirname "${BASH_SOURCE[0]}")/../support/lib.sh"
#   compose_init NAME BUDGET_S
#   compose_files+=(-f OVERRIDE)        # optional: more compose files
#   install_tools [PACKAGE...]; prepare_images; step "up"; …; compose_down_and_stop
# Environment (optional):
#   NADC_COMPOSE_CACHE   cache folder of the base images and the builder's ccache (default
#                        /var/cache/nadc-compose, else /tmp/nadc-compose-cache)
#   NADC_DOCKER_BUILDKIT 1: build with BuildKit (default 0: the classic builder, v1's default)
#   NADC_JOBS            parallel compile jobs of the image build (default: every CPU)
#   NADC_DEBIAN_MIRROR   debootstrap mirror (default http://deb.debian.org/debian)

# compose_setup NAME BUDGET_S: the work folder (setup_work), the environment of
# docker-compose, the exit and failure hooks.
compose_setup() {
  compose_test_name=$1
  budget_s=$2 # the whole run, below the ctest TIMEOUT, so that the script cleans up itself
  build_timeout_s=1800 # docker-compose build (cold: it compiles the five executables)
  reuse_images=false    # prepare_images: load the compose test's images of the same sources
  repo=$NADC_SOURCE_DIR
  bin_dir=$(cd "$NADC_BIN_DIR" && pwd)
  compose_file=$repo/deploy/docker-compose.yml
  compose_files=(-f "$compose_file")
  packages_file=$repo/deploy/docker/runtime-packages.txt # the runtime base; the builder's: scripts/packages.txt [build]
  check_samples=$repo/tests/compose/check_samples.py
  env_helper=$repo/scripts/compose_env.sh
  mirror=${NADC_DEBIAN_MIRROR:-http://deb.debian.org/debian}

  setup_work
  kept_dir=$work # a failed run keeps its logs and samples (the engine is gone by then)
  engine=$work/engine
  echo $$ >"$work/owner.pid"
  export COMPOSE_PROJECT_NAME=nadctest
  export NADC_DOMAIN=$domain NADC_TAG=test
  export NADC_HTTP_PUBLISH=127.0.0.1:9464
  export DOCKER_HOST=unix://$engine/docker.sock
  # The services' containers weigh like 8 ordinary processes on the CPU: the realtime loop
  # (T = 50 ms) holds its period while other jobs (builds, tests) load this shared machine.
  export NADC_ENGINE_CPU_SHARES=${NADC_ENGINE_CPU_SHARES:-8192}
  # The build as docker-compose v1 runs it on Debian 12 by default: the Debian docker client
  # (20.10, first in PATH: a newer one lacks the classic builder's defaults) and its classic
  # builder. NADC_DOCKER_BUILDKIT=1 builds with BuildKit instead (it also works offline).
  mkdir -p "$work/bin"
  ln -sf /usr/bin/docker "$work/bin/docker"
  export PATH=$work/bin:$PATH
  export COMPOSE_DOCKER_CLI_BUILD=1 DOCKER_BUILDKIT=${NADC_DOCKER_BUILDKIT:-0}
  health_url=http://127.0.0.1:9464
  export NADC_PROMETHEUS_PUBLISH=127.0.0.1:9090
  prometheus_url=http://127.0.0.1:9090
  all_profiles=(--profile tools --profile recorder --profile observability) # built, validated
  up_profiles=() # started by up_and_subscribe, with the default services
  profile_in_container=/etc/nadc/profiles/compose.xml
  dds_options="--profile $profile_in_container --domain $domain"

  t_start=$(date +%s.%N)
  step_name=""
  step_t0=""
  timings=()
  engine_up=false
  background_pids=()
  on_fail+=(compose_fail_context)
  on_exit+=(compose_cleanup)
}

# --- steps, timing, failure -----------------------------------------------------------------
elapsed() { awk -v a="$1" -v b="$(date +%s.%N)" 'BEGIN {printf "%.1f", b - a}'; }

step() {
  step_end
  step_name=$1
  step_t0=$(date +%s.%N)
  echo "== $compose_test_name: $step_name"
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
  timings+=("$(printf '%-40s %6s s' "$step_name" "$s")")
  echo "-- $step_name: $s s"
  step_name=""
}

# compose_fail_context: (a failure hook of lib.sh's fail) the step that broke, the containers'
# states and their last log lines.
compose_fail_context() {
  echo "$compose_test_name FAILED at step '${step_name:-setup}'" >&2
  if $engine_up; then
    echo "---- container states ----" >&2
    compose ps >&2 2>&1 || true
    echo "---- last container logs ----" >&2
    timeout 20 docker-compose "${compose_files[@]}" logs --no-color --tail=25 >&2 2>&1 || true
  fi
}

# background PID: ended by cleanup unless waited for with wait_background.
background() { background_pids+=("$1"); }
wait_background() {
  local pid=$1 kept=() p
  for p in "${background_pids[@]}"; do [ "$p" = "$pid" ] || kept+=("$p"); done
  background_pids=("${kept[@]}")
  wait "$pid"
}

# --- clients ----------------------------------------------------------------------------------
# Runs the compose CLI (the Debian client, v1) against the private engine.
compose() { timeout 120 docker-compose "${compose_files[@]}" "$@"; }
# The nadc command in a one-off client container on the compose network.
nadc_client() {
  local seconds=$1
  shift
  # shellcheck disable=SC2086 # two options and their values
  timeout "$seconds" docker-compose "${compose_files[@]}" run --rm -T cli "$@" $dds_options
}
# HealthStatus of SECONDS seconds from a client container into FILE. The topic is durable: a
# late joiner first gets the kept history, then the live states (published at least every
# second), so the newest sample of each service in the window is its current state.
health_window() {
  local seconds=$1 out=$2
  timeout $((seconds + 60)) docker-compose "${compose_files[@]}" run --rm -T \
    --entrypoint /bin/sh cli -c \
    "timeout -s INT $seconds nadc echo HealthStatus --json $dds_options; test \$? -eq 124" \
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

# healthz_watch: /healthz every 0.25 s in the background, each answer a line of
# $work/healthz_watch.log: "SECONDS CODE BODY" (seconds since the watch began, the body on one
# line). A state shorter than the steps between two checks is still seen: nadc's estimator
# degrades for seconds, not minutes, after the paper's disturbance. compose_cleanup ends it.
healthz_watch() {
  local log=$work/healthz_watch.log
  : >"$log"
  (
    t0=$(date +%s.%N)
    while :; do
      code=$(http_get /healthz "$work/healthz_watch.json")
      printf '%s %s %s\n' "$(elapsed "$t0")" "$code" \
        "$(tr -d '\n' <"$work/healthz_watch.json" 2>/dev/null | head -c 2000)" >>"$log"
      sleep 0.25
    done
  ) &
  background_pids+=("$!")
}

# healthz_logged CODE REGEX AFTER: whether healthz_watch has logged CODE (with a body matching
# REGEX, if not empty) after line AFTER of its log; if so, sets watched_line to the first such
# line's number and watched_s to its time.
healthz_logged() {
  local hit
  hit=$(awk -v after="$3" -v code="$1" -v re="$2" \
    'NR > after && $2 == code && (re == "" || $0 ~ re) { print NR " " $1; exit }' \
    "$work/healthz_watch.log")
  [ -n "$hit" ] || return 1
  watched_line=${hit%% *}
  watched_s=${hit##* }
}

# watched_healthz CODE SECONDS [REGEX [AFTER]]: waits up to SECONDS (whole) until
# healthz_logged CODE REGEX AFTER (AFTER: default 0); prints that answer.
watched_healthz() {
  local code=$1 seconds=$2 regex=${3:-} after=${4:-0}
  if ! wait_until "$seconds" healthz_logged "$code" "$regex" "$after"; then
    echo "/healthz: no $code${regex:+ matching $regex} in the watch after line $after" \
      "within $seconds s; last: $(tail -n 1 "$work/healthz_watch.log" | head -c 400)" >&2
    return 1
  fi
  echo "/healthz $code at $watched_s s of the watch: $(sed -n "${watched_line}p" \
    "$work/healthz_watch.log" | cut -d' ' -f3- | head -c 400)"
}

# up_and_subscribe N: `up` (with the profiles of up_profiles), and at once a client container reading N EstimatorDiagnostics into
# $work/diagnostics.jsonl, so the window starts while the estimator still learns (P falls).
up_and_subscribe() {
  compose "${up_profiles[@]}" up -d >"$work/up.log" 2>&1 \
    || { cat "$work/up.log" >&2; fail "docker-compose up failed"; }
  nadc_client 120 echo EstimatorDiagnostics --count "$1" --json --timeout 60 \
    >"$work/diagnostics.jsonl" 2>"$work/diagnostics.err" &
  diag_pid=$!
  background "$diag_pid"
}

# check_diagnostics N: the reader of up_and_subscribe delivered N samples that pass the check.
check_diagnostics() {
  if ! wait_background "$diag_pid"; then
    tail -20 "$work/diagnostics.err" >&2
    fail "nadc echo EstimatorDiagnostics did not deliver $1 samples"
  fi
  "$check_samples" diagnostics "$work/diagnostics.jsonl" --min "$1" || fail "EstimatorDiagnostics check"
}

# /metrics answers 200 with a typed series of robot 1 for each name given.
check_metrics() {
  local code series
  code=$(http_get /metrics "$work/metrics.txt")
  [ "$code" = 200 ] || fail "/metrics answered $code"
  for series in "$@"; do
    grep -Eq "^$series\{[^}]*robot=\"1\"" "$work/metrics.txt" \
      || fail "/metrics has no series $series for robot 1"
    grep -q "^# TYPE $series " "$work/metrics.txt" || fail "/metrics has no TYPE line for $series"
  done
}

# prometheus_wait PATH WANT SECONDS PYTHON [ARG...]: polls Prometheus' API PATH until the
# PYTHON snippet, given the answer's "data" as `data` (and ARGs as sys.argv[1:]), prints WANT;
# prints what it saw ("no-answer" while Prometheus does not answer).
prometheus_wait() {
  local path=$1 want=$2 seconds=$3 code=$4 t0 got
  shift 4
  t0=$(date +%s.%N)
  while :; do
    got=$(in_netns curl -s -m 3 "$prometheus_url$path" | python3 -c "
import json, sys
try:
    data = json.load(sys.stdin)['data']
except Exception:
    print('no-answer'); sys.exit()
$code" "$@")
    if [ "$got" = "$want" ]; then
      echo "Prometheus $path: $want after $(elapsed "$t0") s"
      return 0
    fi
    if awk -v t="$(elapsed "$t0")" -v s="$seconds" 'BEGIN {exit !(t > s)}'; then
      echo "Prometheus $path: still $got after $seconds s (wanted $want)" >&2
      return 1
    fi
    sleep 1
  done
}

# prometheus_alert NAME firing|absent SECONDS: alert NAME is firing (or no longer listed at
# all: resolved, not even pending).
prometheus_alert() {
  echo "alert $1:"
  prometheus_wait /api/v1/alerts "$2" "$3" '
states = [a["state"] for a in data["alerts"] if a["labels"].get("alertname") == sys.argv[1]]
print("firing" if "firing" in states else (states[0] if states else "absent"))' "$1"
}

# prometheus_alert_fired NAME SECONDS: Prometheus' ALERTS series has alert NAME firing at some
# time of the last 15 minutes (seen also when it has resolved already).
prometheus_alert_fired() {
  local query
  query=$(python3 -c 'import sys, urllib.parse; print(urllib.parse.quote(sys.argv[1]))' \
    "max_over_time(ALERTS{alertname=\"$1\",alertstate=\"firing\"}[15m])")
  echo "alert $1 (history):"
  prometheus_wait "/api/v1/query?query=$query" fired "$2" '
print("fired" if data["result"] else "never")'
}

# prometheus_target_up SECONDS: Prometheus scrapes the monitor (every active target "up").
prometheus_target_up() {
  prometheus_wait /api/v1/targets up "$1" '
targets = data["activeTargets"]
ok = targets and all(t["health"] == "up" for t in targets)
print("up" if ok else " ".join("%s=%s" % (t["scrapeUrl"], t["health"]) for t in targets) or "none")'
}

# compose_cleanup: (an exit hook of lib.sh's cleanup) background clients ended, `down`, the
# engine stopped and its state removed, the timings of the steps, PASSED/FAILED.
compose_cleanup() {
  local status=$1 pid
  step_end
  for pid in "${background_pids[@]}"; do kill "$pid" 2>/dev/null; done
  if $engine_up; then
    echo "== $compose_test_name: cleanup (down, engine stop)"
    timeout 60 docker-compose "${compose_files[@]}" --profile tools --profile recorder \
      down -v -t 1 --remove-orphans >/dev/null 2>&1
  fi
  if [ -e "$engine" ]; then
    "$env_helper" stop "$engine" || echo "$compose_test_name: could not remove $engine" >&2
  fi
  rm -rf --one-file-system "${work:?}"/rootfs-* "${work:?}/bin"
  echo "== $compose_test_name timings"
  printf '  %s\n' "${timings[@]}"
  printf '  %-40s %6s s\n' total "$(elapsed "$t_start")"
  if [ "$status" -eq 0 ] && [ "$failures" -eq 0 ]; then
    echo "$compose_test_name PASSED"
  else
    echo "$compose_test_name FAILED"
  fi
}

# --- stages before `up` -----------------------------------------------------------------------
# install_tools [PACKAGE...]: docker.io, docker-compose, debootstrap (and the packages given)
# when missing; removes the engines of earlier runs that were killed before their cleanup.
install_tools() {
  step "install docker.io, docker-compose, debootstrap"
  [ "$(id -u)" -eq 0 ] || fail "needs root (dockerd, network namespaces, debootstrap)"
  local missing=() p tool old
  for p in docker.io docker-compose debootstrap curl iproute2 util-linux python3 "$@"; do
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
  for old in /tmp/nadc_test.compose*.*/ /tmp/nadc-compose.*/; do
    old=${old%/}
    if [ "$old" = "$work" ] || [ ! -f "$old/owner.pid" ]; then continue; fi
    kill -0 "$(cat "$old/owner.pid")" 2>/dev/null && continue
    echo "removing the engine of an earlier run that did not clean up: $old"
    "$env_helper" stop "$old/engine" && rm -rf --one-file-system "$old"
  done
}

# cached_base PREFIX PACKAGE...: sets base_tar to the tar of a Debian 12 minbase rootfs with
# PACKAGEs in the cache, debootstrapped (and trimmed like debian:bookworm-slim) when not there yet. The
# name holds a hash of the package list, so a changed list makes a new base; older bases of
# PREFIX are removed.
cached_base() {
  local prefix=$1 include key rootfs
  shift
  [ $# -gt 0 ] || fail "no packages for the $prefix base"
  include=$(IFS=,; echo "$*")
  key=$(printf 'bookworm minbase amd64 trim-v1 %s\n' "$include" | sha256sum | cut -c1-16)
  base_tar=$cache/$prefix-bookworm-$key.tar
  if [ -s "$base_tar" ]; then
    echo "cached $prefix base: $base_tar"
    return 0
  fi
  echo "debootstrap bookworm (minbase + $# packages) for the $prefix base from $mirror"
  rootfs=$work/rootfs-$prefix
  if ! debootstrap --variant=minbase --include="$include" --cache-dir="$cache/debs" \
    bookworm "$rootfs" "$mirror" >"$work/debootstrap-$prefix.log" 2>&1; then
    tail -20 "$work/debootstrap-$prefix.log" >&2
    fail "debootstrap of the $prefix base failed (log above)"
  fi
  # Slim like debian:bookworm-slim: no package lists, caches, docs, man pages or locales.
  rm -rf "$rootfs"/var/lib/apt/lists/* "$rootfs"/var/cache/apt/*.bin \
    "$rootfs"/var/cache/apt/archives/*.deb "$rootfs"/usr/share/doc/* "$rootfs"/usr/share/man/* \
    "$rootfs"/usr/share/info/*
  find "$rootfs/usr/share/locale" -mindepth 1 -maxdepth 1 ! -name locale.alias -exec rm -rf {} +
  tar --numeric-owner -C "$rootfs" -cf "$base_tar.$$.partial" . || fail "cannot write $base_tar"
  mv "$base_tar.$$.partial" "$base_tar"
  rm -rf --one-file-system "$rootfs"
  find "$cache" -maxdepth 1 -name "$prefix-bookworm-*.tar" ! -path "$base_tar" -delete
  echo "$prefix base cached: $base_tar ($(du -h "$base_tar" | cut -f1))"
}

# prepare_images: the test scenario, the base images (cached), the private engine, the images
# built from source by deploy/docker/Dockerfile (offline: the bases hold every package), the
# checks on the runtime images. The compose files are validated with `config` first. With
# reuse_images=true (the secure test) the images the compose test built and saved from the
# same sources (build_inputs_hash) are loaded instead, if there are any.
prepare_images() {
  step "compose files, test scenario"
  # compose.xml carries the QoS profiles of localhost.xml (services run unchanged with it).
  "$repo/deploy/docker/compose-profile.py" --check || fail "deploy/profiles/compose.xml is stale"
  # The deployment's scenario, with the health rules of the monitor's own DDS test: the
  # innovation rule alone decides DEGRADED/OK. (With the default NIS-rate rule the paper's
  # estimator needs about 10 minutes after the disturbance before its NIS exceedance rate is
  # nominal again: a realtime run cannot wait for that here; tests/unit/health_rules_test.cpp
  # covers it on simulated time.) Checked by the cli image once it is built.
  export NADC_SCENARIO=$work/scenario.yaml
  {
    cat "$repo/deploy/docker/scenario.yaml"
    printf '%s\n' "# compose test: the innovation rule decides DEGRADED/OK" "health:" \
      "  nis_rate_degraded: 1" "  nis_rate_clear: 0.9"
  } >"$NADC_SCENARIO"
  docker-compose "${compose_files[@]}" "${all_profiles[@]}" config -q \
    || fail "docker-compose config rejects ${compose_files[*]}"

  cache=${NADC_COMPOSE_CACHE:-/var/cache/nadc-compose}
  mkdir -p "$cache" 2>/dev/null && [ -w "$cache" ] || cache=/tmp/nadc-compose-cache
  mkdir -p "$cache/debs"
  images_tar=$cache/images-$(build_inputs_hash).tar
  if $reuse_images && [ -s "$images_tar" ]; then
    start_engine
    step "load the images the compose test built from these sources"
    docker load -i "$images_tar" >/dev/null || fail "docker load $images_tar failed"
    echo "images of $images_tar"
  else
    build_images
  fi

  step "runtime images: no compiler, user nadc, HEALTHCHECK, size"
  check_runtime_images
  docker run --rm --network none -v "$NADC_SCENARIO:/etc/nadc/scenario.yaml:ro" "nadc/cli:$NADC_TAG" \
    scenario --scenario /etc/nadc/scenario.yaml >/dev/null \
    || fail "the test scenario $NADC_SCENARIO is not valid"
}

# build_inputs_hash: a hash of every file the images are built from (what the Dockerfile
# copies, the package lists of the bases): equal hashes, equal images.
build_inputs_hash() {
  (cd "$repo" && find CMakeLists.txt core idl services plant_sim clients deploy/docker deploy/profiles \
    scripts/packages.sh scripts/packages.txt -type f -print0 | LC_ALL=C sort -z | xargs -0 sha256sum) \
    | sha256sum | cut -c1-16
}

# start_engine: the private dockerd (scripts/compose_env.sh), checked to be loopback-only.
start_engine() {
  step "start dockerd in a private netns"
  "$env_helper" start "$engine" >/dev/null || fail "dockerd does not run on this machine"
  engine_up=true # (cleanup stops a half-started engine too)
  local links
  links=$(in_netns ip -o link show | awk -F': ' '{print $2}' | grep -v -e '^lo$' -e '^docker0' \
    -e '^br-' -e '^veth' || true)
  [ -z "$links" ] || fail "the engine's namespace has unexpected links: $links"
  if in_netns ip route get 1.1.1.1 >/dev/null 2>&1; then
    fail "the engine's namespace has a route off the machine"
  fi
}

# build_images: the base images (debootstrapped or cached), the engine, the images built from
# source; saved to $images_tar for the tests that reuse them.
build_images() {
  step "base rootfs: runtime, builder, prometheus (debootstrap or cache)"
  local runtime_base builder_base prometheus_base packages
  mapfile -t packages < <("$repo/scripts/packages.sh" "$packages_file")
  cached_base base "${packages[@]}"
  runtime_base=$base_tar
  mapfile -t packages < <("$repo/scripts/packages.sh" "$repo/scripts/packages.txt" build)
  cached_base builder "${packages[@]}"
  builder_base=$base_tar
  mapfile -t packages < <("$repo/scripts/packages.sh" "$repo/deploy/prometheus/packages.txt")
  cached_base prometheus "${packages[@]}"
  prometheus_base=$base_tar

  start_engine

  step "import base images (and the compiler cache)"
  docker import - debian:bookworm-slim <"$runtime_base" >/dev/null || fail "docker import (runtime) failed"
  docker import - debian:bookworm <"$builder_base" >/dev/null || fail "docker import (builder) failed"
  docker import - nadc/prometheus-base:bookworm <"$prometheus_base" >/dev/null \
    || fail "docker import (prometheus) failed"
  export NADC_PROMETHEUS_BASE=nadc/prometheus-base:bookworm
  # The builder's ccache of the last run on this machine seeds this build (NADC_CCACHE).
  ccache_tar=$cache/ccache.tar
  export NADC_CCACHE=ccache-empty
  if [ -s "$ccache_tar" ]; then
    docker import - nadc/ccache:seed <"$ccache_tar" >/dev/null || fail "docker import (ccache) failed"
    NADC_CCACHE=nadc/ccache:seed
    echo "compiler cache from the last run: $ccache_tar ($(du -h "$ccache_tar" | cut -f1))"
  fi

  step "build images from source (offline)"
  # While it compiles the engine weighs like one ordinary process (not NADC_ENGINE_CPU_SHARES).
  "$env_helper" cpu-shares "$engine" 1024
  # (A cold build compiles everything: minutes, not compose()'s 120 s.)
  timeout "$build_timeout_s" docker-compose "${compose_files[@]}" "${all_profiles[@]}" \
    build >"$work/build.log" 2>&1 \
    || { tail -40 "$work/build.log" >&2; fail "docker-compose build failed (log above)"; }
  "$env_helper" cpu-shares "$engine" "$NADC_ENGINE_CPU_SHARES"
  if grep -Eq '^(#[0-9]+ [0-9.]+ )?installing:' "$work/build.log"; then
    fail "a base image lacked packages (apt ran)"
  fi
  grep -E '^ *(Hits|Misses|Cache size)|stage-executables:' "$work/build.log" | sed 's/^/  /'
  docker images --format '{{.Repository}}:{{.Tag}} {{.Size}}' | grep '^nadc/' | sed 's/^/  /'
  # The builder of this build (its layers are cached: no compile) gives its ccache to the next run.
  docker build -q -f "$repo/deploy/docker/Dockerfile" --target builder -t nadc/builder:test \
    --build-arg NADC_CCACHE="$NADC_CCACHE" --build-arg NADC_JOBS="${NADC_JOBS:-}" "$repo" \
    >"$work/builder.log" 2>&1 || { tail -20 "$work/builder.log" >&2; fail "cannot tag the builder"; }
  if ! docker run --rm --network none --entrypoint tar nadc/builder:test -C / -cf - \
    var/cache/nadc/ccache >"$ccache_tar.$$.partial" 2>"$work/ccache.err"; then
    cat "$work/ccache.err" >&2
    rm -f "$ccache_tar.$$.partial"
    fail "cannot save the compiler cache to $ccache_tar"
  fi
  mv "$ccache_tar.$$.partial" "$ccache_tar"
  find "$cache" -maxdepth 1 -name 'images-*.tar' -delete
  docker save -o "$images_tar.$$.partial" "nadc/plant:$NADC_TAG" "nadc/controller:$NADC_TAG" \
    "nadc/planner:$NADC_TAG" "nadc/monitor:$NADC_TAG" "nadc/cli:$NADC_TAG" \
    || fail "cannot save the images to $images_tar"
  mv "$images_tar.$$.partial" "$images_tar"
}

# check_runtime_images: every runtime image runs as nadc (uid 10001), holds no C or C++
# compiler (nor a linker or an assembler) and weighs at most 120 MB; the monitor has a HEALTHCHECK.
check_runtime_images() {
  local image user found size
  for image in plant controller planner monitor cli; do
    image=nadc/$image:$NADC_TAG
    user=$(docker run --rm --network none --entrypoint /bin/sh "$image" -c 'id -u; id -un' 2>&1 \
      | tr '\n' ' ') || true
    [ "$user" = "10001 nadc " ] || fail "$image does not run as nadc (uid 10001): $user"
    # Any compiler driver (gcc, g++, cc, c++, clang, their versioned and triplet names), cc1,
    # as or ld anywhere on the image.
    found=$(docker run --rm --network none --entrypoint /bin/sh "$image" -c \
      'find / -xdev \( -type f -o -type l \) -regextype posix-extended -regex \
         ".*/([a-z0-9_]+-linux-gnu-)?(gcc|g\+\+|cc|c\+\+|clang|clang\+\+|cc1|cc1plus|as|ld)(-[0-9.]+)?" \
         2>/dev/null; command -v gcc g++ cc c++ clang; true' \
      2>&1 | tr '\n' ' ') || fail "cannot look for compilers in $image"
    [ -z "$found" ] || fail "$image holds a compiler or linker: $found"
    size=$(docker image inspect -f '{{.Size}}' "$image")
    [ "$size" -le 120000000 ] || fail "$image is $size bytes, more than 120 MB"
    echo "  $image: user 10001 (nadc), no compiler, $((size / 1000000)) MB"
  done
  [ "$(docker image inspect -f '{{if .Config.Healthcheck}}{{.Config.Healthcheck.Test}}{{end}}' \
    "nadc/monitor:$NADC_TAG")" != "" ] || fail "nadc/monitor has no HEALTHCHECK"
}

# compose_down_and_stop: `down` (no container left), dockerd stopped, its state removed.
compose_down_and_stop() {
  step "down"
  compose --profile tools --profile recorder down -v -t 1 >"$work/down.log" 2>&1 \
    || { cat "$work/down.log" >&2; fail "docker-compose down failed"; }
  local left dockerd_pid
  left=$(docker ps -aq)
  [ -z "$left" ] || fail "containers remain after down: $left"

  step "stop dockerd, remove its state"
  engine_up=false
  dockerd_pid=$(cat "$engine/dockerd.pid")
  "$env_helper" stop "$engine" || fail "cannot stop the engine"
  ! kill -0 "$dockerd_pid" 2>/dev/null || fail "dockerd $dockerd_pid still runs"
  [ ! -e "$engine" ] || fail "$engine remains"
  step_end
}
