platoon_unit_test(launcher_tests SOURCES child_process_test.cpp LIBS platoon::launcher)
