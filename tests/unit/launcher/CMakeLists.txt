platoon_unit_test(launcher_tests SOURCES test_child_process.cpp test_recorder_matches.cpp
                  test_install_layout.cpp test_process_usage.cpp LIBS platoon::launcher)
platoon_unit_test(launcher_cli_tests SOURCES test_cli_pieces.cpp test_child_argv.cpp test_compose_file.cpp
                  LIBS platoon::launcher)
