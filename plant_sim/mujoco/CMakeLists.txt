# The robot in MuJoCo (README.md here): a plant engine outside the pure core, and the one
# factory that selects the engine of plant.engine. Debian's libmujoco-dev 2.2.2 ships a CMake
# config that needs libqhull-dev and OpenGL's headers only for its own include path; nadc
# needs neither (no rendering), so the header and the library are found directly.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
find_library(MUJOCO_LIBRARY NAMES mujoco REQUIRED)
add_library(nadc_mujoco_lib INTERFACE)
target_include_directories(nadc_mujoco_lib SYSTEM INTERFACE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(nadc_mujoco_lib INTERFACE ${MUJOCO_LIBRARY})

add_library(nadc_mujoco_plant STATIC src/mjcf_contract.cpp src/mujoco_plant.cpp
                                     src/plant_engine_factory.cpp src/robot_mjcf.cpp)
target_include_directories(nadc_mujoco_plant PUBLIC include)
target_link_libraries(nadc_mujoco_plant PUBLIC nadc_core PRIVATE nadc_mujoco_lib nadc_warnings)
