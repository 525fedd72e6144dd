if(TARGET wos_sim)
  wos_add_test(test_sim
    SOURCES test_scene.cpp test_kinematic_model.cpp test_standing.cpp test_render.cpp
            test_robot_model.cpp
    DEPS wos::sim mujoco::mujoco wos_test_support)
  # The depth camera and moving obstacles; its own executable because it counts allocations
  # (wos_test_alloc replaces the global operator new).
  wos_add_test(test_depth_sensor SOURCES test_depth_sensor.cpp
    DEPS wos::sim wos::perception mujoco::mujoco wos_test_alloc wos_test_support)
  # The proprioceptive sensors (IMU, encoders, foot force/torque); its own executable because it
  # counts allocations.
  wos_add_test(test_robot_sensors SOURCES test_robot_sensors.cpp
    DEPS wos::sim mujoco::mujoco wos_test_alloc wos_test_support)
endif()
