if(TARGET wos_sim)
  wos_add_test(test_sim
    SOURCES test_scene.cpp test_kinematic_model.cpp test_standing.cpp test_render.cpp
    DEPS wos::sim)
endif()
