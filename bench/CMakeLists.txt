add_subdirectory(mjls)
add_subdirectory(platoon)
add_subdirectory(can)
