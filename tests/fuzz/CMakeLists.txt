# libFuzzer targets (clang, -DWOS_FUZZ=ON; scripts/fuzz builds and runs them): the file readers
# that take user input. Each links the fuzzer's main; the libraries are instrumented by the
# top-level flags of the fuzz build.
foreach(target IN ITEMS fuzz_scenario fuzz_plan fuzz_planner_parameters fuzz_map fuzz_robot_profile)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE wos::planning wos::terrain wos::core wos_warnings
                                          nlohmann_json::nlohmann_json)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
# The robot model loader: src/sim/robot_model.cpp needs tinyxml2 and core only (not MuJoCo, which
# the fuzz build does not instrument), so it is compiled into its target directly.
add_executable(fuzz_robot_model fuzz_robot_model.cpp ${PROJECT_SOURCE_DIR}/src/sim/robot_model.cpp)
target_include_directories(fuzz_robot_model PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(fuzz_robot_model PRIVATE wos::core tinyxml2::tinyxml2 wos_warnings)
target_compile_options(fuzz_robot_model PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_robot_model PRIVATE -fsanitize=fuzzer)
# The point-cloud and height-map readers of src/import (`wos import`): their sources need core,
# terrain and libpng only (not GDAL, assimp or the perception module), so they are compiled into
# the target directly.
add_executable(fuzz_point_cloud fuzz_point_cloud.cpp ${PROJECT_SOURCE_DIR}/src/import/cloud_io.cpp
                                ${PROJECT_SOURCE_DIR}/src/import/heightmap.cpp
                                ${PROJECT_SOURCE_DIR}/src/import/raster.cpp)
target_include_directories(fuzz_point_cloud PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(fuzz_point_cloud PRIVATE wos::terrain wos::core PNG::PNG fmt::fmt yaml-cpp
                                               wos_warnings)
target_compile_options(fuzz_point_cloud PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_point_cloud PRIVATE -fsanitize=fuzzer)
