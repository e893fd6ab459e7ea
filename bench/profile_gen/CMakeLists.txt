# Wall time of profile-gen's full calibration and full profile grid (issue 8).
# Run by hand, with a Release build: build/<dir>/bin/bench-profile-gen
add_executable(bench-profile-gen bench_profile_gen.cpp)
target_link_libraries(bench-profile-gen PRIVATE platoon::sidelink CLI11::CLI11 fmt::fmt
                      platoon::warnings)
