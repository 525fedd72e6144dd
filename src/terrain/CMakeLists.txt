wos_add_module(terrain
  SOURCES elevation_map.cpp clearance_map.cpp scenario.cpp map_io.cpp
  DEPS wos::core
  PRIVATE_DEPS fmt::fmt nlohmann_json::nlohmann_json)
