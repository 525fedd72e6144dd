if(TARGET wos_sim AND TARGET wos_gait AND TARGET wos_planning AND TARGET wos_viz
   AND TARGET wos_perception)
  wos_add_module(pipeline
    SOURCES walk_loop.cpp walk_log.cpp walk.cpp run_outputs.cpp swing_margin.cpp online_walk.cpp
            zmp_compensation.cpp
            step_schedule.cpp walk_quality.cpp replay.cpp
    DEPS wos::sim wos::gait wos::control wos::terrain wos::planning wos::viz wos::perception
    PRIVATE_DEPS fmt::fmt nlohmann_json::nlohmann_json)
endif()
