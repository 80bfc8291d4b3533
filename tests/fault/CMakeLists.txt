# Services under faults (ctest labels "fault" and "dds"): the real nadc-plant, nadc-controller,
# nadc-planner and nadc-monitor in realtime mode, killed, stopped, fed malformed and absurd
# samples, flooded, restarted, behind a lossy link; a probe participant observes
# and injects (nadc-test-probe). Every test runs on the one harness, tests/support/lib.sh: a
# private network namespace with a private /dev/shm, its own domain id, each child under
# `timeout`.
#   cmake --build build --target fault_tests && (cd build && ctest -L fault --output-on-failure)
if(NOT NADC_WITH_DDS)
  return()
endif()

# Everything the fault tests start.
add_custom_target(fault_tests DEPENDS nadc-test-probe nadc-plant nadc-controller nadc-planner
                                      nadc-monitor nadc)

# nadc_fault_test(NAME SCRIPT TIMEOUT [ARGS...]): one script run by bash; it re-executes itself inside a
# private network namespace before it starts any participant (tests/support/lib.sh).
function(nadc_fault_test name script timeout)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
  set_tests_properties(
    ${name}
    PROPERTIES LABELS "fault;dds"
               TIMEOUT ${timeout}
               ENVIRONMENT "NADC_BIN_DIR=${CMAKE_BINARY_DIR}/bin;NADC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

nadc_fault_test(fault_command_timeout_sigkill command_timeout_test.sh 90 kill)
nadc_fault_test(fault_command_timeout_sigstop command_timeout_test.sh 90 stop)
nadc_fault_test(fault_malformed_samples bad_input_test.sh 90 malformed)
nadc_fault_test(fault_absurd_values bad_input_test.sh 90 absurd)
nadc_fault_test(fault_malformed_batches bad_batches_test.sh 120)
nadc_fault_test(fault_failover_sigkill failover_test.sh 300 kill)
nadc_fault_test(fault_failover_sigstop failover_test.sh 300 stop)
nadc_fault_test(fault_sigterm sigterm_test.sh 90)
nadc_fault_test(fault_flood flood_test.sh 100)
nadc_fault_test(fault_restart_late_join restart_test.sh 100)
nadc_fault_test(fault_plant_restart plant_restart_test.sh 100)
nadc_fault_test(fault_lossy_link lossy_link_test.sh 100)
nadc_fault_test(fault_checkpoint_restart checkpoint_restart_test.sh 120)
