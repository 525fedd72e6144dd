wos_add_module(planning
  SOURCES primitive_catalogue.cpp planner_parameters.cpp feasibility.cpp footstep_tree.cpp selection_index.cpp reachable_region.cpp step_lower_bound.cpp
          footstep_planner.cpp sensor_based_planner.cpp astar_planner.cpp plan_io.cpp benchmark.cpp planner_factory.cpp
  DEPS wos::terrain nlohmann_json::nlohmann_json
  PRIVATE_DEPS fmt::fmt)
