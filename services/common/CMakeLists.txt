find_package(yaml-cpp REQUIRED)

# Configuration shared by services and clients (no DDS).
add_library(nadc_config src/scenario_file.cpp)
target_include_directories(nadc_config PUBLIC include)
target_link_libraries(nadc_config PUBLIC nadc_core PRIVATE yaml-cpp nadc_warnings)

# Run outputs: trace CSV, metrics JSON.
find_package(nlohmann_json REQUIRED)
add_library(nadc_outputs src/trace_csv.cpp src/metrics_json.cpp)
target_include_directories(nadc_outputs PUBLIC include)
target_link_libraries(nadc_outputs PUBLIC nadc_core nlohmann_json::nlohmann_json
                      PRIVATE nadc_warnings)
