# PLATOON_FUZZ: a separate clang build for the libFuzzer targets of tests/fuzz.
# Every target is compiled with libFuzzer coverage instrumentation, ASan and
# UBSan (UBSan aborts: a report is a crash the fuzzer sees); the fuzz
# executables link the libFuzzer runtime. tests/fuzz/run_fuzz.sh configures
# and runs this build; the main (g++) build leaves PLATOON_FUZZ off.
option(PLATOON_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only)" OFF)

if(PLATOON_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PLATOON_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++), "
                        "not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  if(PLATOON_BUILD_TESTS)
    message(FATAL_ERROR "PLATOON_FUZZ is a build of its own: configure it with "
                        "-DPLATOON_BUILD_TESTS=OFF (tests/fuzz/run_fuzz.sh does)")
  endif()
  set(PLATOON_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=all)
  add_compile_options(-fsanitize=fuzzer-no-link ${PLATOON_FUZZ_SANITIZERS}
                      -fno-omit-frame-pointer -g)
  add_link_options(${PLATOON_FUZZ_SANITIZERS})
  # The fuzz executables themselves (they add -fsanitize=fuzzer to their link;
  # the libraries they link are defined later, which CMake resolves at
  # generate time).
  add_subdirectory("${PROJECT_SOURCE_DIR}/tests/fuzz" "${PROJECT_BINARY_DIR}/tests/fuzz")
endif()
