#!/usr/bin/env bash
# fault/dds test: SIGTERM of each service of a running realtime loop, one after the other
# (controller, planner, monitor, plant). Asserted for each: it exits within 2 s with code 0.
# When the controller stops, the plant brakes to zero torque within one deadline (RobotState).
# At the end no Fast DDS shared-memory file is left in the test's private /dev/shm (positive
# control: the files exist while the services run). The default profile has no SHM transport
# (localhost.xml says why); the services run here on a derived profile that adds it back, as
# a user may on a host without crashing processes, so the clean stop of SHM is tested too.
source "$(dirname "$0")/../support/lib.sh"
enter_private_netns "$@"
setup_work
fault_profile="$work/with_shm.xml"
sed -e 's|<transport_descriptors>|&<transport_descriptor><transport_id>nadc_shm</transport_id><type>SHM</type></transport_descriptor>|' \
  -e 's|<userTransports>|&<transport_id>nadc_shm</transport_id>|' "$profile" >"$fault_profile"
check "derived profile: the SHM transport added" \
  test "$(grep -o '<transport_id>nadc_shm</transport_id>' "$fault_profile" | wc -l)" -eq 2

start_services
start_watch 30
start_plant
wait_states 100 60
shm_running=$(find /dev/shm -maxdepth 1 \( -name 'fastrtps_*' -o -name 'sem.fastrtps_*' \) | wc -l)
check "positive control: $shm_running Fast DDS shm files while the services run" \
  test "$shm_running" -gt 0

k_stop=$(last_k)
for s in controller planner monitor plant; do
  stop_service "$s"; r=$stopped
  secs=$(sed -n 's/.*seconds=//p' <<<"$r")
  check "$s stops on SIGTERM within 2 s with exit 0: $r" \
    awk -v r="$r" -v s="$secs" 'BEGIN { exit !(r ~ /exit=0/ && s <= 2.0) }'
  if [ "$s" = controller ]; then
    sleep 1  # the plant runs on without commands
    # The plant's brake: the controller's stop is a command timeout like a kill.
    check "the plant brakes to zero torque once the controller stopped" \
      awk -v k0="$k_stop" '$1 == "S" && $3 > k0 + 2 { n++; if ($5 != 0 || $6 != 0) bad++ }
        END { printf "%d samples after the stop, %d with torque\n", n, bad; exit !(n >= 10 && bad <= 3) }' \
      "$work/logs/watch.log"
  fi
done
check "the plant logged a clean end" log_has plant 'run finished at step'
kill -TERM "$watch_pid" 2>/dev/null || true
wait "$watch_pid" || true
sleep 0.5
left=$(find /dev/shm -maxdepth 1 \( -name 'fastrtps_*' -o -name 'sem.fastrtps_*' \) -printf '%f ' )
check "no Fast DDS shm file left after every participant stopped (${left:-none})" test -z "$left"
finish
