add_executable(bench_perception ${CMAKE_CURRENT_LIST_DIR}/bench_perception.cpp)
target_link_libraries(bench_perception PRIVATE wos::perception benchmark::benchmark wos_warnings)
