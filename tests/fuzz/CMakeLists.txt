# libFuzzer targets (clang, -DWOS_FUZZ=ON; scripts/fuzz builds and runs them): the file readers
# that take user input. Each links the fuzzer's main; the libraries are instrumented by the
# top-level flags of the fuzz build.
foreach(target IN ITEMS fuzz_scenario fuzz_plan fuzz_planner_parameters fuzz_map)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE wos::planning wos::terrain wos::core wos_warnings
                                          nlohmann_json::nlohmann_json)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
