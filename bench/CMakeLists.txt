add_subdirectory(mjls)
add_subdirectory(platoon)
