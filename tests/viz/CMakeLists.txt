wos_add_test(test_viz
  SOURCES test_colormap.cpp test_map_painter.cpp test_scenarios.cpp test_chart.cpp
  DEPS wos::viz wos_test_support)
