#include "wos/gait/moving_box.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "wos/core/angles.hpp"
#include "wos/gait/prediction_model.hpp"

namespace wos::gait {

namespace {
constexpr std::size_t kNone = static_cast<std::size_t>(-1);
}

BoxPose boxPoseOf(const Footstep& f) {
  return {f.position, f.theta};
}

BoxPose boxPoseBetween(const Footstep& a, const Footstep& b) {
  return {0.5 * (a.position + b.position), meanAngle(a.theta, b.theta)};
}

BoxPose BoxSegment::at(double t) const {
  const double alpha = std::clamp((t - t0) / (t1 - t0), 0.0, 1.0);
  return {(1.0 - alpha) * from.center + alpha * to.center, anglin(from.yaw, to.yaw, alpha)};
}

MovingBox::MovingBox(std::size_t capacity) {
  segments_.reserve(capacity);
}

void MovingBox::reset(const BoxPose& rest, double t0) {
  segments_.clear();
  endPose_ = rest;
  endTime_ = t0;
}

void MovingBox::holdUntil(double t1) {
  if (t1 <= endTime_) return;
  // A hold that continues the last one extends it (a delayed touch-down adds no segment).
  if (!segments_.empty()) {
    BoxSegment& last = segments_.back();
    const auto same = [](const BoxPose& a, const BoxPose& b) {
      return a.center == b.center && a.yaw == b.yaw;
    };
    if (last.t1 == endTime_ && same(last.from, last.to) && same(last.to, endPose_)) {
      last.t1 = t1;
      endTime_ = t1;
      return;
    }
  }
  segments_.push_back({endTime_, t1, endPose_, endPose_});
  endTime_ = t1;
}

void MovingBox::slideTo(const BoxPose& to, double t1) {
  if (t1 > endTime_) {
    segments_.push_back({endTime_, t1, endPose_, to});
    endTime_ = t1;
  }
  endPose_ = to;
}

std::size_t MovingBox::find(double t) const {
  const auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                                   [](double v, const BoxSegment& s) { return v < s.t0; });
  if (it == segments_.begin()) return kNone;
  return static_cast<std::size_t>(it - segments_.begin()) - 1;
}

void MovingBox::truncate(double t) {
  const BoxPose p = at(t);
  const std::size_t i = find(t);
  if (i == kNone) {
    segments_.clear();
  } else {
    segments_.resize(i + 1);
    BoxSegment& s = segments_.back();
    if (t < s.t1) {
      if (t <= s.t0) {
        segments_.pop_back();
      } else {
        s.to = p;
        s.t1 = t;
      }
    }
  }
  endPose_ = p;
  endTime_ = segments_.empty() ? t : std::max(t, segments_.back().t1);
}

void MovingBox::forgetBefore(double t) {
  std::size_t keep = 0;
  while (keep < segments_.size() && segments_[keep].t1 < t) ++keep;
  if (keep > 0) segments_.erase(segments_.begin(), segments_.begin() + static_cast<long>(keep));
}

BoxPose MovingBox::at(double t) const {
  if (segments_.empty()) return endPose_;
  const std::size_t i = find(t);
  if (i == kNone) return segments_.front().from;
  const BoxSegment& s = segments_[i];
  return t >= s.t1 ? (i + 1 < segments_.size() ? segments_[i + 1].from : endPose_) : s.at(t);
}

Vec3 MovingBox::tailIntegral(double from, double tk, double eta) const {
  Vec3 sum = Vec3::Zero();
  double a = from;
  const std::size_t found = find(from);
  for (std::size_t i = found == kNone ? 0 : found; i < segments_.size(); ++i) {
    const BoxSegment& s = segments_[i];
    if (s.t1 <= a) continue;
    const double lo = std::max(a, s.t0);
    // Before the first segment the box rests at that segment's start pose.
    if (lo > a) sum += discountedIntegral(eta, tk, a, lo, s.from.center, s.from.center);
    sum += discountedIntegral(eta, tk, lo, s.t1, s.at(lo).center, s.to.center);
    a = s.t1;
    if (std::exp(-eta * (a - tk)) < 1e-17) return sum;  // the rest weighs nothing
  }
  return sum + discountedIntegral(eta, tk, a, std::numeric_limits<double>::infinity(),
                                  endPose_.center, endPose_.center);
}

}  // namespace wos::gait
