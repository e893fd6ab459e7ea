include(GoogleTest)

# platoon_unit_test(NAME SOURCES a.cpp b.cpp LIBS platoon::core)
# One executable per unit, every test case registered with ctest, label "unit".
function(platoon_unit_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock
                        platoon::warnings)
  target_compile_definitions(${name} PRIVATE
    PLATOON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} TEST_PREFIX "${name}." PROPERTIES LABELS unit
                       DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(unit)
add_subdirectory(integration)
add_subdirectory(vcan)
add_subdirectory(fuzz)
add_subdirectory(netns)
add_subdirectory(docker)
