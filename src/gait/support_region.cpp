#include "wos/gait/support_region.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace wos::gait {

std::array<Vec3, 4> footprintCorners(const Footstep& f, const FootGeometry& g) {
  const double c = std::cos(f.theta), s = std::sin(f.theta);
  const Vec3 ax(c * g.length / 2, s * g.length / 2, 0.0),
      ay(-s * g.width / 2, c * g.width / 2, 0.0);
  return {f.position - ax - ay, f.position + ax - ay, f.position + ax + ay, f.position - ax + ay};
}

double supportPyramidMargin(const Vec3& com, const Vec3& p, const ContactSet& contacts,
                            const FootGeometry& g) {
  // Generators of the cone: from the CoM to every corner (the hull's vertices are among them).
  std::array<Vec3, 8> gen;
  int m = 0;
  for (int f = 0; f < contacts.count; ++f)
    for (const Vec3& v : footprintCorners(contacts.feet[static_cast<std::size_t>(f)], g))
      gen[static_cast<std::size_t>(m++)] = (v - com).normalized();
  // A facet of a pointed cone is a plane through the vertex and two generators with all the other
  // generators on one side; the cone is the intersection of the facets' inner half-spaces.
  const double eps = 1e-12;
  double margin = std::numeric_limits<double>::infinity();
  const Vec3 q = p - com;
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j) {
      Vec3 nrm = gen[static_cast<std::size_t>(i)].cross(gen[static_cast<std::size_t>(j)]);
      const double len = nrm.norm();
      if (len < 1e-9) continue;
      nrm /= len;
      int pos = 0, neg = 0;
      for (int k = 0; k < m; ++k) {
        const double d = nrm.dot(gen[static_cast<std::size_t>(k)]);
        if (d > eps) ++pos;
        if (d < -eps) ++neg;
      }
      if (pos > 0 && neg > 0) continue;
      if (pos == 0 && neg == 0) continue;  // all generators coplanar with this plane
      const double side = neg == 0 ? 1.0 : -1.0;
      margin = std::min(margin, side * nrm.dot(q));
    }
  return margin;
}

}  // namespace wos::gait
