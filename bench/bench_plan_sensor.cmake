# Google Benchmarks of the sensor-based planner (Sec. 4.3): UpdateTree and InitializeTree cost.
if(TARGET wos_planning)
  add_executable(bench_plan_sensor ${CMAKE_CURRENT_LIST_DIR}/bench_plan_sensor.cpp)
  target_link_libraries(bench_plan_sensor PRIVATE wos::planning benchmark::benchmark wos_warnings)
  target_compile_definitions(bench_plan_sensor PRIVATE WOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
