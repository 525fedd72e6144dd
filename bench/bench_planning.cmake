# Google Benchmarks of the planning module (R1 / R3 checks, nearest-vertex search, iterations).
if(TARGET wos_planning)
  add_executable(bench_planning ${CMAKE_CURRENT_LIST_DIR}/bench_planning.cpp)
  target_link_libraries(bench_planning PRIVATE wos::planning benchmark::benchmark wos_warnings)
  target_compile_definitions(bench_planning PRIVATE WOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
