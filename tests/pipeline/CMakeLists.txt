if(TARGET wos_pipeline)
  wos_add_test(test_pipeline
    SOURCES test_walk_loop.cpp test_swing_margin.cpp test_zmp_compensation.cpp
            test_step_schedule.cpp test_walk_quality.cpp test_run_outputs.cpp
    DEPS wos::pipeline wos_test_alloc wos_test_support)
  # Whole walks (up a step, turning, a scenario from a planned path): several seconds each, so
  # labelled "slow" (the sanitizer pass of scripts/test skips them with -LE slow).
  if(NOT WOS_SANITIZE)  # the sanitizer pass of scripts/test skips "slow": not built there
  add_executable(test_pipeline_slow test_walks_slow.cpp ../planning/plan_checker.cpp)
  target_link_libraries(test_pipeline_slow PRIVATE wos::pipeline GTest::gtest GTest::gtest_main
                                                   wos_test_support wos_warnings)
  target_compile_definitions(test_pipeline_slow PRIVATE WOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_pipeline_slow DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow TIMEOUT 600
                       ENVIRONMENT "WOS_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
  endif()
  # The on-line case (paper Sec. 4): the gait hand-over and planner.csv (fast), and whole on-line
  # walks with the camera, the mapper and the sensor-based planner (tens of seconds: "slow").
  wos_add_test(test_online SOURCES test_online_replan.cpp DEPS wos::pipeline wos_test_support)
  if(NOT WOS_SANITIZE)
  add_executable(test_online_slow test_online_walk.cpp)
  target_link_libraries(test_online_slow PRIVATE wos::pipeline GTest::gtest GTest::gtest_main
                                                 nlohmann_json::nlohmann_json wos_test_support
                                                 wos_warnings)
  gtest_discover_tests(test_online_slow DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow TIMEOUT 600
                       ENVIRONMENT "WOS_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
  endif()
endif()
