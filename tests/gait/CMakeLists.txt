# test_gait also reads the planner's bundled plans (plan.json) of the five scenarios.
wos_add_test(test_gait SOURCES test_prediction_model.cpp test_gait_generator.cpp test_step_adjustment.cpp
             DEPS wos::gait wos::planning)
wos_add_test(test_gait_qp SOURCES test_gait_qp.cpp DEPS wos::gait wos_test_alglib)
wos_add_test(test_gait_alloc SOURCES test_gait_alloc.cpp DEPS wos::gait wos_test_alloc)
wos_add_test(test_gait_figure SOURCES test_gait_figure.cpp DEPS wos::gait wos::viz wos_test_support)
