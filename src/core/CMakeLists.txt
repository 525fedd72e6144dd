wos_add_module(core
  SOURCES data_directory.cpp error.cpp output_file.cpp yaml_reader.cpp swing_trajectory.cpp footstep_plan.cpp
  DEPS Eigen3::Eigen yaml-cpp)
target_compile_definitions(wos_core PRIVATE WOS_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
