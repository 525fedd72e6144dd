wos_add_test(test_terrain
  SOURCES test_elevation_map.cpp test_clearance_map.cpp test_scenario.cpp
  DEPS wos::terrain)
