# Unit tests of the health rules (core) and of the monitor's pure parts (ctest label "unit").
find_package(GTest REQUIRED)
find_package(nlohmann_json REQUIRED)
include(GoogleTest)

add_executable(health_rules_test ../health_rules_test.cpp)
target_link_libraries(health_rules_test PRIVATE nadc_core GTest::gtest_main nadc_warnings)
gtest_discover_tests(health_rules_test DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit TIMEOUT 120)

if(TARGET nadc_monitor_view)  # built with the DDS services
add_executable(health_monitor_view_test ../health_monitor_view_test.cpp)
target_link_libraries(health_monitor_view_test PRIVATE nlohmann_json::nlohmann_json)
target_link_libraries(health_monitor_view_test PRIVATE nadc_monitor_view GTest::gtest_main
                      nadc_warnings)
gtest_discover_tests(health_monitor_view_test DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit
                     TIMEOUT 60)
endif()

# The checker of a live /metrics (dds tests).
add_executable(health_metrics_check ../health_metrics_check.cpp)
target_link_libraries(health_metrics_check PRIVATE nadc_warnings)


if(TARGET nadc_monitor_http)  # built with the DDS services
# The HTTP endpoint's binding (loopback only, port 0 or one it just bound: no DDS).
add_executable(health_http_endpoint_test http_endpoint_test.cpp)
target_link_libraries(health_http_endpoint_test PRIVATE nadc_monitor_http GTest::gtest_main
                      nadc_warnings)
gtest_discover_tests(health_http_endpoint_test DISCOVERY_MODE PRE_TEST PROPERTIES LABELS unit
                     TIMEOUT 60)
endif()
