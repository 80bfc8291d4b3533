# shellcheck shell=bash disable=SC2034,SC2154,SC2004 # (variables for and from lib.sh; its associative arrays)
# Test hosts made of network namespaces, for tests of several hosts. Sourced after
# tests/support/lib.sh (its enter_private_netns and setup_work first):
#
#   source "$NADC_SOURCE_DIR/tests/support/lib.sh"
#   source "$NADC_SOURCE_DIR/tests/multihost/lib_hosts.sh"
#   enter_private_netns "$@"; setup_work
#   make_hosts A B C                 # A=10.250.0.11, B=.12, C=.13 on bridge nadcbr0
#   on_host A ip -br addr            # any command "on host A" (foreground)
#   host=B service_profile=B.xml start_service controller nadc-controller …   # on host B
#   host=C service_profile=C.xml start_probe late match …                     # on host C
#     (service_profile: the host's own profile, e.g. rendered by render_profile; with the
#     default localhost.xml a participant reaches only its own host's loopback)
#   host_link B down; host_link B up                     # pull / plug B's cable
#   start_capture NAME; stop_capture NAME                # tcpdump of the bridge → $work/logs/NAME.pcap
#
# The network: the test's own private network namespace (lib.sh) holds a Linux bridge
# ($host_bridge) and nothing else but loopback; each host is a network namespace with its own
# loopback and one veth (eth0 inside, h<NAME> on the bridge) with the address
# $host_subnet.<10+N>/24 (N: the host's position in make_hosts). No default route anywhere,
# no address on the bridge, nothing routed: a host reaches the other hosts and nothing else.
# IPv6 is off in every namespace (no router solicitation or MLD on the bridge) and the bridge
# does no multicast snooping (no IGMP of its own), so a capture of the bridge holds ARP and the
# hosts' IPv4 packets only.
#
# A host is held by a sleeping process (`unshare --net --mount … sleep`), not by `ip netns
# add`: nothing is named or mounted outside the test's namespaces, and everything of a host
# ends with its holder and its processes, on every exit path (lib.sh's cleanup ends the
# children; the holders are children too). Each host also has its own tmpfs on /dev/shm, as a
# real machine has: Fast DDS shared memory cannot join two hosts, and its files vanish with
# the host.
#
# Variables: host_addr[NAME] (its address), host_pid[NAME] (its holder), hosts (the names in
# order), host_bridge, host_subnet (default 10.250.0; NADC_HOSTS_SUBNET), host (read by
# lib.sh's starters: keep it empty, or set it for one call only, `host=B start_service …`).
# A holder lives at most child_timeout_s (lib.sh, NADC_TEST_CHILD_TIMEOUT_S: 200 s by default;
# a longer test raises it). A test on these hosts runs as root (namespaces, bridge, tcpdump).
#
# Functions:
#   make_hosts NAME...          the bridge and one host per NAME (letters/digits, at most 8)
#   on_host NAME CMD...         run CMD in host NAME's network and mount namespaces
#   host_prefix NAME            the command prefix that does the same (nsenter …)
#   host=NAME start_service …, start_probe …, start_watch …, probe_cmd …, run_probe …
#                               lib.sh's starters, on host NAME (host empty: the test's own
#                               namespace, i.e. loopback only)
#   host_link NAME down|up      the host's link on the bridge (its cable): down cuts it
#   start_capture NAME [FILTER] tcpdump -i $host_bridge into $work/logs/NAME.pcap (every frame; kept with the logs)
#   stop_capture NAME           ends it (what it buffered is written)
#   pcap_report FILE [ARGS]     tests/multihost/pcap_report.py on a capture (addresses, bytes)
#   start_client NAME ARGS...   a `nadc` command in the background like start_service
#   start_discovery_server NAME FILE ID   fast-discovery-server -i ID from FILE's
#                               nadc_discovery_server profile, like start_service
#   render_profile ROLE OUT ARGS...       a host's profile from deploy/profiles/multihost/

[ -z "${lib_hosts_loaded:-}" ] || return 0 # (sourced twice: weighted would call itself)
lib_hosts_loaded=1
host_subnet=${NADC_HOSTS_SUBNET:-10.250.0}
host_bridge=nadcbr0
hosts=()
declare -A host_addr=() host_pid=() capture_pid=()
host=""

# The prefix of lib.sh's starters (weighted) gets the host's nsenter in front when `host` is
# set: `host=B start_service …` runs the service on host B with everything else of lib.sh
# (timeout, CPU weight, pid/wrapper bookkeeping, cleanup). nsenter, nice and setsid exec, so
# lib.sh's exec_pid still finds the service below its `timeout`.
eval "lib_weighted() $(declare -f weighted | tail -n +2)"
weighted() {
  if [ -n "${host:-}" ]; then host_prefix "$host"; fi
  lib_weighted
}

host_prefix() {
  local p=${host_pid[$1]:-}
  [ -n "$p" ] || { echo "FATAL: no host '$1' (make_hosts)" >&2; exit 1; }
  echo "nsenter --net=/proc/$p/ns/net --mount=/proc/$p/ns/mnt"
}

on_host() {
  local name=$1
  shift
  # shellcheck disable=SC2046 # the prefix is a word list
  $(host_prefix "$name") "$@"
}

make_hosts() {
  [ -n "${NADC_TEST_IN_NETNS:-}" ] || { echo "FATAL: make_hosts outside the test's namespace" >&2; exit 1; }
  [ -n "$work" ] || { echo "FATAL: make_hosts before setup_work" >&2; exit 1; }
  sysctl -q -w net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1
  # No multicast snooping: with it the bridge itself joins 224.0.0.106 (IGMPv3 report from
  # 0.0.0.0, seen in a capture), and its own interface in no multicast group either. It still
  # floods any multicast frame of a host to every port, and tcpdump (promiscuous) sees every
  # frame it forwards.
  ip link add "$host_bridge" type bridge mcast_snooping 0
  ip link set "$host_bridge" multicast off
  ip link set "$host_bridge" up
  local name n=0 p i w
  for name in "$@"; do
    [[ "$name" =~ ^[A-Za-z0-9]{1,8}$ ]] || { echo "FATAL: bad host name '$name'" >&2; exit 1; }
    [ -z "${host_pid[$name]:-}" ] || { echo "FATAL: host '$name' twice" >&2; exit 1; }
    n=$((n + 1))
    # The holder: its own network and mount namespaces, its own /dev/shm, then sleeps (bounded
    # like every child; the ctest TIMEOUT bounds the test far below it).
    timeout "$child_timeout_s" unshare --net --mount --propagation private sh -c \
      'mount -t tmpfs -o size=256m,mode=1777 nadc_host_shm /dev/shm && exec sleep 100000' &
    w=$! # (nap's first call starts a process substitution, which changes $!)
    children+=("$w")
    # unshare execs sh then sleep in the new namespaces: wait until the child is there.
    p=""
    for ((i = 0; i < 250; i++)); do
      read -r p _ 2>/dev/null <"/proc/$w/task/$w/children" || true
      if [ -n "$p" ] && [ "$(readlink "/proc/$p/ns/net")" != "$(readlink /proc/self/ns/net)" ] &&
        [ "$(readlink "/proc/$p/exe" 2>/dev/null)" = "$(readlink -f "$(command -v sleep)")" ]; then
        break
      fi
      p=""
      nap 0.02
    done
    [ -n "$p" ] || { echo "FATAL: host $name did not start" >&2; exit 1; }
    host_pid[$name]=$p
    host_addr[$name]="$host_subnet.$((10 + n))"
    hosts+=("$name")
    on_host "$name" sysctl -q -w net.ipv6.conf.all.disable_ipv6=1 net.ipv6.conf.default.disable_ipv6=1
    ip link add "h$name" type veth peer name eth0 netns "$p"
    ip link set "h$name" master "$host_bridge" up
    on_host "$name" ip link set lo up
    on_host "$name" ip addr add "${host_addr[$name]}/24" dev eth0
    on_host "$name" ip link set eth0 up
  done
  # Every host answers every other (ARP resolved, links up): a positive control of the network.
  local a b
  for a in "$@"; do
    for b in "$@"; do
      [ "$a" = "$b" ] && continue
      wait_until 10 on_host "$a" ping -c1 -W1 "${host_addr[$b]}" ||
        { echo "FATAL: host $a does not reach $b (${host_addr[$b]})" >&2; exit 1; }
    done
  done
  echo "hosts: $(for a in "$@"; do printf '%s=%s ' "$a" "${host_addr[$a]}"; done)on $host_bridge"
}

host_link() {
  [ -n "${host_pid[$1]:-}" ] || { echo "FATAL: no host '$1'" >&2; exit 1; }
  case $2 in
    down | up) ip link set "h$1" "$2" ;;
    *) echo "FATAL: host_link $1 '$2': down or up" >&2; exit 1 ;;
  esac
}

start_capture() {
  local name=$1
  shift
  tcpdump -i "$host_bridge" -U -n -w "$work/logs/$name.pcap" "$@" >"$work/logs/tcpdump_$name.log" 2>&1 &
  capture_pid[$name]=$!
  children+=($!)
  wait_for_log "tcpdump_$name" "listening on" 10 || { echo "FATAL: tcpdump did not start" >&2; exit 1; }
}

stop_capture() {
  kill -INT "${capture_pid[$1]}" 2>/dev/null || true
  wait "${capture_pid[$1]}" 2>/dev/null || true
}

pcap_report() { python3 "$NADC_SOURCE_DIR/tests/multihost/pcap_report.py" "$@"; }

# start_client NAME ARGS...: the `nadc` command (ARGS: its subcommand and options, without
# --profile/--domain) in the background like start_service (timeout, CPU weight, pid[NAME],
# wrapper[NAME], log $work/logs/NAME.log), with the test's profile (service_profile, else the
# default) and domain; on host $host when set.
start_client() {
  local name=$1
  shift
  # shellcheck disable=SC2046 # word splitting of the prefix is meant
  timeout --kill-after=5 "$child_timeout_s" $(weighted) "$NADC_BIN_DIR/nadc" "$@" \
    --profile "${service_profile:-$profile}" --domain "$domain" >"$work/logs/$name.log" 2>&1 &
  wrapper[$name]=$!
  children+=($!)
  pid[$name]=$(exec_pid "${wrapper[$name]}" "$NADC_BIN_DIR/nadc") \
    || { echo "FATAL: $name (nadc $1) did not start" >&2; exit 1; }
}

# start_discovery_server NAME ROLE_PROFILE SERVER_ID: Fast DDS's discovery server
# (fast-discovery-server, the program `fastdds discovery` runs as its child: a signal to the
# `fastdds` wrapper would not reach it) from the profile nadc_discovery_server of
# ROLE_PROFILE, on host $host; like start_service otherwise.
start_discovery_server() {
  local name=$1 file=$2 id=$3 exe
  exe=$(command -v fast-discovery-server) || { echo "FATAL: fastdds-tools is not installed" >&2; exit 1; }
  # shellcheck disable=SC2046 # word splitting of the prefix is meant
  timeout --kill-after=5 "$child_timeout_s" $(weighted) "$exe" -i "$id" \
    -x "nadc_discovery_server@$file" >"$work/logs/$name.log" 2>&1 &
  wrapper[$name]=$!
  children+=($!)
  pid[$name]=$(exec_pid "${wrapper[$name]}" "$exe") \
    || { echo "FATAL: discovery server $name did not start" >&2; exit 1; }
  wait_for_log "$name" "Server is running" 10 ||
    { echo "FATAL: discovery server $name is not running" >&2; tail -5 "$work/logs/$name.log" >&2; exit 1; }
}

# render_profile ROLE OUT ARGS...: deploy/profiles/multihost/multihost-profile.py render.
render_profile() {
  local role=$1 out=$2
  shift 2
  python3 "$NADC_SOURCE_DIR/deploy/profiles/multihost/multihost-profile.py" render "$role" \
    --out "$out" "$@"
}
