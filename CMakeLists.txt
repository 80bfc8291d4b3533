cmake_minimum_required(VERSION 3.25)
project(nadc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(NADC_WITH_DDS "Build the IDL types, the services and the DDS clients" ON)
option(NADC_WITH_TESTS "Build the tests" ON)
option(NADC_WITH_BENCH "Build the benchmarks" ON)
option(NADC_NATIVE "Tune for this CPU (-march=native)" OFF)
option(NADC_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(NADC_WERROR "Treat warnings as errors (ON in CI: the ci presets, scripts/test.sh with CI=true)"
       OFF)

# Compiler cache: ccache (scripts/packages.txt) unless a launcher is given. Paths below the
# source tree hash as relative (CCACHE_BASEDIR, CCACHE_NOHASHDIR), so a fresh clone in another
# folder reuses what an earlier build compiled. scripts/test.sh and run.sh keep the cache
# outside the clone (scripts/ccache_env.sh); on 2 cores the main build is 10 minutes of CI and
# the sanitizer build 9.
find_program(NADC_CCACHE ccache)
if(NADC_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR}
                                  CCACHE_NOHASHDIR=1 ${NADC_CCACHE})
endif()

# Every nadc target links nadc_warnings (generated IDL code does not: it is not ours to fix).
add_library(nadc_warnings INTERFACE)
target_compile_options(nadc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                                               -Wnon-virtual-dtor -Wcast-align)
if(NADC_WERROR)
  target_compile_options(nadc_warnings INTERFACE -Werror)
  # GCC 12's -Wrestrict fires on "[" + std::string at -O2/-O3 inside libstdc++ (GCC bug
  # 105329; core/record/src/metrics.cpp): still shown, but not an error.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(nadc_warnings INTERFACE -Wno-error=restrict)
  endif()
endif()
if(NADC_NATIVE)
  target_compile_options(nadc_warnings INTERFACE -march=native)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_subdirectory(core)
# The MuJoCo plant engine and the engine factory: used by nadc sim (clients) as well as by
# nadc-plant, so it is built with or without DDS.
add_subdirectory(plant_sim/mujoco)
add_subdirectory(services/common)
if(NADC_WITH_DDS)
  add_subdirectory(idl)
  add_subdirectory(services)
  add_subdirectory(plant_sim)
endif()
add_subdirectory(clients)
if(NADC_WITH_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(NADC_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
if(NADC_WITH_BENCH)
  add_subdirectory(bench)
endif()
