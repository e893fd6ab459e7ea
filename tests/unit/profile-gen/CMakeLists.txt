# Unit tests of profile-gen (platoon::sidelink) and of the committed profiles/
# it writes. The whole folder runs in well under a minute on one core; the
# full calibration and the full grid are benchmarks (bench/profile_gen).
platoon_unit_test(profile_gen_tests
  SOURCES
    test_radio.cpp
    test_scheduler.cpp
    test_simulator.cpp
    test_profiles.cpp
    test_cli.cpp
  LIBS platoon::sidelink platoon::core nlohmann_json::nlohmann_json Boost::headers)
# The CLI and regeneration tests run the tool itself.
add_dependencies(profile_gen_tests profile-gen)
target_compile_definitions(profile_gen_tests PRIVATE
  PROFILE_GEN_EXE="$<TARGET_FILE:profile-gen>")
