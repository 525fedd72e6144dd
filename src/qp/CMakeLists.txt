wos_add_module(qp
  SOURCES banded_cholesky.cpp banded_qp.cpp dual_active_set.cpp
  DEPS Eigen3::Eigen wos::core)
