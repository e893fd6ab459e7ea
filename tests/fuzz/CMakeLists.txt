# libFuzzer targets (see README.md here). Two roles:
# - in the fuzz build (PLATOON_FUZZ=ON, clang, added by cmake/Fuzz.cmake):
#   the fuzz_<name> executables and the target platoon_fuzzers that builds them;
# - in the normal build (added by tests/CMakeLists.txt): one ctest, labels
#   fuzz and unit, that runs run_fuzz.sh (its own clang build, then a short
#   bounded run of every fuzzer). The normal build compiles no fuzz code.

set(PLATOON_FUZZERS scenario profile trace can dbc)

if(PLATOON_FUZZ)
  add_custom_target(platoon_fuzzers)
  function(platoon_fuzzer name)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(platoon_fuzzers fuzz_${name})
  endfunction()
  platoon_fuzzer(scenario platoon::core)
  platoon_fuzzer(profile platoon::core)
  platoon_fuzzer(trace platoon::core)
  platoon_fuzzer(can platoon::can)
  platoon_fuzzer(dbc platoon::can)
else()
  find_program(PLATOON_CLANGXX clang++)
  if(NOT PLATOON_CLANGXX)
    message(STATUS "clang++ not found: the fuzz test is not registered")
    return()
  endif()
  add_test(NAME fuzz.short_run
           COMMAND "${PROJECT_SOURCE_DIR}/scripts/fault-table.sh" row
                   --out "${PLATOON_FAULT_TABLE_DIR}/fuzz.short_run.json"
                   --fault "fuzzed decoders: scenario, profile, trace, CAN codec, DBC"
                   --tried "libFuzzer, 15 s per target from the seed corpus, ASan + UBSan"
                   --outcome "no crash, no sanitizer report; earlier finds are regression tests"
                   --verdict "survived" --
                   "${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh"
                   --source "${PROJECT_SOURCE_DIR}"
                   --build "${PROJECT_BINARY_DIR}/fuzz-clang"
                   --seconds 15 --cmake "${CMAKE_COMMAND}")
  # The clang build is about half of it: keep the ctest away from the
  # preset's 600 s default only if the machine is very slow.
  set_tests_properties(fuzz.short_run PROPERTIES LABELS "fuzz;unit" TIMEOUT 900
                       RUN_SERIAL FALSE FIXTURES_SETUP fault_rows)
endif()
