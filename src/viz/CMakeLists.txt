wos_add_module(viz
  SOURCES colormap.cpp map_painter.cpp drawable.cpp chart.cpp figure.cpp gait_figure.cpp
  DEPS wos::terrain wos::gait PkgConfig::CAIRO
  PRIVATE_DEPS fmt::fmt)
