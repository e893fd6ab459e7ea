# derive-profiles: writes profiles/*.textproto, the default IPG loss profiles
# derived from published PDR figures (see profiles/README.md). The derivation
# is a library so the unit tests can check it and regenerate the files.
add_library(platoon_profile_derivation STATIC
  derivation.cpp
  profile_files.cpp)
target_include_directories(platoon_profile_derivation PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(platoon_profile_derivation
  PUBLIC Eigen3::Eigen platoon::proto
  PRIVATE platoon::warnings fmt::fmt)
add_library(platoon::profile_derivation ALIAS platoon_profile_derivation)

add_executable(derive-profiles main.cpp)
target_link_libraries(derive-profiles PRIVATE platoon_profile_derivation CLI11::CLI11 fmt::fmt
                      platoon::warnings)
