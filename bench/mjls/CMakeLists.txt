# Performance targets of the MJLS engine (issue 3). Run by hand, with a
# Release build:  build/<dir>/bin/bench_mjls
add_executable(bench_mjls bench_mjls.cpp)
target_link_libraries(bench_mjls PRIVATE platoon::analyzer benchmark::benchmark platoon::warnings)
