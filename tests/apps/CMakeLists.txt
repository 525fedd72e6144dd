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
