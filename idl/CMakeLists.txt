# DDS topic types: fastddsgen runs at build time; the generated code lives in the build tree.
find_program(FASTDDSGEN fastddsgen REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

set(NADC_IDL_FILES robot_state reference wheel_torque diagnostics health_status disturbance
                   plan_request gate_request gate_status)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/gen)
set(gen_sources)
foreach(name IN LISTS NADC_IDL_FILES)
  set(outputs ${gen_dir}/${name}.h ${gen_dir}/${name}.cxx ${gen_dir}/${name}PubSubTypes.h
              ${gen_dir}/${name}PubSubTypes.cxx)
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir}
    COMMAND ${FASTDDSGEN} -replace -d ${gen_dir} ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl
            > ${gen_dir}/${name}.log
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND gen_sources ${gen_dir}/${name}.cxx ${gen_dir}/${name}PubSubTypes.cxx)
endforeach()

# Generated code is compiled without nadc_warnings (it is not ours to fix).
add_library(nadc_idl STATIC ${gen_sources})
target_include_directories(nadc_idl SYSTEM PUBLIC ${gen_dir})
target_link_libraries(nadc_idl PUBLIC fastrtps fastcdr)
set_target_properties(nadc_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)
