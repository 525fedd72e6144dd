wos_add_module(perception
  SOURCES depth_camera.cpp elevation_mapper.cpp heightfield_raycast.cpp localization.cpp gaze.cpp
  DEPS wos::terrain)
