#pragma once
/// @file step_schedule.hpp
/// The state of the step sequence being executed (paper Sec. 3.1): where each foot stands (its
/// anchor), which step of the plan begins next and when, and the step in progress with its swing
/// trajectory re-based to lift off from the anchor. One value type shared by the closed loop
/// (WalkLoop::controlStep, feet re-anchored to their measured touch-down poses) and by the
/// roll-out of the multi-body ZMP compensation (WalkLoop::planZmpCompensation, feet landing on
/// the plan), so that both execute the same bookkeeping and the same foot references.
/// Allocation-free: advance() and footReferences() touch only the schedule and their arguments.

#include <array>
#include <cstddef>
#include <utility>
#include <vector>

#include "wos/control/whole_body_ik.hpp"
#include "wos/core/footstep_plan.hpp"
#include "wos/pipeline/swing_margin.hpp"

namespace wos::pipeline {

/// The step sequence being executed: anchors, the next step and the step in progress.
struct StepSchedule {
  /// Tolerance of the step events against the control clock [s] (well below a control step).
  static constexpr double kEventTolerance = 1e-6;

  /// Where each foot (0 left, 1 right) stands: the pose it was re-anchored to at its last
  /// touch-down (initially the plan's stance f^1, f^2) [m, rad].
  std::array<Footstep, 2> anchor{};
  std::size_t nextStep = 0;    ///< index of the next step of the plan to begin (steps begun)
  double nextStepStart = 0.0;  ///< when it begins; the end of the last step once all began [s]
  bool swinging = false;       ///< a step's single support is in progress
  SwingTrajectory swing;       ///< the step in progress (from = anchor of the swing foot)
  double swingStart = 0.0;     ///< its start [s]
  /// Height profile of the step in progress, an element of the profiles passed to advance()
  /// (nullptr: the trajectory's own z).
  const SwingHeightProfile* profile = nullptr;
  /// Landing adaptation of the step in progress (gait/step_adjustment.hpp): the swing foot's
  /// horizontal displacement from its trajectory goes from shiftFrom (rate shiftRateFrom) at
  /// shiftStart to shiftTo at shiftEnd along a quintic (zero acceleration at both ends, at rest at
  /// the end), and stays there [m, m/s, s]. Zero at every lift-off.
  Vec2 shiftFrom = Vec2::Zero();
  Vec2 shiftRateFrom = Vec2::Zero();  ///< see shiftFrom [m/s]
  Vec2 shiftTo = Vec2::Zero();        ///< see shiftFrom [m]
  double shiftStart = 0.0;            ///< see shiftFrom [s]
  double shiftEnd = 0.0;              ///< see shiftFrom [s]
  /// Timing adaptation of the step in progress: its trajectory's own time at `t` is
  /// warpLocal + (t - warpStart) warpRate (t - swingStart until a touch-down is advanced) [s].
  double warpStart = 0.0;
  double warpLocal = 0.0;  ///< see warpStart [s]
  double warpRate = 1.0;   ///< see warpStart [-]

  /// The landing rule of the roll-out: the foot lands exactly on the planned footstep f^(j+2).
  struct PlannedLanding {
    /// The step's planned landing footstep.
    Footstep operator()(const SwingTrajectory& step) const { return step.to; }
  };

  /// The schedule at rest in the initial stance of `plan` (f^1, f^2 anchored where planned), its
  /// first step beginning at `firstStepTime` + t_s^1 [s]. Throws std::invalid_argument if the
  /// plan has no stance.
  static StepSchedule atStance(const FootstepPlan& plan, double firstStepTime);

  /// Index of `foot` in anchor (0 left, 1 right).
  static std::size_t side(Foot foot) { return foot == Foot::Left ? 0 : 1; }

  /// Element `step` of `profiles`, or nullptr if it is empty (the trajectory's own z).
  static const SwingHeightProfile* profileOf(const std::vector<SwingHeightProfile>& profiles,
                                             std::size_t step) {
    return profiles[step].z.empty() ? nullptr : &profiles[step];
  }

  /// The step in progress's own time at `t`: t - swingStart, unless its touch-down was advanced
  /// [s].
  double swingTime(double t) const { return warpLocal + (t - warpStart) * warpRate; }
  /// When the step in progress touches down [s].
  double touchdownTime() const {
    return warpStart + (swing.singleSupportDuration - warpLocal) / warpRate;
  }
  /// Advances the touch-down of the step in progress to `touchdown` (in (t, touchdownTime()]),
  /// from `t` on: the rest of its trajectory runs faster (continuous position, velocities scaled
  /// by the speed-up), and the next step begins as much earlier [s].
  void advanceTouchdown(double t, double touchdown);
  /// Delays the touch-down of the step in progress to `touchdown` (after touchdownTime(), which
  /// must be after `t`), from `t` on: the rest of its trajectory runs slower, and the next step
  /// begins as much later [s].
  void delayTouchdown(double t, double touchdown);

  /// The touch-down of the step in progress moves to `touchdown` [s] from `t` on (either way).
  void retimeTouchdown(double t, double touchdown);

  /// True if the step in progress has reached its touch-down (end of single support) at `t` [s].
  bool touchdownDue(double t) const {
    return swinging && swingTime(t) >= swing.singleSupportDuration - kEventTolerance;
  }

  /// The step events at time `t` [s], in order: the touch-down of the step in progress (the
  /// landed foot re-anchored to `landing(swing)`, a Footstep: the measured pose in the closed
  /// loop, PlannedLanding in the roll-out), then the lift-off of the next step of `plan` if it is
  /// due (its trajectory re-based on the swing foot's anchor; `profiles` holds one height profile
  /// per step of `plan`; nextStepStart becomes `firstStepTime` + `timeShift` + the t_s of the
  /// step after it, all [s]). `landing` is called at most once, only at a touch-down.
  template <typename Landing>
  void advance(double t, const FootstepPlan& plan, const std::vector<SwingHeightProfile>& profiles,
               double firstStepTime, double timeShift, Landing&& landing) {
    if (touchdownDue(t)) touchDown(landing(std::as_const(swing)));
    liftOff(t, plan, profiles, firstStepTime, timeShift);
  }

  /// Ends the step in progress, re-anchoring its swing foot to `landed` (position [m], yaw [rad]).
  void touchDown(const Footstep& landed);

  /// Begins the next step of `plan` if none is in progress and its start is due at `t` [s]
  /// (see advance()); returns true if it did.
  bool liftOff(double t, const FootstepPlan& plan, const std::vector<SwingHeightProfile>& profiles,
               double firstStepTime, double timeShift);

  /// Re-points `profile` at the step in progress in `profiles` (after that vector was rebuilt or
  /// moved, e.g. by WalkLoop::replacePlan); nothing if no step has begun.
  void rebindProfile(const std::vector<SwingHeightProfile>& profiles) {
    if (nextStep > 0) profile = profileOf(profiles, nextStep - 1);
  }

  /// The swing foot's displacement from its trajectory at `t` [s] and its rate [m, m/s].
  void landingShiftAt(double t, Vec2& shift, Vec2& rate) const;
  /// Moves the landing of the step in progress by `shift` [m] from the plan's footstep, the swing
  /// foot getting there smoothly from its present displacement between `t` and `end` [s].
  void shiftLanding(double t, const Vec2& shift, double end);
  /// The landing of the step in progress: its planned footstep f^(j+2) moved by shiftTo.
  Footstep landing() const {
    Footstep f = swing.to;
    f.position.head<2>() += shiftTo;
    return f;
  }

  /// Fills ref.left and ref.right at time `t` [s]: the swing foot follows the step's trajectory
  /// (z and its rate from the height profile if there is one), a foot on the ground holds its
  /// anchor. Returns the swing foot's reference inside `ref`, or nullptr in double support.
  const control::FootReference* footReferences(double t, control::IkReference& ref) const;
};

}  // namespace wos::pipeline
