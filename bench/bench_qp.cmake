# The IS-MPC QP solver and the whole 10 ms gait step (issue 4 targets: median < 50 us per QP).
add_executable(bench_qp ${CMAKE_CURRENT_LIST_DIR}/bench_qp.cpp)
target_include_directories(bench_qp PRIVATE ${PROJECT_SOURCE_DIR}/tests/gait)
target_link_libraries(bench_qp PRIVATE wos::gait benchmark::benchmark wos_warnings)
