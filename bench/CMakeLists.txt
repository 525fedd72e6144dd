# Google Benchmark executables; each bench/<name>.cmake adds one (so modules stay independent).
file(GLOB WOS_BENCH_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(f IN LISTS WOS_BENCH_FILES)
  include(${f})
endforeach()
