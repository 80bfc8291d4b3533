#!/usr/bin/env bash
# fault/dds test: a lossy link. Fast DDS 2.9's test transport (test_UDPv4TransportDescriptor,
# dropDataMessagesPercentage) exists only in C++: the XML parser knows UDPv4, UDPv6, TCPv4,
# TCPv6 and SHM, and the services create their participants from XML only. So the loss is
# made by the kernel instead: the services run on a derived profile with UDP only (SHM
# transport and data sharing off), and iptables in the test's private namespace drops 20 % of
# the UDP packets to the user-traffic unicast ports (7400 + 250 d + 11 + 2 i: DATA, HEARTBEAT,
# ACKNACK of the topics; discovery is left alone). No loss for the first 8 s (baseline).
# Asserted: the drop really happens (iptables counters: 10-30 % of >= 500 packets), the plant
# keeps its period, the loop keeps most commands fresh, the tracking error stays bounded.
source "$(dirname "$0")/../support/lib.sh"
ensure_packages iptables
enter_private_netns "$@"
setup_work

fault_profile="$work/udp_only.xml"
sed -e '/<userTransports>/,/<\/userTransports>/{/nadc_shm/d}' \
  -e 's|<qos>|<qos><data_sharing><kind>OFF</kind></data_sharing>|' "$profile" >"$fault_profile"
check "derived profile: no SHM user transport, data sharing off in every endpoint profile" \
  bash -c "! sed -n '/<userTransports>/,/<\/userTransports>/p' '$fault_profile' | grep -q nadc_shm &&
    test \$(grep -c '<data_sharing><kind>OFF' '$fault_profile') -eq \$(grep -c '<qos>' '$profile')"

run_s=60
start_services
start_watch 30
start_plant
wait_states 160 60  # 8 s without loss
base=$((7400 + 250 * domain))
ports=$(for i in $(seq 0 11); do printf '%d,' $((base + 11 + 2 * i)); done)
ports=${ports%,}
t_loss=$(mono_ns)
iptables -A INPUT -i lo -p udp -m multiport --dports "$ports" \
  -m statistic --mode random --probability 0.2 -j DROP
iptables -A INPUT -i lo -p udp -m multiport --dports "$ports" -j ACCEPT
wait "$watch_pid" || true
t_end=$(mono_ns)
read -r dropped passed < <(iptables -L INPUT -v -x -n | awk '$3 == "DROP" { d = $1 } $3 == "ACCEPT" { a = $1 } END { print d + 0, a + 0 }')
check "positive control: the link lost $dropped of $((dropped + passed)) user-traffic packets" \
  awk -v d="$dropped" -v p="$passed" 'BEGIN { f = d / (d + p); printf "%.1f %%\n", 100 * f; exit !(d + p >= 500 && f >= 0.1 && f <= 0.3) }'

t0=$(awk '$1 == "S" { print $9; exit }' "$work/logs/watch.log")
ls_=$(awk -v a="$t_loss" -v b="$t0" 'BEGIN { printf "%.1f", (a - b) / 1e9 + 1 }')
pb=$(python3 "$analyse" period "$work/logs/watch.log" --from-s 2 --to-s 7.5)
pl=$(python3 "$analyse" period "$work/logs/watch.log" --from-s "$ls_" --to-s 30)
db=$(python3 "$analyse" diag "$work/logs/watch.log" --from-ns $((t_loss - 4000000000)) --to-ns "$t_loss")
dl=$(python3 "$analyse" diag "$work/logs/watch.log" --from-ns $((t_loss + 2000000000)) --to-ns "$t_end")
echo "no loss: $pb"
echo "         $db"
echo "loss:    $pl"
echo "         $dl"
steps=$(awk -v s="$ls_" '$1 == "S" { if (!t0) t0 = $9; if (($9 - t0) / 1e9 >= s) n++ } END { print n + 0 }' "$work/logs/watch.log")
stale=$(field stale "$pl")
# p95, not p99: one stall of a shared machine is two deviations (absolute ticks); see flood_test.
check "the plant keeps its period under loss (p95 |period - T| $(field jitter_p95_ms "$pl") ms <= 5)" \
  awk -v j="$(field jitter_p95_ms "$pl")" 'BEGIN { exit !(j <= 5) }'
check "most intervals run with a fresh command under loss (stale $stale of $steps steps <= 25 %)" \
  awk -v s="$stale" -v n="$steps" 'BEGIN { exit !(n > 100 && s <= 0.25 * n) }'
check "tracking error bounded under loss (max $(field error_max "$dl") m <= 0.5, no-loss max $(field error_max "$db") m)" \
  awk -v e="$(field error_max "$dl")" 'BEGIN { exit !(e != "" && e <= 0.5) }'
check "every torque the plant applied was finite" python3 "$analyse" finite "$work/logs/watch.log"
for s in plant controller planner monitor; do
  stop_and_check "$s"
done
finish
