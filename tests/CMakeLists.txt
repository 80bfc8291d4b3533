
if(NADC_WITH_DDS)
  add_subdirectory(integration)
endif()
