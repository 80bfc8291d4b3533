# Tests on several hosts (labels dds and multihost): tests/multihost/multihost_test.sh MODE on
# three test hosts made of network namespaces (lib_hosts.sh), inside the test's own private
# network namespace (tests/support/netns_run.sh). Root; tcpdump and fastdds-tools
# (scripts/packages.txt [dev]).
#   (cd build && ctest -L multihost --output-on-failure)
set(NADC_NETNS_RUN ${PROJECT_SOURCE_DIR}/tests/support/netns_run.sh)

# nadc_multihost_test(NAME MODE TIMEOUT)
function(nadc_multihost_test name mode timeout)
  add_test(NAME ${name}
           COMMAND ${NADC_NETNS_RUN} bash ${CMAKE_CURRENT_SOURCE_DIR}/multihost_test.sh ${mode})
  set_tests_properties(
    ${name}
    PROPERTIES LABELS "dds;multihost"
               TIMEOUT ${timeout}
               ENVIRONMENT
               "NADC_BIN_DIR=${CMAKE_BINARY_DIR}/bin;NADC_SOURCE_DIR=${PROJECT_SOURCE_DIR};NADC_TEST_IN_NETNS=1")
endfunction()

nadc_multihost_test(multihost_unicast unicast 150)
nadc_multihost_test(multihost_discovery_server ds 180)
nadc_multihost_test(multihost_secure secure 240)
# lib_hosts.sh host_link: B's cable cut for 3 s mid-run (the plant brakes that long), then back
nadc_multihost_test(multihost_link_cut link 150)
nadc_multihost_test(multihost_standby standby 150)
# A late controller with the primary's strength: one owner, the writer with the lower GUID
nadc_multihost_test(multihost_ownership_tie tie 150)

# The profiles of deploy/profiles/multihost/ are those multihost-profile.py generates from
# localhost.xml (fails while a template is stale: run the script), and render refuses bad
# input with the reason.
add_test(NAME multihost_profiles_current
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/profiles_test.sh)
set_tests_properties(multihost_profiles_current PROPERTIES LABELS "unit;multihost" TIMEOUT 60
  ENVIRONMENT "NADC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
