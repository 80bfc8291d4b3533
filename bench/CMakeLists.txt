find_package(benchmark REQUIRED)
add_executable(nadc-bench-core core_bench.cpp)
target_link_libraries(nadc-bench-core PRIVATE nadc_core benchmark::benchmark nadc_warnings)
