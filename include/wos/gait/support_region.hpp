#pragma once
/// @file support_region.hpp
/// The true 3D balance condition of the paper (Sec. 3.3, Fig. 10, after Caron et al.): the ZMP must
/// lie in the support pyramid Z whose vertex is the CoM and whose edges are the lines from the CoM
/// through the vertices of the convex hull of the contact surfaces. Used to check, not to constrain
/// (the QP uses the moving box, which Proposition 2 keeps inside Z).

#include <array>

#include "wos/core/types.hpp"

namespace wos::gait {

/// The feet in contact at one instant: one (single support) or two (double support).
struct ContactSet {
  std::array<Footstep, 2> feet;  ///< the contact footsteps; only the first `count` are used
  int count = 0;                 ///< 1 or 2
};

/// The four corners of a footstep's sole rectangle, counter-clockwise [m].
std::array<Vec3, 4> footprintCorners(const Footstep& f, const FootGeometry& g);

/// A signed margin of point p inside the support pyramid with vertex `com` over the convex hull of
/// the contact rectangles: the smallest distance from p to a facet plane of the pyramid, positive
/// inside, negative outside [m]. The pyramid is the convex cone spanned from the CoM by the hull's
/// vertices (extended beyond the contact surfaces, as in Fig. 11).
double supportPyramidMargin(const Vec3& com, const Vec3& p, const ContactSet& contacts,
                            const FootGeometry& g);

}  // namespace wos::gait
