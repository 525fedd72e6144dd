wos_add_test(test_core SOURCES test_angles.cpp test_yaml_reader.cpp test_swing_trajectory.cpp
             test_output_file.cpp test_data_directory.cpp test_robot_profile.cpp
             DEPS wos::core wos_test_support)
