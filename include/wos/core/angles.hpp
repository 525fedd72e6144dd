#pragma once
/// @file angles.hpp
/// Angle helpers [rad].

#include <cmath>
#include <numbers>

namespace wos {

/// pi [rad].
inline constexpr double kPi = std::numbers::pi;

/// Wraps an angle to (-pi, pi] [rad].
inline double wrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

/// The signed smallest difference a - b, wrapped to (-pi, pi] [rad].
inline double angleDiff(double a, double b) {
  return wrapAngle(a - b);
}

/// Angular linear interpolation ("anglin" of the paper, Sec. 3.3.3): from a to b along the
/// shorter arc, s in [0, 1] [rad].
inline double anglin(double a, double b, double s) {
  return wrapAngle(a + s * angleDiff(b, a));
}

/// The mean orientation of two yaws, halfway along the shorter arc between them [rad].
inline double meanAngle(double a, double b) {
  return anglin(a, b, 0.5);
}

}  // namespace wos
