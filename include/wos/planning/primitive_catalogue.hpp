#pragma once
/// @file primitive_catalogue.hpp
/// The catalogue U of primitives of the paper (Sec. 3.2, Fig. 3 and Sec. 3.2.4): a finite set of
/// landings for the swing foot, expressed in the frame of the support foot. The catalogue is split
/// in two subsets, one for right support (the left foot lands) and one for left support (the right
/// foot lands); the left-support subset mirrors the right-support one (lateral and yaw negated).

#include <vector>

#include "wos/core/types.hpp"

namespace wos::planning {

/// One primitive: where the swing foot lands relative to the support foot.
struct Primitive {
  double forward = 0.0;  ///< displacement along the support foot's sagittal axis [m]
  double lateral = 0.0;  ///< displacement across it, positive to the support foot's left [m]
  double yaw = 0.0;      ///< rotation of the landing foot relative to the support foot [rad]
};

/// The catalogue U: every combination of the listed forward, lateral and yaw displacements.
class PrimitiveCatalogue {
 public:
  /// The paper's catalogue (Sec. 3.2.4): forward {-0.08, 0, 0.08, 0.16, 0.2} m, lateral
  /// {0.2, 0.3} m and yaw {0, 0.4} rad for right support (mirrored for left support): 20 each.
  PrimitiveCatalogue();
  /// All combinations of the given values, which are those of the right-support subset [m, m, rad].
  PrimitiveCatalogue(std::vector<double> forward, std::vector<double> lateral,
                     std::vector<double> yaw);

  /// The subset for a support foot: primitives placing the other foot.
  const std::vector<Primitive>& forSupport(Foot support) const {
    return support == Foot::Right ? rightSupport_ : leftSupport_;
  }
  /// Forward values [m] (right-support subset).
  const std::vector<double>& forwardValues() const { return forward_; }
  /// Lateral values [m] (right-support subset; left support uses their negatives).
  const std::vector<double>& lateralValues() const { return lateral_; }
  /// Yaw values [rad] (right-support subset; left support uses their negatives).
  const std::vector<double>& yawValues() const { return yaw_; }
  /// The longest planar displacement of any primitive [m] (the A* heuristic's step length).
  double longestPrimitive() const;

  /// The landing footstep of primitive `u` applied to support footstep `support` (z copied from
  /// the support; the caller reads the true height from the map).
  static Footstep apply(const Footstep& support, const Primitive& u);

 private:
  void build();
  std::vector<double> forward_, lateral_, yaw_;
  std::vector<Primitive> rightSupport_, leftSupport_;
};

}  // namespace wos::planning
