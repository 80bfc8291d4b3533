# The DDS services and what they share (services/common/src/dds).
find_package(fastrtps REQUIRED)
find_package(fastcdr REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)

add_library(nadc_dds STATIC common/src/dds/participant.cpp common/src/dds/conversions.cpp
                            common/src/dds/shard_filter.cpp
                            common/src/dds/service.cpp common/src/dds/writer_id.cpp)
target_include_directories(nadc_dds PUBLIC common/include)
target_link_libraries(nadc_dds PUBLIC nadc_idl nadc_config nadc_core fastrtps fastcdr
                      spdlog::spdlog CLI11::CLI11 PRIVATE nadc_warnings)
target_compile_definitions(nadc_dds PRIVATE NADC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The controller's logic and checkpoints (no DDS: tests/app links it), and its DDS service.
add_library(nadc_controller_core STATIC controller/controller_core.cpp controller/worker_pool.cpp
                                        controller/checkpoint_store.cpp)
target_include_directories(nadc_controller_core PUBLIC controller)
target_link_libraries(nadc_controller_core PUBLIC nadc_core spdlog::spdlog PRIVATE nadc_warnings)
add_executable(nadc-controller controller/main.cpp controller/controller_app.cpp)
target_link_libraries(nadc-controller PRIVATE nadc_controller_core nadc_dds nadc_warnings)

add_executable(nadc-planner planner/main.cpp planner/planner_app.cpp)
target_link_libraries(nadc-planner PRIVATE nadc_dds nadc_warnings)

add_subdirectory(health_monitor)  # nadc-monitor and its libraries
