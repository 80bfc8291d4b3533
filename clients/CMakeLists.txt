find_package(CLI11 REQUIRED)
add_executable(nadc main.cpp scenario_options.cpp run_outputs.cpp fig4_plot.cpp sim_command.cpp)
target_link_libraries(nadc PRIVATE nadc_config nadc_outputs CLI11::CLI11 nadc_warnings)
