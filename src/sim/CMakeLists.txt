# The only module that links MuJoCo.
if(TARGET mujoco::mujoco)
  wos_add_module(sim
    SOURCES mujoco_handles.cpp scene.cpp simulation.cpp mujoco_kinematic_model.cpp
            simulator_state_estimator.cpp standing.cpp gravity_compensation.cpp
            offscreen_renderer.cpp depth_sensor.cpp centroidal_momentum.cpp robot_sensors.cpp
            replay_model.cpp robot_model.cpp urdf_model.cpp
    DEPS wos::terrain wos::control
    # Private: no file outside src/sim and tests/sim can include mujoco.h (MuJoCo's types are
    # opaque in the sim headers).
    PRIVATE_DEPS mujoco::mujoco tinyxml2::tinyxml2 fmt::fmt PkgConfig::CAIRO OpenGL::EGL OpenGL::OpenGL)
endif()
