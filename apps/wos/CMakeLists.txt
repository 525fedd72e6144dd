# The `wos` command line. Each cmd_*.cpp registers one subcommand.
file(GLOB WOS_CMD_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
# What the benchmark subcommands share and the parts of `wos bench robustness` that need no
# simulation (tested by tests/apps/test_robustness.cpp).
add_library(wos_bench_support STATIC bench_common.cpp robustness.cpp parallel_runs.cpp)
target_include_directories(wos_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wos_bench_support PUBLIC wos::pipeline wos::planning wos::viz
                                               nlohmann_json::nlohmann_json fmt::fmt
                                        PRIVATE wos_warnings)
add_executable(wos main.cpp bench_walk.cpp bench_robustness.cpp loop_options.cpp ${WOS_CMD_SOURCES})
target_include_directories(wos PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wos PRIVATE wos_bench_support wos_warnings CLI11::CLI11 spdlog::spdlog
                                  fmt::fmt)
foreach(module IN LISTS WOS_MODULES)
  if(TARGET wos_${module})
    target_link_libraries(wos PRIVATE wos::${module})
  endif()
endforeach()
set_target_properties(wos PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
