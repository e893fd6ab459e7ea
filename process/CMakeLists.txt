# platoon::process: what every process of the project shares, DDS or not:
# the exit codes, the stop-signal flag, real-time scheduling of a thread, CLI
# parsing with the finite-number checks, and OptionTable, the one typed
# description of a process's options that its CLI and whoever starts it
# (launcher, compose generator) both use.
add_library(platoon_process STATIC src/stop_signal.cpp src/cli.cpp src/option_table.cpp
  src/scheduling.cpp)
target_include_directories(platoon_process PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(platoon_process
  PUBLIC platoon::core_base CLI11::CLI11 fmt::fmt
  PRIVATE spdlog::spdlog platoon::warnings)
add_library(platoon::process ALIAS platoon_process)
