# The importers; plans on the imported worlds are checked by the planning tests' independent
# plan checker (tests/planning/plan_checker.cpp).
wos_add_test(test_import
  SOURCES test_heightmap.cpp test_cloud.cpp test_mesh.cpp test_geotiff.cpp
          ${PROJECT_SOURCE_DIR}/tests/planning/plan_checker.cpp
  DEPS wos::import wos::planning wos_test_support PNG::PNG GDAL::GDAL)
target_include_directories(test_import PRIVATE ${PROJECT_SOURCE_DIR}/tests/planning)
