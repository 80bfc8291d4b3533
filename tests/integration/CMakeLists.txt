# Integration tests (label `dds`): the real executables over loopback DDS, each test on the
# harness tests/support/lib.sh: inside a private network namespace with its own /dev/shm
# (tests/support/netns_run.sh), with a TIMEOUT, children under `timeout`, a DDS domain that no
# concurrent test holds, and a positive control.
set(NADC_NETNS_RUN ${PROJECT_SOURCE_DIR}/tests/support/netns_run.sh)

# nadc_dds_test(NAME SCRIPT TIMEOUT): runs `bash SCRIPT <build/bin>` in a private netns
# (NADC_TEST_IN_NETNS: lib.sh's enter_private_netns then only checks it).
function(nadc_dds_test name script timeout)
  add_test(NAME ${name}
           COMMAND ${NADC_NETNS_RUN} bash ${CMAKE_CURRENT_SOURCE_DIR}/${script}
                   ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
  set_tests_properties(
    ${name}
    PROPERTIES LABELS dds
               TIMEOUT ${timeout}
               ENVIRONMENT
               "NADC_BIN_DIR=${CMAKE_BINARY_DIR}/bin;NADC_SOURCE_DIR=${PROJECT_SOURCE_DIR};NADC_TEST_IN_NETNS=1")
endfunction()

nadc_dds_test(dds_lockstep_equals_sim lockstep_equals_sim.sh 180)
nadc_dds_test(dds_lockstep_equals_sim_mujoco lockstep_equals_sim_mujoco.sh 240)
nadc_dds_test(dds_up_standby up_standby_test.sh 180)
nadc_dds_test(dds_robots_three robots_three.sh 180)
nadc_dds_test(dds_realtime_tracking realtime_tracking.sh 90)
nadc_dds_test(dds_late_reference_reader late_reference_test.sh 120)
nadc_dds_test(dds_estop estop_test.sh 180)

nadc_dds_test(dds_inject_changes_run inject_changes_run.sh 120)
nadc_dds_test(dds_no_packet_leaves_loopback no_packet_leaves_loopback.sh 240)

# nadc-monitor (health rules, HealthStatus, /healthz, /metrics) and the client commands
# (topics, echo, hz, record, plot, inject, plan, health). Need curl and health_metrics_check.
nadc_dds_test(monitor_system_test monitor_system_test.sh 300)
nadc_dds_test(clients_system_test clients_system_test.sh 300)
nadc_dds_test(monitor_with_up_test monitor_with_up_test.sh 300)

# Plans that do not jump: the README's plan examples against `nadc up` (2 robots, realtime);
# bash on tests/support/lib.sh (its own network and mount namespace, domain lock).
add_test(NAME dds_plan_join COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plan_join_test.sh)
set_tests_properties(dds_plan_join PROPERTIES LABELS dds TIMEOUT 150 ENVIRONMENT
  "NADC_BIN_DIR=${CMAKE_BINARY_DIR}/bin;NADC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# Monitor and client defects of issue 9 (4, 5, 8): one HTTP port per monitor, no start-up
# deadline misses, hz without the durable history, health of a stopped controller, nadc up
# --controller both / x real time / windows of a 2 s run. bash on tests/support/lib.sh.
add_test(NAME dds_monitor_defects COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/monitor_defects_test.sh)
set_tests_properties(dds_monitor_defects PROPERTIES LABELS dds TIMEOUT 240 ENVIRONMENT
  "NADC_BIN_DIR=${CMAKE_BINARY_DIR}/bin;NADC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# Shutdown and client limits (issue 9, defects 1, 2, 7). dds_shutdown_lockstep: 10 lockstep
# `nadc up --duration 2` runs (each in its own netns, shutdown_stats.sh): no service SIGKILLed
# or ended by its teardown watchdog, every SIGTERM -> exit < 500 ms (idle: 5-75 ms).
# dds_clients_stop: every waiting client exits within 1 s of SIGTERM/SIGINT, --wait/--timeout
# are honoured, a recorder gets every Disturbance and PlanRequest (on tests/support/lib.sh).
add_test(NAME dds_shutdown_lockstep
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/shutdown_stats.sh ${CMAKE_BINARY_DIR}/bin 10)
set_tests_properties(dds_shutdown_lockstep PROPERTIES LABELS dds TIMEOUT 600)
add_test(NAME dds_clients_stop COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/clients_stop_test.sh)
set_tests_properties(dds_clients_stop PROPERTIES LABELS dds TIMEOUT 300 ENVIRONMENT
  "NADC_BIN_DIR=${CMAKE_BINARY_DIR}/bin;NADC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

# Fleets (labels dds and fleet): one process per role serves every robot.
nadc_dds_test(fleet_lockstep fleet_lockstep_test.sh 900)
nadc_dds_test(fleet_mixed fleet_mixed_test.sh 300)
nadc_dds_test(fleet_shards fleet_shards_test.sh 300)
nadc_dds_test(fleet_realtime fleet_realtime_test.sh 600)
nadc_dds_test(fleet_diagnostics_decimation diagnostics_decimation_test.sh 300)
set_tests_properties(fleet_lockstep fleet_mixed fleet_shards fleet_realtime
                     fleet_diagnostics_decimation PROPERTIES LABELS "dds;fleet")
