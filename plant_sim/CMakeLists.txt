add_executable(nadc-plant main.cpp plant_app.cpp)
target_link_libraries(nadc-plant PRIVATE nadc_dds nadc_warnings)
