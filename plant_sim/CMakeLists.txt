# The plant's logic (no DDS: tests/app links it) and the DDS service around it.
add_library(nadc_plant_loop STATIC plant_claim.cpp plant_loop.cpp)
target_include_directories(nadc_plant_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(nadc_plant_loop PUBLIC nadc_core PRIVATE nadc_mujoco_plant nadc_warnings)

add_executable(nadc-plant main.cpp plant_app.cpp)
target_link_libraries(nadc-plant PRIVATE nadc_plant_loop nadc_dds nadc_warnings)
