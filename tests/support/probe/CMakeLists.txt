# nadc-test-probe: the one DDS probe of the script tests (tests/support/lib.sh; probe.hpp).
add_executable(nadc-test-probe main.cpp common.cpp watch.cpp raw.cpp rogue.cpp flood.cpp
                               match.cpp send.cpp)
target_link_libraries(nadc-test-probe PRIVATE nadc_dds nadc_warnings)
