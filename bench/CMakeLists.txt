find_package(benchmark REQUIRED)
add_executable(nadc-bench-core core_bench.cpp)
target_link_libraries(nadc-bench-core PRIVATE nadc_core benchmark::benchmark nadc_warnings)
# DDS benchmark (issue 3): `cmake --build build --target dds_bench` runs it in a private netns.
if(NADC_WITH_DDS)
  add_executable(nadc_dds_pingpong dds_pingpong.cpp)
  target_link_libraries(nadc_dds_pingpong PRIVATE nadc_dds nadc_warnings)
  add_custom_target(dds_bench
    COMMAND ${PROJECT_SOURCE_DIR}/tests/support/netns_run.sh sh
            ${CMAKE_CURRENT_SOURCE_DIR}/dds_bench.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
    DEPENDS nadc nadc-plant nadc-controller nadc-planner nadc-monitor nadc_dds_pingpong
    USES_TERMINAL)
  # Fleet benchmarks (issue 10): lockstep robot-steps per second, discovery, CPU, bytes and
  # memory for N = 1, 10, 100; realtime: what N = 100, 200 hold at 20 Hz for 60 s.
  add_custom_target(fleet_bench
    COMMAND ${PROJECT_SOURCE_DIR}/tests/support/netns_run.sh sh
            ${CMAKE_CURRENT_SOURCE_DIR}/fleet_bench.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
    DEPENDS nadc nadc-plant nadc-controller nadc-planner nadc-monitor
    USES_TERMINAL)
  add_custom_target(fleet_realtime_bench
    COMMAND ${PROJECT_SOURCE_DIR}/tests/support/netns_run.sh sh
            ${CMAKE_CURRENT_SOURCE_DIR}/fleet_realtime_bench.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
    DEPENDS nadc nadc-plant nadc-controller nadc-planner nadc-monitor
    USES_TERMINAL)
endif()
# The MuJoCo plant engine's step and interval (issue 12).
add_executable(nadc-bench-mujoco mujoco_bench.cpp)
target_link_libraries(nadc-bench-mujoco PRIVATE nadc_mujoco_plant benchmark::benchmark
                                                nadc_warnings)
# Monte Carlo benchmark (issue 13): 100 paired runs of the 180 s scenario, wall time.
add_custom_target(mc_bench
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/mc_bench.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
          ${PROJECT_SOURCE_DIR}
  DEPENDS nadc
  USES_TERMINAL)
