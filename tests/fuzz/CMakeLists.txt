# libFuzzer targets (clang preset, NADC_FUZZ=ON). ctest label "fuzz": bounded runs from the
# committed corpus; a crash input found later is added to corpus/<target>/ as a seed.
set(NADC_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz test runs in ctest")

function(nadc_fuzz_target name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} nadc_warnings)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set(work ${CMAKE_CURRENT_BINARY_DIR}/${name}_corpus)
  add_test(NAME ${name}
           COMMAND sh -c "mkdir -p '${work}' && exec '$<TARGET_FILE:${name}>' \
-max_total_time=${NADC_FUZZ_SECONDS} -rss_limit_mb=2048 -timeout=10 \
-artifact_prefix='${CMAKE_CURRENT_BINARY_DIR}/${name}-' '${work}' '${corpus}'")
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

nadc_fuzz_target(fuzz_scenario SOURCES fuzz_scenario.cpp LIBS nadc_config)
if(NADC_WITH_DDS)
  nadc_fuzz_target(fuzz_types SOURCES fuzz_types.cpp LIBS nadc_dds)
endif()

if(NADC_WITH_DDS)
  add_executable(nadc_make_type_seeds make_type_seeds.cpp)
  target_link_libraries(nadc_make_type_seeds PRIVATE nadc_dds)
endif()
