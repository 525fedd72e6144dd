# End-to-end tests of the `wos` command line: they run the built binary.
wos_add_test(test_cli_gait SOURCES test_cli_gait.cpp DEPS wos::viz wos_test_support)
add_dependencies(test_cli_gait wos)
target_compile_definitions(test_cli_gait PRIVATE WOS_BINARY="$<TARGET_FILE:wos>")
wos_add_test(test_cli_plan SOURCES test_cli_plan.cpp DEPS wos::viz wos_test_support)
add_dependencies(test_cli_plan wos)
target_compile_definitions(test_cli_plan PRIVATE WOS_BINARY="$<TARGET_FILE:wos>")
wos_add_test(test_cli_bench SOURCES test_cli_bench.cpp DEPS wos_test_support nlohmann_json::nlohmann_json)
add_dependencies(test_cli_bench wos)
target_compile_definitions(test_cli_bench PRIVATE WOS_BINARY="$<TARGET_FILE:wos>")
# The parts of `wos bench robustness` that need no simulation (links the bench support library).
wos_add_test(test_robustness SOURCES test_robustness.cpp DEPS wos_bench_support wos_test_support)
wos_add_test(test_cli_bad_input SOURCES test_cli_bad_input.cpp DEPS wos_test_support nlohmann_json::nlohmann_json)
add_dependencies(test_cli_bad_input wos)
target_compile_definitions(test_cli_bad_input PRIVATE WOS_BINARY="$<TARGET_FILE:wos>")
# `cmake --install` and the .deb, run from outside the checkout (not in the sanitizer build).
if(NOT WOS_SANITIZE)
  add_test(NAME Install.InstalledWosWalksRodFromOutsideTheCheckout
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_BINARY_DIR}/install_test)
  set_tests_properties(Install.InstalledWosWalksRodFromOutsideTheCheckout PROPERTIES
                       LABELS slow DEPENDS wos TIMEOUT 600)
endif()
# A campaign in shards with GNU parallel (-S :, this host), merged (not in the sanitizer build).
if(NOT WOS_SANITIZE)
  add_test(NAME Campaign.ShardsWithGnuParallelMergeIntoOneCampaign
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/campaign_test.sh $<TARGET_FILE:wos>
                   ${PROJECT_SOURCE_DIR}/data ${PROJECT_BINARY_DIR}/campaign_test)
  set_tests_properties(Campaign.ShardsWithGnuParallelMergeIntoOneCampaign PROPERTIES
                       LABELS slow TIMEOUT 600)
endif()
# `wos view`: replays loaded in headless Chromium (a walk, a plan, an on-line walk); "slow", so
# not in the sanitizer pass (which skips that label and does not build it).
if(NOT WOS_SANITIZE)
  add_executable(test_view test_view.cpp)
  target_link_libraries(test_view PRIVATE wos_test_support nlohmann_json::nlohmann_json
                                          PkgConfig::CAIRO GTest::gtest GTest::gtest_main
                                          wos_warnings)
  target_compile_definitions(test_view PRIVATE WOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               WOS_BINARY="$<TARGET_FILE:wos>")
  add_dependencies(test_view wos)
  gtest_discover_tests(test_view DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow TIMEOUT 600
                       ENVIRONMENT "WOS_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endif()
# `wos import`: the test worlds of tests/import/import_worlds.hpp through the command line.
wos_add_test(test_cli_import SOURCES test_cli_import.cpp
             DEPS wos::perception wos::viz wos_test_support PNG::PNG)
target_include_directories(test_cli_import PRIVATE ${PROJECT_SOURCE_DIR}/tests/import)
add_dependencies(test_cli_import wos)
target_compile_definitions(test_cli_import PRIVATE WOS_BINARY="$<TARGET_FILE:wos>")
# The imported worlds walked in MuJoCo by `wos walk` (label "slow": not in the sanitizer pass).
if(NOT WOS_SANITIZE)
  add_executable(test_cli_import_walk test_cli_import_walk.cpp)
  target_link_libraries(test_cli_import_walk PRIVATE wos::perception wos::viz wos_test_support
                                                     nlohmann_json::nlohmann_json PNG::PNG
                                                     GTest::gtest GTest::gtest_main wos_warnings)
  target_include_directories(test_cli_import_walk PRIVATE ${PROJECT_SOURCE_DIR}/tests/import)
  target_compile_definitions(test_cli_import_walk PRIVATE WOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                          WOS_BINARY="$<TARGET_FILE:wos>")
  add_dependencies(test_cli_import_walk wos)
  gtest_discover_tests(test_cli_import_walk DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow
                       TIMEOUT 900 ENVIRONMENT "WOS_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endif()
