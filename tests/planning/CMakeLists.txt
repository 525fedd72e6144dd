wos_add_test(test_planning SOURCES test_planning.cpp test_footholds.cpp test_step_lower_bound.cpp
                           plan_checker.cpp DEPS wos::planning
             wos_test_support)
# PlannerParameters.DocsTableIsTheGeneratedOne reads docs/planner.md of this source tree.
target_compile_definitions(test_planning PRIVATE WOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Statistical runs on the scenario files: long, label "slow" (skipped by the sanitizer pass).
# Not built by the sanitizer pass (scripts/test), which skips the "slow" label.
if(NOT WOS_SANITIZE)
add_executable(test_planning_slow test_planning_slow.cpp plan_checker.cpp)
target_link_libraries(test_planning_slow PRIVATE wos::planning GTest::gtest GTest::gtest_main
                                                 wos_warnings)
target_compile_definitions(test_planning_slow PRIVATE WOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# One CTest entry per statistical case, so that `ctest -j` runs them side by side.
gtest_discover_tests(test_planning_slow DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow TIMEOUT 600
                     ENVIRONMENT "WOS_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endif()

# The sensor-based planner (Sec. 4.3); the long walks on the scenario files are "slow".
wos_add_test(test_sensor_based_planner SOURCES test_sensor_based_planner.cpp plan_checker.cpp
             DEPS wos::planning)
if(NOT WOS_SANITIZE)
add_executable(test_sensor_based_planner_slow test_sensor_based_planner_slow.cpp plan_checker.cpp)
target_link_libraries(test_sensor_based_planner_slow PRIVATE wos::planning GTest::gtest
                                                             GTest::gtest_main wos_warnings)
target_compile_definitions(test_sensor_based_planner_slow PRIVATE
                                                          WOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_sensor_based_planner_slow DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow
                     TIMEOUT 900 ENVIRONMENT "WOS_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endif()
