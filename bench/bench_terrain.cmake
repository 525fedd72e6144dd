add_executable(bench_terrain ${CMAKE_CURRENT_LIST_DIR}/bench_terrain.cpp)
target_link_libraries(bench_terrain PRIVATE wos::terrain benchmark::benchmark wos_warnings)
target_compile_definitions(bench_terrain PRIVATE WOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
