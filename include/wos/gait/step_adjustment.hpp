#pragma once
/// @file step_adjustment.hpp
/// Footstep position adaptation of IS-MPC for disturbances (the feasibility-aware follow-up of the
/// paper's gait generation): when the measured divergent component of motion (DCM,
/// p_u = p_c + p_c'/eta, Eq. 11) has left the one IS-MPC generated, the stability constraint
/// (Eq. 14) can no longer be met with the ZMP inside the planned moving boxes, and the landing
/// footstep of the step in progress moves instead. The displacement solves Eq. (14) for that
/// footstep: the ZMP keeps its planned course and is shifted by the displacement while the box
/// rests on the moved footstep (its double support in, the next single support), so
///   e = e^{-eta tau} (1 - e^{-eta T_d}) Delta,
/// e the DCM error now, tau the time left to the touch-down, T_d the dwell on the moved footstep.
/// The displacement is then restricted to footholds that stay feasible (R1 on the landing patch,
/// the reach of the legs), which the caller decides (a map is not this module's business).

#include <string>

#include "wos/core/types.hpp"

namespace wos::gait {

/// When and how far a landing may move.
struct StepAdjustmentSettings {
  /// The landing moves when the DCM error beyond what the support foot's ankle can take (the
  /// CoP's reach from the sole centre, scaled by ankleShare) exceeds this [m].
  double trigger = 0.005;
  double ankleShare = 1.0;  ///< fraction of the CoP's reach left to the ankle [-]
  /// No new displacement once the single support has less than this left [s] (the swing foot
  /// could not get there smoothly; with 0.12 s, late moves turned pushes near the touch-down
  /// that the early touch-down alone survives into falls: docs/benchmarks.md, 2026-12-22).
  double minRemaining = 0.25;
  double maxShift = 0.25;  ///< bound on the landing's displacement from the plan's footstep [m]
  double minUpdate =
      0.005;  ///< a new displacement smaller than this from the current one is ignored [m]
  /// The landing's reach from the support foot, in the support sole's frame (x forward, y toward
  /// the swing foot's side) [m].
  double reachBack = 0.15;     ///< largest step backward
  double reachForward = 0.30;  ///< largest step forward
  double minWidth = 0.16;      ///< closest the sole centres come sideways (no crossing)
  double maxWidth = 0.36;      ///< widest step sideways
  int searchSteps = 10;        ///< shrink steps of the search for a feasible displacement
  /// Timing adaptation: where no feasible landing takes the whole error, the touch-down comes
  /// sooner (less time to diverge), down to minSwingLeft after now.
  bool adaptTiming = true;
  double minSwingLeft = 0.3;  ///< the shortest time left to an advanced touch-down [s]
  double timingStep = 0.02;   ///< the search's step in the time left [s]
  /// The rest of the swing runs at most this much faster than planned [-] (the plan's single
  /// supports are already retimed to the joints' speed limits).
  double maxSpeedUp = 1.5;
  double captureTolerance = 0.01;  ///< a landing this close to the desired one takes it all [m]
  /// Timing adaptation the other way: the part of the error no landing takes, pointing away from
  /// where the plan's ZMP goes next (towards the support foot's outer side, where the swing foot
  /// cannot step without crossing over), is taken by a later touch-down, the support foot
  /// carrying the ZMP for longer (by at most maxDelay per step, in as many moves as the error
  /// grows; 0: never).
  double maxDelay = 0.8;  ///< the most a step's touch-down is put off in all [s]

  /// An empty string if the settings are usable, else what is wrong.
  std::string validate() const;
};

/// The landing displacement that cancels the DCM error `dcmError` [m] with `remaining` [s] of
/// single support left and a dwell of `dwell` [s] on the moved footstep (Eq. 14 solved for the
/// footstep, see the file comment); eta [1/s] of Eq. (10).
Vec2 landingShiftForDcmError(const Vec2& dcmError, double remaining, double dwell, double eta);

/// True if a displacement `shift` of the landing (from the plan's footstep) is in reach of the
/// support foot: `landing` the planned landing, `support` the support foot, both footsteps. The
/// reach is widened to hold the planned landing itself (shift 0 is always in reach).
bool landingInReach(const Footstep& landing, const Vec2& shift, const Footstep& support,
                    const StepAdjustmentSettings& s);

/// `shift` with the landing brought into the reach of the support foot (landingInReach), axis by
/// axis in the support sole's frame.
Vec2 clampToReach(const Footstep& landing, const Vec2& shift, const Footstep& support,
                  const StepAdjustmentSettings& s);

/// The feasible displacement nearest to `desired` along it: `desired` bounded by maxShift, then
/// shrunk towards `current` (the displacement in force, feasible) in searchSteps steps until
/// `feasible(shift)` (a callable taking a const Vec2&) holds; `current` if none does.
/// Allocation-free.
template <typename Feasible>
Vec2 feasibleLandingShift(const Vec2& desired, const Vec2& current, Feasible&& feasible,
                          const StepAdjustmentSettings& s) {
  Vec2 target = desired;
  const double n = target.norm();
  if (n > s.maxShift) target *= s.maxShift / n;
  for (int k = 0; k < s.searchSteps; ++k) {
    const double a = 1.0 - static_cast<double>(k) / s.searchSteps;
    const Vec2 candidate = current + a * (target - current);
    if (feasible(static_cast<const Vec2&>(candidate))) return candidate;
  }
  return current;
}

}  // namespace wos::gait
