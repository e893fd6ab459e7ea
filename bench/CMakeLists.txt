add_subdirectory(mjls)
add_subdirectory(platoon)
add_subdirectory(can)
add_subdirectory(profile_gen)
