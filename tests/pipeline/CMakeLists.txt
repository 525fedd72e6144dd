if(TARGET wos_pipeline)
  wos_add_test(test_pipeline
    SOURCES test_walk_loop.cpp test_swing_margin.cpp alloc_counter.cpp
    DEPS wos::pipeline)
  # Whole walks (up a step, turning, a scenario from a planned path): several seconds each, so
  # labelled "slow" (the sanitizer pass of scripts/test skips them with -LE slow).
  add_executable(test_pipeline_slow test_walks_slow.cpp ../planning/plan_checker.cpp)
  target_link_libraries(test_pipeline_slow PRIVATE wos::pipeline GTest::gtest GTest::gtest_main
                                                   wos_warnings)
  target_compile_definitions(test_pipeline_slow PRIVATE WOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_pipeline_slow DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow TIMEOUT 300
                       ENVIRONMENT "WOS_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endif()
