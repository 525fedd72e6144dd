# The simulated head depth camera: time per capture in the Maze scene (MuJoCo ray casting).
if(TARGET wos_sim AND TARGET wos_perception)
  add_executable(bench_depth_sensor ${CMAKE_CURRENT_LIST_DIR}/bench_depth_sensor.cpp)
  target_link_libraries(bench_depth_sensor PRIVATE wos::sim wos::perception benchmark::benchmark
                                                   wos_warnings)
  target_compile_definitions(bench_depth_sensor PRIVATE WOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
