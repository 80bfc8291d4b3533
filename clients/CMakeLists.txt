find_package(CLI11 REQUIRED)
add_executable(nadc main.cpp scenario_options.cpp run_outputs.cpp fleet_outputs.cpp fig4_plot.cpp sim_command.cpp scenario_command.cpp)
target_link_libraries(nadc PRIVATE nadc_config nadc_outputs nadc_mujoco_plant CLI11::CLI11 nadc_warnings)
target_sources(nadc PRIVATE plot_command.cpp)  # nadc plot
target_sources(nadc PRIVATE mc_command.cpp monte_carlo_runner.cpp monte_carlo_outputs.cpp)  # nadc mc
if(NADC_WITH_DDS)
  target_sources(nadc PRIVATE up_command.cpp child_processes.cpp run_recorder.cpp)
  target_link_libraries(nadc PRIVATE nadc_dds)
  # The observability commands (topics, echo, hz, record, health, inject, plan).
  target_sources(nadc PRIVATE dds_client.cpp topic_catalog.cpp topics_command.cpp echo_command.cpp
                              hz_command.cpp record_command.cpp trace_assembler.cpp health_command.cpp
                              inject_command.cpp plan_command.cpp estop_command.cpp)
  target_compile_definitions(nadc PRIVATE NADC_WITH_DDS)
endif()
