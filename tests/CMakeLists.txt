
if(NADC_WITH_DDS)
  add_subdirectory(integration)
endif()
add_subdirectory(unit/health)
add_subdirectory(fault)
