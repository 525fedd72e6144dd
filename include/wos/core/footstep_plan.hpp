#pragma once
/// @file footstep_plan.hpp
/// A footstep plan P = {S_f, S_phi} of the paper (Sec. 3.1): the footsteps f^1..f^n (f^1 the
/// initial swing foot, f^2 the initial support foot) and the steps phi^1..phi^(n-2), phi^j taking
/// the foot from f^j to f^(j+2). Step j starts (single support begins) at t_s^j, with t_s^1 = 0 and
/// t_s^(j+1) = t_s^j + T_s^j.

#include <vector>

#include "wos/core/swing_trajectory.hpp"

namespace wos {

/// A timed footstep plan, the interface between footstep planning and gait generation.
struct FootstepPlan {
  std::vector<Footstep> footsteps;     ///< f^1..f^n (index 0 is f^1)
  std::vector<SwingTrajectory> steps;  ///< phi^1..phi^(n-2) (index 0 is phi^1)

  /// Number of steps n - 2 (0 for an empty or single-stance plan).
  std::size_t stepCount() const { return steps.size(); }
  /// t_s^j for j = 1..n-1: start time of step j [s]; startTime(n-1) is the end of the last step.
  double startTime(std::size_t j) const;
  /// Total duration of all steps [s].
  double duration() const;
  /// Checks the plan's internal consistency (sizes, steps joining the footsteps, alternation of
  /// feet, finite values) and its physical limits below; returns an empty string if sound, else
  /// what is wrong.
  std::string validate() const;

  static constexpr double kMaxCoordinate = 1.0e4;    ///< |x|, |y|, |z| of a footstep [m]
  static constexpr double kMaxPhaseDuration = 10.0;  ///< a single or double support [s]
  static constexpr double kMaxApexHeight = 1.0;      ///< a swing's apex height h [m]
  static constexpr std::size_t kMaxSteps = 10000;    ///< steps of one plan
  static constexpr double kMaxDuration = 3600.0;     ///< all the steps of one plan together [s]
};

}  // namespace wos
