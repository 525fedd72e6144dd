#pragma once
/// @file gait_generator.hpp
/// 3D intrinsically stable MPC (IS-MPC) gait generation, paper Sec. 3.3. At each control step t_k
/// the generator solves the QP of Sec. 3.3.5 over the control horizon of C steps,
///   min sum_{i=1}^{C} |p_z'^{k+i-1}|^2 + beta |p_z^{k+i} - p_mc^{k+i}|^2
///   s.t. the stability constraint (14) with the anticipative tail (15),
///        the ZMP velocity constraint (16), |p_z'| <= v_max per axis (v_max from Prop. 2),
///        the ZMP position constraint (19) in the moving box of Eqs. (17)-(18),
/// applies the first ZMP velocity, integrates Eq. (10) exactly over delta and shifts the horizon.
/// Decision variables are the predicted ZMP positions (so the Hessian is tridiagonal per axis,
/// x and y being coupled only by the box rotation and z independent); the solver is the banded
/// dual active-set method of wos::qp, warm-started from the shifted previous active set. Nothing
/// is allocated after construction, in step() or in replacePlan() (within planCapacity).

#include <vector>

#include "wos/core/footstep_plan.hpp"
#include "wos/gait/gait_params.hpp"
#include "wos/gait/moving_box.hpp"
#include "wos/gait/prediction_model.hpp"
#include "wos/gait/support_region.hpp"
#include "wos/qp/dual_active_set.hpp"

namespace wos::gait {

/// The references sent to the kinematic controller at one control step t_k.
struct GaitSample {
  double t = 0.0;               ///< t_k [s]
  Vec3 com = Vec3::Zero();      ///< CoM position p_c [m]
  Vec3 comVel = Vec3::Zero();   ///< CoM velocity [m/s]
  Vec3 comAcc = Vec3::Zero();   ///< CoM acceleration, Eq. (10) [m/s^2]
  Vec3 zmp = Vec3::Zero();      ///< ZMP position p_z [m]
  Vec3 zmpVel = Vec3::Zero();   ///< ZMP velocity applied over [t_k, t_k + delta) [m/s]
  BoxPose box;                  ///< moving-box centre p_mc [m] and yaw theta_mc [rad]
  Foot swingFoot = Foot::Left;  ///< which foot the swing reference belongs to
  SwingSample swing;            ///< swing-foot reference (pose and velocities) from the plan
  bool singleSupport = false;   ///< true during a single-support phase
  qp::QpStatus qpStatus = qp::QpStatus::Optimal;  ///< outcome of this step's QP
  int qpIterations = 0;                           ///< active-set changes of this step's QP
  int qpActive = 0;                               ///< active inequality rows at its solution
  double qpSolveTime = 0.0;                       ///< wall time of the QP solve [s]
};

/// One step of the plan placed on the generator's clock.
struct TimedStep {
  SwingTrajectory swing;  ///< phi^j: the swing foot's path from f^j to f^(j+2)
  Footstep support;       ///< f^(j+1): the foot that supports during the step
  double start = 0.0;     ///< t_s^j on the generator's clock [s]
};

/// The IS-MPC gait generator.
class GaitGenerator {
 public:
  /// Starts at t = 0 in static equilibrium over the initial stance (f^1, f^2) of `plan`; the
  /// plan's first step begins after the initial double support (initialHold + initialShift).
  /// Throws std::invalid_argument if the plan or the parameters are invalid.
  explicit GaitGenerator(const FootstepPlan& plan, const GaitParams& params = {});

  /// One control step: builds and solves the QP at t_k, applies the first ZMP velocity,
  /// integrates, shifts. Returns the references at t_k (the state before the step).
  const GaitSample& step();

  /// Replaces the plan from `startTime` on [s] (>= time()), keeping the state: steps starting
  /// before it are kept, the new plan's step 1 starts at startTime. The new plan's initial stance
  /// should be the stance the robot will have then (the on-line case, every step).
  /// A plan of no steps is a rest over its stance (Fig. 17): if the box is on a foot at
  /// startTime (the kept steps led it on to a next step), it rests there for initialHold, while
  /// the DCM is brought back over that foot, then slides to the stance midpoint in initialShift.
  void replacePlan(const FootstepPlan& plan, double startTime);

  /// Footstep adaptation (gait/step_adjustment.hpp): moves the landing footstep f^(j+2) of the
  /// step whose single support is in progress at time() to `landing` [m] (same foot and yaw);
  /// the box follows it from the touch-down on, the later footsteps stay. Returns false (and
  /// changes nothing) outside a single support. Allocation-free.
  bool moveLanding(const Vec3& landing);
  /// Step timing adaptation: the single support in progress at time() ends at `touchdown` [s]
  /// (in (time(), its planned end]) instead, and every later step begins as much earlier; the box
  /// follows. Returns false (and changes nothing) outside a single support. Allocation-free.
  bool advanceTouchdown(double touchdown);
  /// Step timing adaptation the other way: the single support in progress ends at `touchdown`
  /// [s] (after its planned end) instead, and every later step begins as much later; the box rests
  /// on the support foot meanwhile. Returns false (and changes nothing) outside a single support.
  /// Allocation-free.
  bool delayTouchdown(double touchdown);
  /// Closes the loop on a measured state: the horizontal CoM position [m] and velocity [m/s] of
  /// the prediction model become these (the ZMP and the vertical motion keep their course).
  void resetCom(const Vec2& com, const Vec2& comVel);
  /// The landing footstep of the step whose single support is in progress, or nullptr.
  const Footstep* landingInProgress() const {
    const TimedStep* s = singleSupportStep();
    return s ? &s->swing.to : nullptr;
  }

  /// Current time t_k [s].
  double time() const { return static_cast<double>(k_) * params_.delta; }
  /// Current state (CoM, CoM velocity, ZMP).
  const LipState& state() const { return state_; }
  /// Time at which the first step of the current plan begins (end of the initial phase) [s].
  double firstStepTime() const { return firstStepTime_; }
  /// Time at which the moving box reaches the final stance [s].
  double restTime() const { return box_.endTime(); }
  /// The box plan's capture point at time t [s]: eta int_t^inf e^{-eta (tau - t)} p_mc(tau) dtau
  /// (Eq. 15 from t on), where the DCM must be at t for the ZMP to follow the box centres [m].
  Vec3 boxCapturePoint(double t) const { return box_.tailIntegral(t, t, params_.eta); }
  /// True once time() >= restTime() + settleDuration.
  bool finished() const { return time() >= restTime() + params_.settleDuration - 1e-9; }

  /// The parameters.
  const GaitParams& params() const { return params_; }
  /// v_max in use [m/s].
  double zmpVelocityLimit() const { return vmax_; }
  /// The moving-box time line.
  const MovingBox& movingBox() const { return box_; }
  /// The feet in contact at time t (t in the recent past or the future of the current plan).
  ContactSet contactsAt(double t) const;
  /// The swing-foot reference at time t and the foot it belongs to.
  SwingSample swingAt(double t, Foot* foot = nullptr, bool* singleSupport = nullptr) const;
  /// The last QP built (for inspection and tests).
  const qp::BandedQp& lastQp() const { return qp_; }
  /// Its solution.
  const qp::QpSolution& lastSolution() const { return sol_; }
  /// The stability row weights (Eq. 14).
  const StabilityConstraint& stabilityConstraint() const { return stability_; }

  /// Column of the predicted ZMP of axis a (0 x, 1 y, 2 z) at t_{k+i}, i = 1..C, in the QP.
  int column(int axis, int i) const { return axis * params_.horizon + (i - 1); }
  /// Rows of stage i in the QP: velocity x, y, z; box along, across the foot; box z.
  static constexpr int kRowsPerStage = 6;

 private:
  void appendPlan(const FootstepPlan& plan, double start);
  // The box time line of steps_[first..] (appended to the present line).
  void appendBox(std::size_t first);
  /// The box of a rest over the stance of `plan` (no steps) from `start` on (see replacePlan).
  void appendRest(const FootstepPlan& plan, double start);
  /// The single support in progress (there must be one) ends at `touchdown` [s]; later steps
  /// follow.
  bool retimeTouchdown(double touchdown);
  void buildQp();
  const TimedStep* stepAt(double t) const;
  // The step whose single support is in progress at time(), or nullptr.
  const TimedStep* singleSupportStep() const;

  GaitParams params_;
  double vmax_;
  StabilityConstraint stability_;
  MovingBox box_;
  std::vector<TimedStep> steps_;
  Stance initialStance_;
  double firstStepTime_ = 0.0;
  qp::BandedQp qp_;
  qp::DualActiveSetSolver solver_;
  qp::QpSolution sol_;
  std::vector<qp::RowState> shifted_;
  Eigen::VectorXd previous_;  ///< last optimal predicted ZMP (fallback if a QP fails)
  int sincePrevious_ = 0;     ///< control steps since previous_ was computed
  bool havePrevious_ = false;
  LipState state_;
  long k_ = 0;
  GaitSample sample_;
};

}  // namespace wos::gait
