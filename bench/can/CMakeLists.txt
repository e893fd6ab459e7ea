add_executable(bench-can bench_can.cpp)
target_link_libraries(bench-can PRIVATE platoon::gateway platoon::dds platoon::warnings)
