wos_add_module(gait
  SOURCES gait_params.cpp prediction_model.cpp moving_box.cpp support_region.cpp gait_generator.cpp step_adjustment.cpp
  DEPS Eigen3::Eigen wos::core wos::qp)
