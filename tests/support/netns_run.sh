#!/bin/sh
# Runs a command inside a private network namespace where only loopback exists, so no DDS
# packet can leave the machine. Usage: netns_run.sh CMD [ARGS...]
# Cleans the Fast DDS shared-memory files that appeared while the command ran.
set -eu
if [ "$#" -eq 0 ]; then
  echo "usage: $0 CMD [ARGS...]" >&2
  exit 2
fi
marker=$(mktemp /tmp/nadc_netns.XXXXXX)
status=0
unshare -n sh -c 'ip link set lo up && ip link set lo multicast on && exec "$@"' netns_run "$@" \
  || status=$?
# Fast DDS shm segments/locks created after the marker are ours.
for f in /dev/shm/fastrtps_* /dev/shm/sem.fastrtps_*; do
  [ -e "$f" ] || continue
  if [ "$f" -nt "$marker" ]; then rm -f "$f"; fi
done
rm -f "$marker"
exit "$status"
