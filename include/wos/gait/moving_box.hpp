#pragma once
/// @file moving_box.hpp
/// The moving box of the ZMP position constraint (paper Sec. 3.3.4, Eqs. 17-19): a box of fixed
/// size whose centre p_mc and yaw theta_mc rest on the support footstep during single support and
/// slide linearly (the yaw with anglin, Eq. 18) to the next footstep during double support. Here it
/// is a time line of segments; after the last one the box rests for ever, which is also the
/// anticipative tail of Eq. (15): the conjectured ZMP follows the box centre to the final stance.

#include <vector>

#include "wos/core/types.hpp"

namespace wos::gait {

/// Pose of the moving box at one instant.
struct BoxPose {
  Vec3 center = Vec3::Zero();  ///< p_mc [m]
  double yaw = 0.0;            ///< theta_mc [rad]
};

/// The box pose of a footstep: its representative point and yaw.
BoxPose boxPoseOf(const Footstep& f);
/// The box pose halfway between two footsteps (the rest pose over a stance).
BoxPose boxPoseBetween(const Footstep& a, const Footstep& b);

/// One piece of the time line: the box goes linearly from `from` at t0 to `to` at t1.
struct BoxSegment {
  double t0 = 0.0;  ///< start [s]
  double t1 = 0.0;  ///< end [s], > t0
  BoxPose from;     ///< pose at t0
  BoxPose to;       ///< pose at t1 (equal to `from` for a rest)
  /// The pose at t in [t0, t1], Eqs. (17)-(18) with alpha = (t - t0) / (t1 - t0).
  BoxPose at(double t) const;
};

/// The moving-box time line p_mc(t), theta_mc(t) for all t.
class MovingBox {
 public:
  /// Reserves room for `capacity` segments (appending beyond it allocates).
  explicit MovingBox(std::size_t capacity = 0);

  /// Removes every segment; the box rests at `rest` for all t, the line continuing from time t0.
  void reset(const BoxPose& rest, double t0);
  /// Appends a rest at the current end pose until t1 (no-op if t1 <= end time).
  void holdUntil(double t1);
  /// Appends a linear slide from the current end pose to `to`, ending at t1 (a jump if t1 <= end).
  void slideTo(const BoxPose& to, double t1);
  /// Cuts the time line at t: the box keeps its pose of time t, later segments are removed.
  void truncate(double t);
  /// Removes segments that end before t (they no longer affect any query at or after t).
  void forgetBefore(double t);

  /// The pose at time t [s] (before the first segment: its start pose; after the last: rest).
  BoxPose at(double t) const;
  /// The anticipative tail, Eq. (15): eta int_{from}^{inf} e^{-eta (tau - tk)} p_mc(tau) dtau [m].
  Vec3 tailIntegral(double from, double tk, double eta) const;
  /// The time at which the box reaches its final rest pose [s].
  double endTime() const { return endTime_; }
  /// The final rest pose.
  const BoxPose& endPose() const { return endPose_; }
  /// The segments, in time order.
  const std::vector<BoxSegment>& segments() const { return segments_; }

 private:
  std::size_t find(double t) const;  // index of the last segment with t0 <= t, or npos
  std::vector<BoxSegment> segments_;
  BoxPose endPose_;
  double endTime_ = 0.0;
};

}  // namespace wos::gait
