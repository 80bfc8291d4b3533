# nadc-monitor: health rules of core over DDS, HealthStatus, HTTP /healthz and /metrics.
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_path(HTTPLIB_INCLUDE_DIR httplib.h REQUIRED)
find_library(HTTPLIB_LIBRARY cpp-httplib REQUIRED)  # Debian's libcpp-httplib-dev (split build)

# The snapshot and its renderings (Prometheus text, /healthz JSON): no DDS, unit-tested.
add_library(nadc_monitor_view STATIC monitor_view.cpp)
target_include_directories(nadc_monitor_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nadc_monitor_view PUBLIC nadc_core PRIVATE nlohmann_json::nlohmann_json
                      nadc_warnings)

add_library(nadc_monitor_http STATIC http_endpoint.cpp)
target_include_directories(nadc_monitor_http PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${HTTPLIB_INCLUDE_DIR})
target_link_libraries(nadc_monitor_http PUBLIC nadc_monitor_view ${HTTPLIB_LIBRARY}
                      Threads::Threads PRIVATE nadc_warnings)

add_executable(nadc-monitor main.cpp monitor_app.cpp)
target_link_libraries(nadc-monitor PRIVATE nadc_dds nadc_monitor_http nadc_warnings)
