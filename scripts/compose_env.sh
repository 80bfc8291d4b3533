#!/usr/bin/env bash
# A private Docker engine for the compose deployment, in a network namespace that holds only
# loopback: no pull, DNS lookup or container packet can leave the machine, and the host's
# forwarding and iptables stay untouched. All of its state lives in one work folder.
#
#   scripts/compose_env.sh start DIR     namespace + dockerd (state in DIR); prints DOCKER_HOST
#   scripts/compose_env.sh run DIR CMD…  CMD inside the namespace, with DOCKER_HOST set
#   scripts/compose_env.sh stop DIR      dockerd stopped by its PID, mounts and DIR removed
#   scripts/compose_env.sh cpu-shares DIR N   the CPU weight of the engine's containers (below)
#
# DIR must not exist before `start` (or be empty). Needs root, /usr/sbin/dockerd (docker.io),
# nsenter and unshare (util-linux), ip (iproute2).
# NADC_ENGINE_CPU_SHARES=N (optional, cgroup v1): the engine's containers run in a cgroup of
# their own with this CPU weight (1024 = one ordinary process), so a realtime loop in them
# keeps its period on a machine that other jobs load.
set -euo pipefail

usage() {
  sed -n '2,11p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2
  exit 2
}

log() { echo "compose_env: $*" >&2; }

# start DIR: the namespace (bind-mounted on DIR/netns) and dockerd inside it.
start() {
  local dir=$1
  mkdir -p "$dir"
  dir=$(cd "$dir" && pwd)
  if [ -e "$dir/dockerd.pid" ]; then
    log "$dir already holds an engine (dockerd.pid exists)"
    return 1
  fi
  touch "$dir/netns"
  unshare --net="$dir/netns" true
  nsenter --net="$dir/netns" ip link set lo up
  # Sanity: the namespace must hold nothing but loopback.
  local links
  links=$(nsenter --net="$dir/netns" ip -o link show | awk -F': ' '{print $2}' | tr '\n' ' ')
  if [ "$links" != "lo " ]; then
    log "the private namespace is not loopback-only: $links"
    return 1
  fi
  mkdir -p "$dir/data" "$dir/exec"
  # Every container of this engine lives under a cgroup of its own: `stop` finds (and ends)
  # whatever is left in it, and NADC_ENGINE_CPU_SHARES weighs it on the CPU.
  local group
  group=$(cgroup_name "$dir")
  if [ -n "${NADC_ENGINE_CPU_SHARES:-}" ]; then
    if [ -d /sys/fs/cgroup/cpu ] && mkdir -p "/sys/fs/cgroup/cpu/$group" \
      && echo "$NADC_ENGINE_CPU_SHARES" >"/sys/fs/cgroup/cpu/$group/cpu.shares"; then
      :
    else
      log "no cgroup v1 cpu controller: NADC_ENGINE_CPU_SHARES ignored"
    fi
  fi
  # setsid: dockerd gets its own session, so a terminal's Ctrl-C does not reach it directly;
  # the caller stops it by its PID.
  nsenter --net="$dir/netns" setsid /usr/sbin/dockerd \
    --data-root "$dir/data" --exec-root "$dir/exec" --pidfile "$dir/dockerd.pid" \
    -H "unix://$dir/docker.sock" --containerd-namespace nadc --containerd-plugins-namespace nadc-plugins \
    --storage-driver "${NADC_DOCKER_STORAGE_DRIVER:-overlay2}" \
    --exec-opt native.cgroupdriver=cgroupfs --cgroup-parent "/$group" --log-level warn \
    >"$dir/dockerd.log" 2>&1 </dev/null &
  echo $! >"$dir/dockerd.launcher.pid"
  local _
  for _ in $(seq 1 300); do
    if DOCKER_HOST="unix://$dir/docker.sock" /usr/bin/docker version >/dev/null 2>&1; then
      echo "DOCKER_HOST=unix://$dir/docker.sock"
      return 0
    fi
    if ! kill -0 "$(cat "$dir/dockerd.launcher.pid")" 2>/dev/null; then
      log "dockerd exited at start-up; its log ($dir/dockerd.log):"
      tail -n 30 "$dir/dockerd.log" >&2
      return 1
    fi
    sleep 0.1
  done
  log "dockerd did not answer within 30 s; its log ($dir/dockerd.log):"
  tail -n 30 "$dir/dockerd.log" >&2
  return 1
}

# The engine's own cgroup (NADC_ENGINE_CPU_SHARES), named after its work folder's path.
cgroup_name() { echo "nadc-engine-$(printf '%s' "$1" | md5sum | cut -c1-12)"; }

# cpu-shares DIR N: the CPU weight of the engine's containers from now on (cgroup v1; e.g. an
# ordinary 1024 while images compile, more while a realtime loop runs). A no-op without the
# engine's cgroup (no cgroup v1, or NADC_ENGINE_CPU_SHARES unset at start).
cpu_shares() {
  local dir group
  dir=$(cd "$1" && pwd)
  group=/sys/fs/cgroup/cpu/$(cgroup_name "$dir")
  [ -d "$group" ] || return 0
  echo "$2" >"$group/cpu.shares"
}

run_in() {
  local dir=$1
  shift
  dir=$(cd "$dir" && pwd)
  DOCKER_HOST="unix://$dir/docker.sock" exec nsenter --net="$dir/netns" "$@"
}

# The PIDs of the engine's own processes (dockerd, containerd, shims, docker-proxy) whose
# command line names DIR: only this engine's, never another one's.
processes_of() {
  local dir=$1 p cmd comm
  for p in /proc/[0-9]*; do
    comm=$(cat "$p/comm" 2>/dev/null) || continue
    case "$comm" in dockerd | containerd | containerd-shim* | docker-proxy) ;; *) continue ;; esac
    cmd=$(tr '\0' ' ' <"$p/cmdline" 2>/dev/null) || continue
    case "$cmd" in *"$dir/"*) echo "${p#/proc/}" ;; esac
  done
}

wait_gone() {
  local pid=$1 tenths=$2 _
  for _ in $(seq 1 "$tenths"); do
    kill -0 "$pid" 2>/dev/null || return 0
    sleep 0.1
  done
  return 1
}

# stop DIR: dockerd by its PID (TERM, then KILL), leftovers of this engine by PID, mounts,
# the namespace, the folder. Safe to call more than once and on a half-started engine.
stop() {
  local dir=$1 pid p pids
  [ -d "$dir" ] || return 0
  dir=$(cd "$dir" && pwd)
  for file in dockerd.pid dockerd.launcher.pid; do
    [ -f "$dir/$file" ] || continue
    pid=$(cat "$dir/$file")
    if [ -z "$pid" ] || ! kill -0 "$pid" 2>/dev/null; then continue; fi
    kill -TERM "$pid" 2>/dev/null || true
    if ! wait_gone "$pid" 200; then
      log "dockerd $pid still running after 20 s: KILL"
      kill -KILL "$pid" 2>/dev/null || true
      wait_gone "$pid" 50 || true
    fi
  done
  # containerd and shims this engine started name DIR on their command lines.
  for p in $(processes_of "$dir"); do
    log "left over: $(tr '\0' ' ' <"/proc/$p/cmdline" 2>/dev/null | cut -c1-120): KILL $p"
    kill -KILL "$p" 2>/dev/null || true
  done
  # Container processes outlive a killed shim: end whatever is left in the engine's cgroups.
  local group
  group=$(cgroup_name "$dir")
  for _ in 1 2 3 4 5; do
    pids=$({ cat /sys/fs/cgroup/"$group"/cgroup.procs /sys/fs/cgroup/"$group"/*/cgroup.procs \
      /sys/fs/cgroup/*/"$group"/cgroup.procs /sys/fs/cgroup/*/"$group"/*/cgroup.procs \
      2>/dev/null || true; } | sort -u)
    [ -n "$pids" ] || break
    log "container processes left over: KILL $(echo "$pids" | tr '\n' ' ')"
    # shellcheck disable=SC2086 # a list of PIDs
    kill -KILL $pids 2>/dev/null || true
    sleep 0.5
  done
  # Mounts under DIR, deepest first (overlays, shm, the namespace file).
  local mounts
  mounts=$(awk -v d="$dir/" 'index($2, d) == 1 {print $2}' /proc/self/mounts | sort -r)
  for m in $mounts; do umount "$m" 2>/dev/null || umount -l "$m" 2>/dev/null || true; done
  if awk -v d="$dir/" 'index($2, d) == 1 {found = 1} END {exit !found}' /proc/self/mounts; then
    log "mounts remain under $dir; not removing it"
    return 1
  fi
  # The engine's cgroups (every controller), deepest first; they are empty by now.
  for c in /sys/fs/cgroup/"$group" /sys/fs/cgroup/*/"$group"; do
    if [ -d "$c" ]; then find "$c" -depth -type d -exec rmdir {} + 2>/dev/null || true; fi
  done
  rm -rf --one-file-system "$dir"
}

[ $# -ge 2 ] || usage
command=$1
shift
case "$command" in
  start) start "$1" ;;
  run) run_in "$@" ;;
  stop) stop "$1" ;;
  cpu-shares) cpu_shares "$@" ;;
  *) usage ;;
esac
