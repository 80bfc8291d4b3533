# The middle tier (ctest label "app"): the services' application logic in-process with fake
# I/O — no DDS, no processes. The logic libraries exist when the services are built.
if(NOT TARGET nadc_plant_loop OR NOT TARGET nadc_controller_core)
  return()
endif()
find_package(GTest REQUIRED)
include(GoogleTest)

# nadc_app_test(NAME SOURCES src... LIBS lib...)
function(nadc_app_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main nadc_warnings)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES LABELS app TIMEOUT 120)
endfunction()

nadc_app_test(plant_loop_test SOURCES plant_loop_test.cpp LIBS nadc_plant_loop)
nadc_app_test(plant_claim_test SOURCES plant_claim_test.cpp LIBS nadc_plant_loop)
nadc_app_test(controller_core_test SOURCES controller_core_test.cpp LIBS nadc_controller_core
              nadc_plant_loop)
