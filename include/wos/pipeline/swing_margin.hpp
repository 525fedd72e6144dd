#pragma once
/// @file swing_margin.hpp
/// Swing apexes for execution. The planner's R3 check (Procedure 2) picks the smallest apex h for
/// which the sole's sweep clears the map exactly; a real foot tracks its reference within a few
/// centimetres, so the walk re-deforms each step's trajectory (the same engine: h grows from h_min
/// by dh) until the sole clears every cell by a safety margin, horizontally (the sole enlarged on
/// every side) and vertically. Cells no higher than the footstep the foot is leaving (first half of
/// the swing) or landing on (second half) are never obstacles, so the margins do not forbid the
/// lift-off and the touch-down themselves. If no apex up to h_max meets the margins, they are
/// relaxed (withSafeApexes); failing that the plan's own apex is kept (collision-free by R3, see
/// wos/core/swing_trajectory.hpp).

#include <vector>

#include "wos/core/footstep_plan.hpp"
#include "wos/terrain/elevation_map.hpp"

namespace wos::pipeline {

/// Margins and the apex range of the re-deformation.
struct SwingMarginOptions {
  double horizontalMargin = 0.015;  ///< sole enlarged by this on every side [m]
  double verticalMargin = 0.02;     ///< clearance above every obstacle cell [m]
  double hMin = 0.02;               ///< h_min [m]
  double hMax = 0.24;               ///< h_max [m]
  double dh = 0.01;                 ///< Delta h [m]
  double sampleSpacing = 0.01;      ///< largest travel of the sole between two checked samples [m]
  /// Cells at most this above the footstep being left (first half of the swing) or reached
  /// (second half) are that footstep's own surface, not obstacles [m]: exact maps 1e-6; an
  /// on-line map, whose noise puts a tread's cells a few mm apart, the sensor-based planner's
  /// z-bar (R1's tolerance).
  double floorTolerance = 1e-6;
  /// While the sole only rises off or descends onto its footstep (the vertical phases), what its
  /// own footprint touches is not an obstacle (the top cell of a higher riser beside it, which R1
  /// lets it touch): on in the on-line walk. Off off-line, where a map whose ground is above a
  /// planned landing (WalkLoop.EarlyTouchDownsEndTheStep: 1 cm) must keep the sole above it.
  bool verticalPhasesFree = false;
};

/// The smallest apex h in {hMin, hMin + dh, ..., <= hMax} for which the trajectory of `step`
/// (its shape, with that apex) keeps the enlarged sole `verticalMargin` above every obstacle cell
/// of `map`; a negative value if there is none (unknown cells count as obstacles).
double safeApex(const SwingTrajectory& step, const ElevationMap& map, const FootGeometry& foot,
                const SwingMarginOptions& options = {});

/// The height [m] the sole must keep at the phases tau_k = k / n, k = 0..n, of `step`'s
/// horizontal motion (the sole enlarged as in safeApex): the top of the cells under it that are
/// higher than the footstep being left (tau <= 1/2) or reached, plus the vertical margin; -inf
/// where there is none, +inf over unknown cells.
std::vector<double> requiredSoleHeights(const SwingTrajectory& step, const ElevationMap& map,
                                        const FootGeometry& foot, const SwingMarginOptions& options,
                                        int n);

/// The height of the sole as a function of the swing phase tau in [0, 1], sampled uniformly and
/// interpolated by quintic Hermite pieces whose knot derivatives are the samples' central
/// differences, so that height, rate and curvature are continuous (empty: none; the swing then
/// follows its trajectory's own z).
struct SwingHeightProfile {
  std::vector<double> z;  ///< z(tau_k), tau_k = k / (size - 1) [m]
  /// z(tau) [m].
  double height(double tau) const;
  /// dz / dtau (divide by T_ss for the vertical velocity) [m].
  double rate(double tau) const;
  /// d2z / dtau2 (divide by T_ss^2 for the vertical acceleration) [m].
  double curvature(double tau) const;
};

/// Bounds of the smooth swing height profiles (smoothClearanceProfile) [SI].
struct SwingProfileLimits {
  double maxSpeed = 0.6;          ///< |dz/dt| [m/s]
  double maxAcceleration = 10.0;  ///< |d2z/dt2| [m/s^2]
  double maxJerk = 1000.0;        ///< |d3z/dt3| [m/s^3]
  double touchdownSpeed =
      0.05;                     ///< descent speed at touch-down and bound over the last phase [m/s]
  double touchdownPhase = 0.1;  ///< fraction of T_ss at the end with descent <= touchdownSpeed [-]
  /// Before the touch-down the minimum lift h_min tapers linearly to 0 over this distance of the
  /// toe's travel from the landing [m]; 0: h_min until the final vertical descent (which
  /// lengthens a 0.6 s flat single support to 0.96 s). Off by default: measured with 0.03 m, the
  /// shorter steps slipped more and struck risers (docs/simulation.md).
  double landingLiftRamp = 0.0;
  int samples = 100;  ///< intervals of the phase grid [-]
};

/// A clearance-hugging height profile for executing `step` (its horizontal motion unchanged), the
/// solution of a small banded QP (our qp::DualActiveSetSolver) over the heights z_k at tau_k =
/// k / N: minimise the sum of squared third differences (jerk) subject to z_k >= the heights
/// requiredSoleHeights demands (the map's cells under the enlarged sole plus the vertical margin)
/// and a minimum lift h_min away from the footsteps, |dz/dt|, |d2z/dt2| and |d3z/dt3| within
/// `limits`, rest at lift-off (zero velocity and acceleration), and a touch-down at the constant
/// descent speed limits.touchdownSpeed, never exceeded over the last limits.touchdownPhase of the
/// swing. Where the sweep covers unknown cells (an on-line map) the bound there is the step's own
/// swing height (SwingTrajectory::atPhase). Empty if no such profile exists within T_ss (an
/// obstacle too close to a footstep for the limits).
SwingHeightProfile smoothClearanceProfile(const SwingTrajectory& step, const ElevationMap& map,
                                          const FootGeometry& foot,
                                          const SwingMarginOptions& options,
                                          const SwingProfileLimits& limits);

/// The shortest single-support duration T_ss' >= step's own, up to `maxDuration` [s], in steps of
/// 10 %, for which smoothClearanceProfile admits a profile; the profile is returned in `profile`
/// (empty and the step's own T_ss returned if none exists up to maxDuration).
double retimedClearanceProfile(const SwingTrajectory& step, const ElevationMap& map,
                               const FootGeometry& foot, const SwingMarginOptions& options,
                               const SwingProfileLimits& limits, double maxDuration,
                               SwingHeightProfile& profile);

/// `plan` with every step's apex replaced by safeApex() where one exists: with `options`, else
/// without the horizontal margin, else without any margin (a footstep may touch a higher riser,
/// which the enlarged sole cannot approach); the plan's own apex where none of them admits one.
FootstepPlan withSafeApexes(const FootstepPlan& plan, const ElevationMap& map,
                            const FootGeometry& foot, const SwingMarginOptions& options = {});

}  // namespace wos::pipeline
