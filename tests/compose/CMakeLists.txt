# The docker compose deployment, built and run for real (ctest label "compose"): images built
# from source by deploy/docker/Dockerfile, a private dockerd in a loopback-only network
# namespace, the checks of compose_test.sh, on the harness tests/support/lib.sh (its compose
# part lib_compose.sh). Needs root. Cold (installs, two debootstraps, a compile from nothing,
# which took 17 minutes on a loaded 2-core machine) up to about 30 minutes; with the bases and
# the ccache of the last run cached (NADC_COMPOSE_CACHE) 5 to 9 minutes.
#   cmake --build build && (cd build && ctest -L compose --output-on-failure)
# The record checks of these tests, on made-up records (no docker).
add_test(NAME check_samples_self_test
         COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/check_samples_test.py)
set_tests_properties(check_samples_self_test PROPERTIES LABELS unit TIMEOUT 60)
if(NOT NADC_WITH_DDS)
  return()  # the images hold the DDS services
endif()
add_test(NAME compose_deployment
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compose_test.sh ${CMAKE_BINARY_DIR}/bin)
# TIMEOUT stays above the script's own budget (2400 s), so the script cleans up itself.
set_tests_properties(
  compose_deployment
  PROPERTIES LABELS compose
             TIMEOUT 2460
             RUN_SERIAL TRUE
             ENVIRONMENT "NADC_BIN_DIR=${CMAKE_BINARY_DIR}/bin;NADC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# The secure mode (deploy/docker-compose.secure.yml, DDS-Security): after the compose test
# (it loads the images that test built from the same sources) about 2 minutes; from nothing
# as long as the compose test.
add_test(NAME compose_secure_deployment
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compose_secure_test.sh ${CMAKE_BINARY_DIR}/bin)
# TIMEOUT above the script's budget (2400 s).
set_tests_properties(
  compose_secure_deployment
  PROPERTIES LABELS compose
             TIMEOUT 2460
             RUN_SERIAL TRUE
             ENVIRONMENT "NADC_BIN_DIR=${CMAKE_BINARY_DIR}/bin;NADC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
# The fleet (deploy/docker-compose.fleet.yml: several robots, primary and standby controllers,
# a discovery server) with its failover steps: after the compose test (it loads that test's
# images and builds only its discovery image) about 2 minutes (101-115 s measured); from
# nothing as long as the compose test.
add_test(NAME compose_fleet_deployment
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/compose_fleet_test.sh ${CMAKE_BINARY_DIR}/bin)
# TIMEOUT above the script's budget (2400 s; its fleet steps: 600 s once the images are ready).
set_tests_properties(
  compose_fleet_deployment
  PROPERTIES LABELS compose
             TIMEOUT 2460
             RUN_SERIAL TRUE
             DEPENDS compose_deployment
             ENVIRONMENT "NADC_BIN_DIR=${CMAKE_BINARY_DIR}/bin;NADC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
