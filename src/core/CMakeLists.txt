wos_add_module(core
  SOURCES error.cpp yaml_reader.cpp swing_trajectory.cpp footstep_plan.cpp
  DEPS Eigen3::Eigen yaml-cpp)
