platoon_unit_test(process_tests SOURCES test_cli_checks.cpp test_option_table.cpp test_scheduling.cpp
                  LIBS platoon::process)
