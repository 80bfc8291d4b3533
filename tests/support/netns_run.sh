#!/bin/sh
# Runs a command inside a private network namespace where only loopback exists, so no DDS
# packet can leave the machine, and a private mount namespace with its own /dev/shm: Fast
# DDS's shared-memory transport is not confined by a network namespace, so without this two
# tests on the same domain id would talk through /dev/shm, and stale segments of one run
# could block another. The private tmpfs vanishes with the namespace: nothing to clean.
# Usage: netns_run.sh CMD [ARGS...]
set -eu
if [ "$#" -eq 0 ]; then
  echo "usage: $0 CMD [ARGS...]" >&2
  exit 2
fi
exec unshare --net --mount --propagation private sh -c '
  mount -t tmpfs -o size=512m,mode=1777 nadc_shm /dev/shm &&
  ip link set lo up && ip link set lo multicast on && exec "$@"' netns_run "$@"
