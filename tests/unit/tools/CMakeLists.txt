# Unit tests of tools/derive-profiles and of the committed profiles/ it writes.
platoon_unit_test(derive_profiles_tests
  SOURCES
    test_derivation.cpp
    test_profile_files.cpp
  LIBS platoon_profile_derivation)
# The regeneration test also runs the tool itself.
add_dependencies(derive_profiles_tests derive-profiles)
target_compile_definitions(derive_profiles_tests PRIVATE
  DERIVE_PROFILES_EXE="$<TARGET_FILE:derive-profiles>")
