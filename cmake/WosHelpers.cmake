# Shared compile settings for every wos target.
add_library(wos_warnings INTERFACE)
target_compile_options(wos_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
                                              -Wold-style-cast -Wcast-align -Woverloaded-virtual)
if(WOS_WERROR)
  target_compile_options(wos_warnings INTERFACE -Werror)
endif()
if(WOS_SANITIZE)
  target_compile_options(wos_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                -fno-sanitize-recover=undefined)
  target_link_options(wos_warnings INTERFACE -fsanitize=address,undefined)
endif()

# wos_add_module(NAME SOURCES... DEPS ...): one static library per module, target wos_<NAME>,
# alias wos::<NAME>, public headers in include/wos/<NAME>/.
function(wos_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(wos_${name} STATIC ${ARG_SOURCES})
  add_library(wos::${name} ALIAS wos_${name})
  target_include_directories(wos_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(wos_${name} PUBLIC ${ARG_DEPS} PRIVATE wos_warnings ${ARG_PRIVATE_DEPS})
  set_target_properties(wos_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# wos_add_test(NAME SOURCES... DEPS ...): one GoogleTest executable registered with CTest.
function(wos_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main GTest::gmock
                                        wos_warnings)
  target_compile_definitions(${name} PRIVATE WOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT
                       "WOS_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endfunction()
