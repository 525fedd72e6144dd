#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <vector>

#include "wos/terrain/elevation_map.hpp"

using namespace wos;

namespace {

// Area of the intersection of a convex polygon with an axis-aligned square (Sutherland-Hodgman),
// an implementation independent of ElevationMap's strip scan.
double overlapArea(std::vector<Vec2> poly, double x0, double y0, double x1, double y1) {
  const auto clip = [&](auto inside, auto cross) {
    std::vector<Vec2> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Vec2& a = poly[i];
      const Vec2& b = poly[(i + 1) % poly.size()];
      const bool ia = inside(a), ib = inside(b);
      if (ia) out.push_back(a);
      if (ia != ib) out.push_back(cross(a, b));
    }
    poly = out;
  };
  const auto atX = [](double x) {
    return [x](const Vec2& a, const Vec2& b) {
      const double t = (x - a.x()) / (b.x() - a.x());
      return Vec2(x, a.y() + t * (b.y() - a.y()));
    };
  };
  const auto atY = [](double y) {
    return [y](const Vec2& a, const Vec2& b) {
      const double t = (y - a.y()) / (b.y() - a.y());
      return Vec2(a.x() + t * (b.x() - a.x()), y);
    };
  };
  clip([&](const Vec2& p) { return p.x() >= x0; }, atX(x0));
  if (poly.empty()) return 0;
  clip([&](const Vec2& p) { return p.x() <= x1; }, atX(x1));
  if (poly.empty()) return 0;
  clip([&](const Vec2& p) { return p.y() >= y0; }, atY(y0));
  if (poly.empty()) return 0;
  clip([&](const Vec2& p) { return p.y() <= y1; }, atY(y1));
  double area = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[(i + 1) % poly.size()];
    area += a.x() * b.y() - b.x() * a.y();
  }
  return 0.5 * std::abs(area);
}

std::set<std::pair<int, int>> visited(const ElevationMap& m, const OrientedRect& r) {
  std::set<std::pair<int, int>> s;
  m.forEachCellIn(r, [&](const CellIndex& c) {
    EXPECT_TRUE(s.insert({c.ix, c.iy}).second) << "cell visited twice";
    return true;
  });
  return s;
}

std::set<std::pair<int, int>> bruteForce(const ElevationMap& m, const OrientedRect& r) {
  std::set<std::pair<int, int>> s;
  const auto c = r.corners();
  const std::vector<Vec2> poly(c.begin(), c.end());
  const double res = m.resolution();
  for (int ix = -40; ix < m.cellsX() + 40; ++ix)
    for (int iy = -40; iy < m.cellsY() + 40; ++iy) {
      const double x0 = m.origin().x() + ix * res, y0 = m.origin().y() + iy * res;
      if (overlapArea(poly, x0, y0, x0 + res, y0 + res) > 1e-16) s.insert({ix, iy});
    }
  return s;
}

}  // namespace

TEST(ElevationMap, GeometryAndQueries) {
  ElevationMap m(Bounds{Vec2(-1.0, -0.5), Vec2(1.0, 0.5)}, 0.02, 0.0f);
  EXPECT_EQ(m.cellsX(), 100);
  EXPECT_EQ(m.cellsY(), 50);
  EXPECT_TRUE(m.origin().isApprox(Vec2(-1.0, -0.5)));
  const CellIndex c = m.index(Vec2(0.001, 0.001));
  EXPECT_EQ(c, (CellIndex{50, 25}));
  EXPECT_TRUE(m.center(c).isApprox(Vec2(0.01, 0.01)));
  // Borders: a point on a cell's lower border belongs to that cell.
  EXPECT_EQ(m.index(Vec2(-1.0, -0.5)), (CellIndex{0, 0}));
  EXPECT_EQ(m.index(Vec2(0.02, 0.0)).ix, 51);
  m.set(c, 0.08f);
  EXPECT_FLOAT_EQ(m.elevation(Vec2(0.015, 0.005)), 0.08f);
  EXPECT_TRUE(ElevationMap::isUnknown(m.elevation(Vec2(5.0, 0.0))));  // outside reads unknown
  m.set({0, 0}, ElevationMap::kHole);
  EXPECT_TRUE(ElevationMap::isHole(m.at({0, 0})));
  EXPECT_FALSE(ElevationMap::isGround(m.at({0, 0})));
  EXPECT_FALSE(m.hasLayer("variance"));
  m.addLayer("variance", 1.0f);
  EXPECT_TRUE(m.hasLayer("variance"));
  EXPECT_EQ(m.layer("variance").rows(), 100);
  EXPECT_THROW(m.layer("nope"), std::out_of_range);
}

TEST(ElevationMap, AxisAlignedFootprintOnCellBorders) {
  ElevationMap m(Bounds{Vec2(0, 0), Vec2(1, 1)}, 0.02, 0.0f);
  // A 0.24 x 0.12 rectangle exactly on cell borders covers 12 x 6 cells, no more.
  EXPECT_EQ(visited(m, {Vec2(0.5, 0.5), 0.0, 0.24, 0.12}).size(), 72u);
  // Shifted by half a cell it overlaps 13 x 7.
  EXPECT_EQ(visited(m, {Vec2(0.51, 0.51), 0.0, 0.24, 0.12}).size(), 91u);
  // Rotated by exactly 90 degrees: the same cells as a 0.12 x 0.24 rectangle.
  EXPECT_EQ(visited(m, {Vec2(0.5, 0.5), 3.14159265358979323846 / 2, 0.24, 0.12}).size(), 72u);
}

TEST(ElevationMap, FootprintMatchesExactOverlapUnderRotation) {
  ElevationMap m(Bounds{Vec2(-0.5, -0.5), Vec2(0.5, 0.5)}, 0.02, 0.0f);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-0.6, 0.6), yaw(-4, 4), len(0.01, 0.4);
  for (int k = 0; k < 150; ++k) {
    OrientedRect r{Vec2(pos(rng), pos(rng)), yaw(rng), len(rng), len(rng)};
    if (k % 10 == 0) r.yaw = 0.0;  // exercise axis-aligned edges too
    if (k % 10 == 1)
      r.center =
          Vec2(0.02 * std::round(r.center.x() / 0.02), 0.02 * std::round(r.center.y() / 0.02));
    EXPECT_EQ(visited(m, r), bruteForce(m, r)) << "case " << k << " yaw " << r.yaw;
  }
}

TEST(ElevationMap, DiscMatchesBruteForce) {
  ElevationMap m(Bounds{Vec2(0, 0), Vec2(1, 1)}, 0.05, 0.0f);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-0.2, 1.2), rad(0.01, 0.4);
  for (int k = 0; k < 100; ++k) {
    const Vec2 c(pos(rng), pos(rng));
    const double r = rad(rng);
    std::set<std::pair<int, int>> got, want;
    m.forEachCellInDisc(c, r, [&](const CellIndex& i) {
      got.insert({i.ix, i.iy});
      return true;
    });
    for (int ix = -20; ix < 40; ++ix)
      for (int iy = -20; iy < 40; ++iy) {
        const double x0 = ix * 0.05, y0 = iy * 0.05;
        const Vec2 nearest(std::clamp(c.x(), x0, x0 + 0.05), std::clamp(c.y(), y0, y0 + 0.05));
        // Positive-area overlap <=> the nearest point is strictly inside the disc.
        if ((nearest - c).norm() < r - 1e-9) want.insert({ix, iy});
      }
    EXPECT_EQ(got, want) << "case " << k;
  }
}

TEST(ElevationMap, EarlyStop) {
  ElevationMap m(Bounds{Vec2(0, 0), Vec2(1, 1)}, 0.02, 0.0f);
  int n = 0;
  const bool complete =
      m.forEachCellIn({Vec2(0.5, 0.5), 0.3, 0.2, 0.1}, [&](const CellIndex&) { return ++n < 5; });
  EXPECT_FALSE(complete);
  EXPECT_EQ(n, 5);
}

TEST(OrientedRect, CornersAndContains) {
  const OrientedRect r{Vec2(1, 2), 3.14159265358979323846 / 2, 0.4, 0.2};
  const auto c = r.corners();
  EXPECT_TRUE(c[0].isApprox(Vec2(1.1, 1.8)));
  EXPECT_TRUE(r.contains(Vec2(1.05, 2.19)));
  EXPECT_FALSE(r.contains(Vec2(1.15, 2.0)));
}
