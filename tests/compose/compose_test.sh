#!/usr/bin/env bash
# The docker compose deployment, built and run for real (ctest label "compose").
#
# From nothing: installs docker.io, docker-compose and debootstrap if missing; prepares (or
# reuses cached) Debian 12 base images, the runtime one and the builder one with the [build]
# packages of scripts/packages.txt; starts a private dockerd in a network namespace that holds
# only loopback (scripts/compose_env.sh), with all its state in a temporary folder; builds the
# images from source offline with deploy/docker/Dockerfile, as `docker-compose build` does on
# Debian 12 (the builder's ccache of the last run seeds it); checks that the runtime images
# hold no compiler and run as user nadc (uid 10001); `up`; then checks, with a client
# container on the compose network (`nadc echo … --json`, `nadc inject …`) and the monitor's
# published /healthz:
#   - /healthz says OK, /metrics carries the per-robot series; HealthStatus says OK
#   - EstimatorDiagnostics flow: finite innovations, mean diag(P) decreasing
#   - the paper's disturbance (15 kg at 0.4 m, right wheel friction ×10, at t = 20 s)
#     degrades health, and health recovers once the estimator has adapted (nadc's estimator,
#     the containers' default: seconds; a background watch of /healthz keeps every answer)
#   - the plant container on the MuJoCo engine (plant.engine: mujoco): the controller drives it
#   - with the controller container stopped the plant applies zero torque (stale intervals
#     count up) and health reports the fault
#   - Prometheus (profile "observability", Debian's package in its own image): promtool accepts
#     deploy/prometheus and passes its rule tests; it scrapes the monitor; its DEGRADED alert
#     fires after the disturbance and resolves with health, its FAULT alert fires with the
#     controller stopped
# then `down`, stops dockerd by its PID and removes its state. Cleans up on every exit path;
# a failure names the step that broke. Needs root. If docker cannot run here, it fails.
#
# Usage: tests/compose/compose_test.sh BIN_DIR   (environment: tests/support/lib_compose.sh)
# shellcheck source=tests/compose/compose_entry.sh
source "$(dirname "${BASH_SOURCE[0]}")/compose_entry.sh" "$@"
compose_init "compose test" 2400

up_profiles=(--profile observability) # Prometheus, scraping the monitor
install_tools
prepare_images

step "Prometheus: promtool checks the config and the rules, and runs the rules' tests"
docker run --rm --network none --entrypoint /bin/sh "nadc/prometheus:$NADC_TAG" -c '
  set -e
  promtool check config /etc/nadc/prometheus/prometheus.yml
  promtool check rules /etc/nadc/prometheus/rules/*.yml
  cd /etc/nadc/prometheus/tests && promtool test rules *.yml' >"$work/promtool.log" 2>&1 \
  || { cat "$work/promtool.log" >&2; fail "promtool rejects deploy/prometheus"; }
grep -E 'SUCCESS|rules found' "$work/promtool.log" | sed 's/^ */  /'

# --- up ------------------------------------------------------------------------------------
step "up"
# 300 samples are 15 s, over before the disturbance at t = 20 s.
up_and_subscribe 300

step "wait for /healthz OK"
wait_healthz 200 120 || fail "the monitor's /healthz did not answer 200 OK"
check_metrics nadc_innovation_norm nadc_nis nadc_covariance_trace nadc_covariance_diag_mean \
  nadc_tracking_error_norm nadc_torque_saturation_ratio nadc_deadline_missed_total \
  nadc_health_state

# The optional recorder (compose profile "recorder") records from here until the disturbance.
compose --profile recorder up -d recorder >"$work/recorder.log" 2>&1 \
  || { cat "$work/recorder.log" >&2; fail "docker-compose up recorder failed"; }

step "Prometheus scrapes the monitor"
prometheus_target_up 60 || fail "Prometheus does not scrape the monitor"

step "HealthStatus OK (client container)"
health_window 5 "$work/health_ok.jsonl"
"$check_samples" health "$work/health_ok.jsonl" --level OK || fail "HealthStatus is not OK"

# --- the paper's disturbance ---------------------------------------------------------------
# Scheduled at t = 20 s of the run (the paper's is at 10 s, before this test can have checked
# health). The paper's estimator would take the longer to adapt the later the disturbance (its
# gain falls as P shrinks); nadc's keeps its gain (process noise on the weights). Sent late,
# it applies at once. `nadc inject` returns once the plant's RobotState counts it as queued;
# it sends once both subscribers (plant and recorder) matched, so the recorder has both too.
step "inject the paper's disturbance"
healthz_watch  # from here on every /healthz answer is kept (health degrades for seconds)
timeout 90 docker-compose "${compose_files[@]}" run --rm -T --entrypoint /bin/sh cli -c "
  set -e
  nadc inject payload --mass 15 --offset 0.4 --at 20 --robot 1 --subscribers 2 $dds_options
  nadc inject friction --wheel right --factor 10 --at 20 --robot 1 --subscribers 2 $dds_options" \
  >"$work/inject.log" 2>&1 || { cat "$work/inject.log" >&2; fail "nadc inject failed"; }
grep -v '^Creating' "$work/inject.log" | sed 's/^/  /'

step "diagnostics flow (client container)"
check_diagnostics 300

step "recorder: CSV per topic in the volume"
compose --profile recorder stop -t 30 recorder >>"$work/recorder.log" 2>&1 \
  || fail "docker-compose stop recorder failed"
timeout 60 docker-compose "${compose_files[@]}" --profile recorder logs --no-color recorder \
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
# The estimator sees the change first. The containers run nadc's estimator
# (deploy/docker/scenario.yaml): it rejects the jumped innovations and, after 3 in a row,
# reopens P (reason estimator_reset); the paper's estimator would say innovation_high. It is
# DEGRADED for seconds (6 s in the in-process run), possibly over before this step began: the
# watch kept every answer since the injection.
watched_healthz 503 60 'estimator_reset|innovation_high' \
  || fail "health did not degrade after the disturbance"
degraded_line=$watched_line degraded_s=$watched_s
prometheus_alert_fired NadcRobotDegraded 30 || fail "Prometheus' DEGRADED alert did not fire"

step "health recovers (estimator adapts)"
watched_healthz 200 200 '' "$degraded_line" || fail "health did not recover after the disturbance"
echo "DEGRADED for $(awk -v a="$degraded_s" -v b="$watched_s" 'BEGIN { printf "%.1f", b - a }') s"
prometheus_alert NadcRobotDegraded absent 30 || fail "Prometheus' DEGRADED alert did not resolve"
docker stats --no-stream --format '  {{.Name}}: CPU {{.CPUPerc}}, memory {{.MemUsage}}' || true

# --- the same images with the other engine (plant.engine: mujoco) ---------------------------
# The plant container again, on the MuJoCo engine (floor friction 10: no slip): a new plant
# run, which the running controller drives. Only that it runs is checked here: on MuJoCo the
# paper's adaptive law does not track as on the analytic plant (README, "MuJoCo results").
step "plant on MuJoCo: a new run the controller drives"
mujoco_scenario=$work/scenario-mujoco.yaml
{ cat "$NADC_SCENARIO"; printf '%s\n' "plant:" "  engine: mujoco" "  floor_friction: 10"; } \
  >"$mujoco_scenario"
(export NADC_SCENARIO=$mujoco_scenario && compose up -d --no-deps --force-recreate plant) \
  >>"$work/up.log" 2>&1 || { tail -20 "$work/up.log" >&2; fail "docker-compose up (plant on MuJoCo) failed"; }
wait_until 60 bash -c "timeout 20 docker-compose ${compose_files[*]} logs --no-color plant 2>/dev/null |
  grep -q 'engine mujoco'" || fail "the plant did not start on the MuJoCo engine"
sleep 2  # the new run's loop closes (k = 0 is answered first)
nadc_client 60 echo RobotState --count 40 --json --timeout 30 >"$work/state_mujoco.jsonl" \
  2>"$work/state.err" || { tail -20 "$work/state.err" >&2; fail "no RobotState from the MuJoCo plant"; }
"$check_samples" applied "$work/state_mujoco.jsonl" --min 40 \
  || fail "the MuJoCo plant does not apply the controller's torques"

# --- controller down -----------------------------------------------------------------------
step "stop controller: zero torque, fault"
compose stop -t 2 controller >/dev/null 2>&1 || fail "docker-compose stop controller failed"
sleep 1  # past the command deadline (timing.deadline_s = 0.1 s) with margin
nadc_client 60 echo RobotState --count 20 --json --timeout 30 >"$work/state_stopped.jsonl" 2>"$work/state.err" \
  || { tail -20 "$work/state.err" >&2; fail "nadc echo RobotState did not deliver samples"; }
"$check_samples" stopped "$work/state_stopped.jsonl" --min 20 || fail "the plant still applies torque"
wait_healthz 503 30 '"FAULT"' || fail "/healthz does not report the fault"
health_window 5 "$work/health_fault.jsonl"
"$check_samples" health "$work/health_fault.jsonl" --level FAULT || fail "HealthStatus does not report FAULT"
prometheus_alert NadcRobotFault firing 30 || fail "Prometheus' FAULT alert did not fire"

compose_down_and_stop
