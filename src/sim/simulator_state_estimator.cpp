#include "wos/sim/simulator_state_estimator.hpp"

#include <mujoco/mujoco.h>

namespace wos::sim {

SimulatorStateEstimator::SimulatorStateEstimator(const Simulation& sim)
    : sim_(sim), kinematics_(sim.model(), sim.layout()), comJacobian_(3, sim.model()->nv) {}

void SimulatorStateEstimator::estimate(control::RobotStateEstimate& out) {
  const mjModel* m = sim_.model();
  const mjData* d = sim_.data();
  out.time = d->time;
  if (out.q.size() != m->nq) out.q.resize(m->nq);
  if (out.v.size() != m->nv) out.v.resize(m->nv);
  std::copy(d->qpos, d->qpos + m->nq, out.q.data());
  std::copy(d->qvel, d->qvel + m->nv, out.v.data());
  kinematics_.setConfiguration(out.q);
  out.com = kinematics_.com();
  kinematics_.comJacobian(comJacobian_);
  out.comVelocity.noalias() = comJacobian_ * out.v;
}

}  // namespace wos::sim
