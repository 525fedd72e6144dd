wos_add_module(terrain
  SOURCES elevation_map.cpp clearance_map.cpp scenario.cpp
  DEPS wos::core
  PRIVATE_DEPS fmt::fmt)
