# The pure library, one target per concern, each with its own include folder
# (include as "nadc/<concern>/<file>.hpp"). Dependencies point downwards only:
#   base ← robot, reference, health ← control ← record ← scenario
# Eigen and the standard library are all they use (tests/checks/core_includes.sh).

# nadc_core_library(NAME [SOURCES src…] DEPS dep…)
function(nadc_core_library concern)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  set(target nadc_${concern})
  if(ARG_SOURCES)
    add_library(${target} ${ARG_SOURCES})
    target_include_directories(${target} PUBLIC ${concern}/include)
    target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE nadc_warnings)
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${concern}/include)
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
  endif()
endfunction()

# Fixed-size types, angle wrapping, finiteness checks, seeded random streams, number text.
nadc_core_library(base DEPS Eigen3::Eigen)
# The robot: parameters, model (1)–(7), RK4 plant, actuator saturation, disturbances, sampling.
nadc_core_library(robot DEPS nadc_base SOURCES
  robot/src/actuator.cpp
  robot/src/disturbance.cpp
  robot/src/plant.cpp
  robot/src/plant_engine.cpp
  robot/src/robot_model.cpp
  robot/src/robot_simulator.cpp)
# What the robot is to track: reference points, analytic trajectories, waypoint paths.
nadc_core_library(reference DEPS nadc_base SOURCES
  reference/src/active_plan.cpp
  reference/src/plan_clock.cpp
  reference/src/plan_spec.cpp
  reference/src/plan_transition.cpp
  reference/src/trajectory.cpp
  reference/src/waypoint_trajectory.cpp)
# The laws: RBF network (12)–(14), Kalman tuner (23)–(28), Kanayama (29)–(31), (32)/(34).
nadc_core_library(control DEPS nadc_robot nadc_reference SOURCES
  control/src/cautious_law.cpp
  control/src/dynamic_controller.cpp
  control/src/kalman_tuner.cpp
  control/src/kinematic_controller.cpp
  control/src/rbf_network.cpp)
# Health rules, period statistics, the command gate (every torque the plant applies).
nadc_core_library(health DEPS nadc_base SOURCES
  health/src/command_gate.cpp
  health/src/health_rules.cpp
  health/src/period_stats.cpp)
# What a run leaves: trace rows, metrics, estimator checkpoints, CRC-32; statistics of runs.
nadc_core_library(record DEPS nadc_control SOURCES
  record/src/controller_checkpoint.cpp
  record/src/crc32.cpp
  record/src/metrics.cpp
  record/src/run_figures.cpp
  record/src/statistics.cpp
  record/src/trace.cpp)
# The parameter schema, its validation, the in-process closed loop, randomised scenarios.
nadc_core_library(scenario DEPS nadc_control nadc_health nadc_record SOURCES
  scenario/src/health_replay.cpp
  scenario/src/monte_carlo.cpp
  scenario/src/robot_set.cpp
  scenario/src/scenario.cpp
  scenario/src/scenario_keys.cpp
  scenario/src/simulation.cpp)

# Everything above, for the services, clients and tests.
add_library(nadc_core INTERFACE)
target_link_libraries(nadc_core INTERFACE nadc_scenario)
