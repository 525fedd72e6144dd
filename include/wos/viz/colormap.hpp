#pragma once
/// @file colormap.hpp
/// Colours for pictures: an RGBA value type and the perceptually uniform viridis colormap
/// (van der Walt & Smith, matplotlib 2.0), sampled at 11 stops and interpolated linearly in sRGB.

#include <string>

namespace wos::viz {

/// A colour with straight (non-premultiplied) alpha, each channel in [0, 1].
struct Rgba {
  double r = 0.0;  ///< red in [0, 1]
  double g = 0.0;  ///< green in [0, 1]
  double b = 0.0;  ///< blue in [0, 1]
  double a = 1.0;  ///< opacity in [0, 1]

  /// The same colour with opacity `alpha`.
  Rgba withAlpha(double alpha) const { return {r, g, b, alpha}; }
  /// The colour scaled towards black (f < 1) or towards white (f > 1), alpha kept.
  Rgba shaded(double f) const;
  /// Equality of all four channels.
  friend bool operator==(const Rgba&, const Rgba&) = default;
};

/// Parses "#rrggbb" or "#rrggbbaa"; throws std::invalid_argument on anything else.
Rgba parseHex(const std::string& hex);

/// The viridis colormap at t in [0, 1] (clamped; NaN maps to 0): dark purple (0) to yellow (1).
Rgba viridis(double t);

/// Fixed colours shared by every picture so that plans, gaits and maps read alike.
namespace palette {
/// Holes (no ground at all): near black.
inline constexpr Rgba kHole{0.06, 0.06, 0.08, 1.0};
/// Unknown cells: mid grey (drawn hatched with kUnknownHatch).
inline constexpr Rgba kUnknown{0.62, 0.62, 0.62, 1.0};
/// Hatch stripes over unknown cells.
inline constexpr Rgba kUnknownHatch{0.78, 0.78, 0.78, 1.0};
/// Obstacles (patches too high to step on): brick red.
inline constexpr Rgba kObstacle{0.66, 0.26, 0.20, 1.0};
/// Left foot.
inline constexpr Rgba kLeftFoot{0.12, 0.47, 1.0, 1.0};
/// Right foot.
inline constexpr Rgba kRightFoot{1.0, 0.45, 0.05, 1.0};
/// Goal region.
inline constexpr Rgba kGoal{0.93, 0.10, 0.55, 1.0};
/// Text and outlines.
inline constexpr Rgba kInk{0.08, 0.08, 0.10, 1.0};
/// Picture background outside the map.
inline constexpr Rgba kPaper{1.0, 1.0, 1.0, 1.0};
}  // namespace palette

}  // namespace wos::viz
