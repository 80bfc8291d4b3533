find_package(yaml-cpp REQUIRED)

# nadc's default scenario file, built in (scenario_file.hpp, defaultScenarioYaml): configure
# again when it changes.
set(nadc_default_scenario "${PROJECT_SOURCE_DIR}/deploy/scenarios/nadc.yaml")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${nadc_default_scenario}")
file(READ "${nadc_default_scenario}" NADC_DEFAULT_SCENARIO_YAML)
if(NADC_DEFAULT_SCENARIO_YAML MATCHES "\\)nadc_yaml\"")
  message(FATAL_ERROR "${nadc_default_scenario} holds the raw-string delimiter ')nadc_yaml\"'")
endif()
configure_file(src/default_scenario.cpp.in "${CMAKE_CURRENT_BINARY_DIR}/default_scenario.cpp"
               @ONLY)

# Configuration shared by services and clients (no DDS).
add_library(nadc_config src/scenario_file.cpp "${CMAKE_CURRENT_BINARY_DIR}/default_scenario.cpp")
target_include_directories(nadc_config PUBLIC include)
target_link_libraries(nadc_config PUBLIC nadc_core PRIVATE yaml-cpp nadc_warnings)

# Run outputs: trace CSV, metrics JSON.
find_package(nlohmann_json REQUIRED)
add_library(nadc_outputs src/trace_csv.cpp src/metrics_json.cpp)
target_include_directories(nadc_outputs PUBLIC include)
target_link_libraries(nadc_outputs PUBLIC nadc_core nlohmann_json::nlohmann_json
                      PRIVATE nadc_warnings)
