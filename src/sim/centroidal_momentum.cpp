#include "wos/sim/centroidal_momentum.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>

namespace wos::sim {

CentroidalMomentum::CentroidalMomentum(const mjModel* model, const RobotLayout& layout)
    : model_(model), rootBody_(layout.rootBody), data_(makeData(model)) {}

void CentroidalMomentum::compute(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  mjData* d = data_.get();
  std::copy(q.data(), q.data() + model_->nq, d->qpos);
  std::copy(v.data(), v.data() + model_->nv, d->qvel);
  // subtree_angmom needs the positions (mj_kinematics, mj_comPos) and the bodies' velocities
  // (mj_comVel) of this state.
  mj_kinematics(model_, d);
  mj_comPos(model_, d);
  mj_comVel(model_, d);
  mj_subtreeVel(model_, d);
}

Vec3 CentroidalMomentum::com() const {
  const mjtNum* c = data_->subtree_com + 3 * rootBody_;
  return {c[0], c[1], c[2]};
}

Vec3 CentroidalMomentum::angularMomentum() const {
  const mjtNum* l = data_->subtree_angmom + 3 * rootBody_;
  return {l[0], l[1], l[2]};
}

}  // namespace wos::sim
