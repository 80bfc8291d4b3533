# DDS-Security tests (ctest label "security"): the secure deployment mode of deploy/security/
# with the real service executables and a probe participant (nadc-test-probe match), each test
# on the harness tests/support/lib.sh: inside a private network namespace (needs unshare, i.e.
# root or user namespaces).
#   cmake --build build --target security_tests && (cd build && ctest -L security)
if(NOT NADC_WITH_DDS)
  return()
endif()

# Everything the security tests start.
add_custom_target(security_tests DEPENDS nadc-test-probe nadc-plant nadc-controller nadc-planner
                                         nadc-monitor)

# nadc_security_test(NAME SCRIPT TIMEOUT): one script, run by bash; a script that starts DDS
# participants re-executes itself in a private network namespace first (tests/support/lib.sh).
function(nadc_security_test name script timeout)
  add_test(NAME ${name} COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/${script})
  set_tests_properties(
    ${name}
    PROPERTIES LABELS security
               TIMEOUT ${timeout}
               ENVIRONMENT "NADC_BIN_DIR=${CMAKE_BINARY_DIR}/bin;NADC_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endfunction()

nadc_security_test(security_fastdds_has_security_plugins fastdds_plugins_test.sh 60)
# 174 s measured at load 20 (openssl key generation at nice 0; the script now runs at -10)
nadc_security_test(security_pki_separate_cas pki_test.sh 240)
nadc_security_test(security_authorised_system authorised_system_test.sh 240)
nadc_security_test(security_unauthenticated_participant unauthenticated_test.sh 240)
nadc_security_test(security_foreign_ca foreign_ca_test.sh 240)
nadc_security_test(security_tampered_permissions tampered_permissions_test.sh 240)
nadc_security_test(security_expired_certificate expired_certificate_test.sh 240)
nadc_security_test(security_wrong_direction_grant wrong_direction_test.sh 240)
nadc_security_test(security_traffic_encrypted traffic_encrypted_test.sh 120)
