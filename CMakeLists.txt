cmake_minimum_required(VERSION 3.25)
project(wos VERSION 0.1.0 LANGUAGES CXX)

# wos: humanoid motion generation in a world of stairs (Cipriano et al., RAS 2023).
# Modules (dependencies point one way):
#   core <- terrain <- planning ; core <- qp <- gait ; core <- control ;
#   sim (the only module that links MuJoCo) ; perception ; terrain, perception <- import ; viz ;
#   pipeline wires them ; apps/wos.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(WOS_WERROR "Treat compiler warnings as errors" ON)
option(WOS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(WOS_BUILD_TESTS "Build the test suite" ON)
option(WOS_BUILD_BENCH "Build the benchmarks" ON)
option(WOS_FUZZ "Build only the file readers and their libFuzzer targets (clang; scripts/fuzz)"
       OFF)

include(cmake/WosHelpers.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(mujoco REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
# Terrain import (src/import): height-map PNGs, GeoTIFF, meshes.
find_package(PNG REQUIRED)
find_package(GDAL REQUIRED)
find_package(assimp REQUIRED)

# Every module that exists is built; a module is src/<name>/CMakeLists.txt.
set(WOS_MODULES core terrain planning qp gait control sim perception import viz pipeline)
if(WOS_FUZZ)
  # The readers of user files only, instrumented for libFuzzer, ASan and UBSan.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "WOS_FUZZ needs clang (CXX=clang++)")
  endif()
  set(WOS_MODULES core terrain planning)
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  foreach(module IN LISTS WOS_MODULES)
    add_subdirectory(src/${module})
  endforeach()
  add_subdirectory(tests/fuzz)
  return()
endif()
foreach(module IN LISTS WOS_MODULES)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${module}/CMakeLists.txt)
    add_subdirectory(src/${module})
  endif()
endforeach()

add_subdirectory(apps/wos)
include(cmake/WosPackaging.cmake)

if(WOS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests/support)
  foreach(module IN LISTS WOS_MODULES ITEMS apps)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/${module}/CMakeLists.txt)
      add_subdirectory(tests/${module})
    endif()
  endforeach()
endif()

if(WOS_BUILD_BENCH AND NOT WOS_SANITIZE)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
