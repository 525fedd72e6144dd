wos_add_module(viz
  SOURCES colormap.cpp map_painter.cpp
  DEPS wos::terrain PkgConfig::CAIRO
  PRIVATE_DEPS fmt::fmt)
