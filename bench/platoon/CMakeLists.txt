add_executable(bench-platoon bench_platoon.cpp)
target_link_libraries(bench-platoon PRIVATE platoon::launcher platoon::dds CLI11::CLI11
                      nlohmann_json::nlohmann_json platoon::warnings)
target_compile_definitions(bench-platoon PRIVATE PLATOON_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(bench-platoon platoon channel-emulator vehicle-agent)
