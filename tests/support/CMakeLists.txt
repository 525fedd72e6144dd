# Helpers shared by the tests of several modules (header-only): temporary files, PNG pixel access,
# running the `wos` binary.
add_library(wos_test_support INTERFACE)
target_include_directories(wos_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
