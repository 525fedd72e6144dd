wos_add_test(test_perception SOURCES test_mapping.cpp DEPS wos::perception)
