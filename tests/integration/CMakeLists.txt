# Real processes over real Cyclone DDS on loopback (label "integration").
add_executable(integration_tests platoon_run_test.cpp profile_injection_test.cpp
               process_support.cpp)
target_link_libraries(integration_tests PRIVATE platoon::launcher platoon::core Boost::headers
                      nlohmann_json::nlohmann_json GTest::gtest_main platoon::warnings)
target_compile_definitions(integration_tests PRIVATE
  PLATOON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PLATOON_BIN_DIR="$<TARGET_FILE_DIR:platoon>")
add_dependencies(integration_tests platoon channel-emulator vehicle-agent)
gtest_discover_tests(integration_tests TEST_PREFIX "integration." PROPERTIES LABELS integration DISCOVERY_TIMEOUT 60
                     TIMEOUT 600)
