# Helpers shared by the tests of several modules (header-only): temporary files, PNG pixel access,
# running the `wos` binary.
add_library(wos_test_support INTERFACE)
target_include_directories(wos_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
# The allocation counter: replaces the global operator new, so only test executables that check
# that a code path allocates nothing link it.
add_library(wos_test_alloc STATIC wos_test_alloc.cpp)
target_include_directories(wos_test_alloc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(wos_test_alloc PRIVATE wos_warnings)
