wos_add_test(test_perception SOURCES test_mapping.cpp test_gaze_localization.cpp DEPS wos::perception)
