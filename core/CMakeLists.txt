add_library(nadc_core
  src/controller_checkpoint.cpp
  src/crc32.cpp
  src/disturbance.cpp
  src/dynamic_controller.cpp
  src/health_rules.cpp
  src/failsafe.cpp
  src/kalman_tuner.cpp
  src/kinematic_controller.cpp
  src/metrics.cpp
  src/period_stats.cpp
  src/plant.cpp
  src/rbf_network.cpp
  src/robot_model.cpp
  src/robot_simulator.cpp
  src/scenario.cpp
  src/scenario_keys.cpp
  src/simulation.cpp
  src/trace.cpp
  src/trajectory.cpp
  src/waypoint_trajectory.cpp)
target_include_directories(nadc_core PUBLIC include)
target_link_libraries(nadc_core PUBLIC Eigen3::Eigen PRIVATE nadc_warnings)
