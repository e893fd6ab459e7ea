# DDS Security (label "security"): real processes on real Cyclone DDS with the
# security plugins, on loopback, with a PKI made by scripts/make-pki.sh.
add_executable(security-probe security_probe.cpp)
target_link_libraries(security-probe PRIVATE platoon::dds platoon::warnings)

add_executable(security_tests test_security.cpp ../integration/process_support.cpp)
# The dashboard test reads its page's data with cpp-httplib's client.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(security_tests PRIVATE platoon::launcher platoon::gateway platoon::dds
                      PkgConfig::HTTPLIB GTest::gtest_main platoon::warnings)
target_compile_definitions(security_tests PRIVATE
  PLATOON_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PLATOON_BIN_DIR="$<TARGET_FILE_DIR:platoon>")
add_dependencies(security_tests platoon channel-emulator vehicle-agent can-gateway security-probe)
gtest_discover_tests(security_tests TEST_PREFIX "security." DISCOVERY_TIMEOUT 60
                     PROPERTIES LABELS security TIMEOUT 300)
