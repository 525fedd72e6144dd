# The importers; plans on the imported worlds are checked by the planning tests' independent
# plan checker (tests/planning/plan_checker.cpp).
wos_add_test(test_import
  SOURCES test_heightmap.cpp test_cloud.cpp test_mesh.cpp test_geotiff.cpp
          ${PROJECT_SOURCE_DIR}/tests/planning/plan_checker.cpp
  DEPS wos::import wos::planning wos_test_support PNG::PNG GDAL::GDAL)
target_include_directories(test_import PRIVATE ${PROJECT_SOURCE_DIR}/tests/planning)
# The test worlds as files (docs/terrain.md "Importing terrain"): write_import_worlds DIR.
add_executable(write_import_worlds write_import_worlds.cpp)
target_link_libraries(write_import_worlds PRIVATE wos::perception PNG::PNG wos_warnings)
target_compile_definitions(write_import_worlds PRIVATE WOS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
