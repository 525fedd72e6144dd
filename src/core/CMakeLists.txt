wos_add_module(core
  SOURCES data_directory.cpp error.cpp output_file.cpp yaml_reader.cpp swing_trajectory.cpp footstep_plan.cpp
          robot_profile.cpp
          json_file.cpp
  DEPS Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json)
target_compile_definitions(wos_core PRIVATE WOS_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
