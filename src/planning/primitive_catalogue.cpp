#include "wos/planning/primitive_catalogue.hpp"

#include <cmath>
#include <utility>

#include "wos/core/angles.hpp"

namespace wos::planning {

PrimitiveCatalogue::PrimitiveCatalogue()
    : PrimitiveCatalogue({-0.08, 0.0, 0.08, 0.16, 0.2}, {0.20, 0.30}, {0.0, 0.4}) {}

PrimitiveCatalogue::PrimitiveCatalogue(std::vector<double> forward, std::vector<double> lateral,
                                       std::vector<double> yaw)
    : forward_(std::move(forward)), lateral_(std::move(lateral)), yaw_(std::move(yaw)) {
  build();
}

void PrimitiveCatalogue::build() {
  rightSupport_.clear();
  leftSupport_.clear();
  for (double f : forward_)
    for (double l : lateral_)
      for (double y : yaw_) {
        rightSupport_.push_back({f, l, y});
        leftSupport_.push_back({f, -l, -y});
      }
}

double PrimitiveCatalogue::longestPrimitive() const {
  double best = 0.0;
  for (const Primitive& u : rightSupport_) best = std::max(best, std::hypot(u.forward, u.lateral));
  return best;
}

Footstep PrimitiveCatalogue::apply(const Footstep& support, const Primitive& u) {
  const double c = std::cos(support.theta), s = std::sin(support.theta);
  Footstep f;
  f.foot = other(support.foot);
  f.position = Vec3(support.position.x() + c * u.forward - s * u.lateral,
                    support.position.y() + s * u.forward + c * u.lateral, support.position.z());
  f.theta = wrapAngle(support.theta + u.yaw);
  return f;
}

}  // namespace wos::planning
