if(TARGET wos_sim)
  wos_add_test(test_sim
    SOURCES test_scene.cpp test_kinematic_model.cpp test_standing.cpp test_render.cpp
    DEPS wos::sim)
  # The depth camera and moving obstacles; its own executable because it counts allocations
  # (alloc_counter replaces the global operator new).
  wos_add_test(test_depth_sensor
    SOURCES test_depth_sensor.cpp ${PROJECT_SOURCE_DIR}/tests/pipeline/alloc_counter.cpp
    DEPS wos::sim wos::perception)
  target_include_directories(test_depth_sensor PRIVATE ${PROJECT_SOURCE_DIR}/tests/pipeline)
endif()
