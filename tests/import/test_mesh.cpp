#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "import_test_util.hpp"
#include "import_worlds.hpp"
#include "wos/core/error.hpp"
#include "wos/import/mesh.hpp"
#include "wos_test_temp.hpp"

using namespace wos;
using namespace wos::importer;

namespace {

std::filesystem::path dir() {
  return wos::test::tempDir("import-mesh");
}

std::string scenarioFile(const std::string& name) {
  const char* d = std::getenv("WOS_DATA_DIR");
  return std::string(d ? d : WOS_SOURCE_DIR "/data") + "/scenarios/" + name + ".yaml";
}

bool uniformAround(const ElevationMap& m, const CellIndex& c) {
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      if (m.contains({c.ix + dx, c.iy + dy}) && m.at({c.ix + dx, c.iy + dy}) != m.at(c))
        return false;
  return true;
}

}  // namespace

TEST(Mesh, SpaciousStlEqualsTheRasterisedScenarioAndIsPlannedToTheGoal) {
  const Scenario s = loadScenario(scenarioFile("spacious"));
  const auto stl = itest::writeSpaciousStl(dir(), scenarioFile("spacious"));
  const ElevationMap map = importMesh(stl.string());
  const ElevationMap truth = buildElevationMap(s);
  ASSERT_EQ(map.cellsX(), truth.cellsX());
  ASSERT_EQ(map.cellsY(), truth.cellsY());
  ASSERT_NEAR((map.origin() - truth.origin()).norm(), 0.0, 1e-9);
  int differ = 0, differInside = 0;
  for (int ix = 0; ix < map.cellsX(); ++ix)
    for (int iy = 0; iy < map.cellsY(); ++iy)
      if (std::abs(map.at({ix, iy}) - truth.at({ix, iy})) > 1e-6) {
        ++differ;
        differInside += uniformAround(truth, {ix, iy});
      }
  // Identical away from patch borders (the mesh's cell-centre rays against the rasteriser's
  // highest-overlapping-patch rule); Spacious's patches lie on the 0.02 m grid, so everywhere.
  EXPECT_EQ(differInside, 0);
  EXPECT_EQ(differ, 0);
  const auto plan = itest::planOn(s, map, 60000);
  ASSERT_TRUE(plan.has_value());
  EXPECT_TRUE(s.goal.contains(plan->footsteps.back().xy()));
  EXPECT_EQ(itest::violationsOn(truth, *plan, s.foot), "");
}

TEST(Mesh, AsciiStlAndYUpObjGiveTheSameMap) {
  std::vector<itest::Triangle> box;
  itest::addBox(box, OrientedRect{Vec2(0.5, 0.3), 0.3, 0.4, 0.2}, -0.1, 0.25);
  itest::writeStl(dir() / "box.stl", box, false);
  // The same box as a y-up OBJ: world (x, y, z) = obj (x, -z, y), so obj = (x, z, -y).
  {
    std::ofstream obj(dir() / "box.obj");
    obj << "# y-up box\n";
    for (const auto& t : box)
      for (const auto* p : {&t.a, &t.b, &t.c})
        obj << "v " << p->x() << " " << p->z() << " " << -p->y() << "\n";
    for (std::size_t i = 0; i < box.size(); ++i)
      obj << "f " << 3 * i + 1 << " " << 3 * i + 2 << " " << 3 * i + 3 << "\n";
  }
  MeshOptions o;
  o.geometry = {.resolution = 0.01, .bounds = Bounds{Vec2(0, 0), Vec2(1, 0.6)}};
  const ElevationMap fromStl = importMesh((dir() / "box.stl").string(), o);
  o.up = UpAxis::Y;
  const ElevationMap fromObj = importMesh((dir() / "box.obj").string(), o);
  int hits = 0;
  for (int ix = 0; ix < fromStl.cellsX(); ++ix)
    for (int iy = 0; iy < fromStl.cellsY(); ++iy) {
      const float a = fromStl.at({ix, iy}), b = fromObj.at({ix, iy});
      const Vec2 c = fromStl.center({ix, iy});
      const bool inside = OrientedRect{Vec2(0.5, 0.3), 0.3, 0.4, 0.2}.contains(c);
      if (inside) {
        ASSERT_NEAR(a, 0.25, 1e-6) << ix << " " << iy;
        ++hits;
      } else {
        ASSERT_TRUE(ElevationMap::isUnknown(a)) << ix << " " << iy;  // no ray hits: unknown
      }
      ASSERT_TRUE(a == b || (std::isnan(a) && std::isnan(b))) << ix << " " << iy;
    }
  EXPECT_NEAR(hits, 0.4 * 0.2 / (0.01 * 0.01), 30);
}

TEST(Mesh, SamplesKeepThinWallsAndMissesCanBeHoles) {
  // A 5 mm wide ridge at x in [0.012, 0.017]: between the centres of 0.02 m cells, so the centre
  // ray misses it; 4 x 4 rays per cell catch it.
  std::vector<Triangle3> t = {
      Triangle3{Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0.1, 0.1, 0)},
      Triangle3{Vec3(0, 0, 0), Vec3(0.1, 0.1, 0), Vec3(0, 0.1, 0)},
      Triangle3{Vec3(0.012, 0, 0.3), Vec3(0.017, 0, 0.3), Vec3(0.017, 0.1, 0.3)},
      Triangle3{Vec3(0.012, 0, 0.3), Vec3(0.017, 0.1, 0.3), Vec3(0.012, 0.1, 0.3)}};
  MeshOptions o;
  o.geometry = {.resolution = 0.02, .bounds = Bounds{Vec2(0, 0), Vec2(0.14, 0.1)}};
  ElevationMap m = rayCastFromAbove(t, o, "ridge");
  EXPECT_NEAR(m.at({0, 2}), 0.0, 1e-6);
  EXPECT_TRUE(ElevationMap::isUnknown(m.at({6, 2})));  // x in [0.12, 0.14): no triangle
  o.samples = 4;
  o.missIsHole = true;
  m = rayCastFromAbove(t, o, "ridge");
  EXPECT_NEAR(m.at({0, 2}), 0.3, 1e-6);
  EXPECT_NEAR(m.at({1, 2}), 0.0, 1e-6);
  EXPECT_TRUE(ElevationMap::isHole(m.at({6, 2})));
}

TEST(Mesh, BadInputIsAnInputError) {
  std::ofstream(dir() / "junk.stl") << "solid x\nfacet normal 0 0 1\n outer loop\n  vertex 1 2\n";
  EXPECT_THROW(importMesh((dir() / "junk.stl").string()), InputError);
  EXPECT_THROW(importMesh((dir() / "absent.stl").string()), InputError);
  MeshOptions o;
  o.samples = 0;
  try {
    rayCastFromAbove({Triangle3{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}}, o, "m.stl");
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "samples");
  }
  o = {};
  o.scale = -1;
  EXPECT_THROW(readMeshTriangles((dir() / "junk.stl").string(), o), InputError);
  EXPECT_THROW(rayCastFromAbove({}, {}, "empty"), InputError);
}
