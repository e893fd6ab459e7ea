platoon_unit_test(dds_tests SOURCES dds_wrapper_test.cpp cli_checks_test.cpp LIBS platoon::dds)
