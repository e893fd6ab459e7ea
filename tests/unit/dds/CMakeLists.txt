platoon_unit_test(dds_tests SOURCES dds_wrapper_test.cpp LIBS platoon::dds)
