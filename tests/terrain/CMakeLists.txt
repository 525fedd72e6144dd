wos_add_test(test_terrain
  SOURCES test_elevation_map.cpp test_clearance_map.cpp test_scenario.cpp test_map_io.cpp
  DEPS wos::terrain wos_test_support)
