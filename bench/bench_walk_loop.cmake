if(TARGET wos_pipeline)
  add_executable(bench_walk_loop ${CMAKE_CURRENT_LIST_DIR}/bench_walk_loop.cpp)
  target_link_libraries(bench_walk_loop PRIVATE wos::pipeline wos::planning nlohmann_json::nlohmann_json
                                                benchmark::benchmark wos_warnings)
  target_compile_definitions(bench_walk_loop PRIVATE WOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
